// interThermocapillaryFoam: the phase densities of the mass flux rhoPhi of VoF/alphaEqn.H
// (rhoPhi = alphaPhi1 (rho1 - rho2) + phi rho2), constant per phase.
const dimensionedScalar& rho1f(rho1);
const dimensionedScalar& rho2f(rho2);
