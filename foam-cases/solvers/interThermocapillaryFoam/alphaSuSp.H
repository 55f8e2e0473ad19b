// interThermocapillaryFoam: no volumetric sources in the alpha equation (VoF/alphaEqn.H reads
// Su, Sp and divU from here): two incompressible phases without phase change.
zeroField Su;
zeroField Sp;
zeroField divU;
