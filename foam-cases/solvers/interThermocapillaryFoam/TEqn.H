// interThermocapillaryFoam: the energy equation (spec Eq. 48 in conservative form),
//   d(rho cp T)/dt + div(rhoCpPhi T) - div(k_f grad T) = 0,
// rho cp = alpha1 rho1 cp1 + alpha2 rho2 cp2 from the new alpha1, and the face flux of rho cp
// rhoCpPhi = alphaPhi1 (rho1 cp1 - rho2 cp2) + phi rho2 cp2 built from the MULES alpha flux, so
// that a uniform T stays uniform (the discrete alpha equation is its continuity equation).
// Conductivity: alpha-weighted in the cells, harmonic mean of the two cells on the faces
// (a series resistance across the interface; linear interpolation of 1/k on a uniform mesh).
{
    rhoCp == alpha1*rho1*cp1 + alpha2*rho2*cp2;
    kappa == alpha1*kappa1 + alpha2*kappa2;
    rhoCpPhi = alphaPhi10*(rho1*cp1 - rho2*cp2) + phi*(rho2*cp2);

    const surfaceScalarField kappaf("kappaf", 1.0/fvc::interpolate(1.0/kappa));

    fvScalarMatrix TEqn
    (
        fvm::ddt(rhoCp, T)
      + fvm::div(rhoCpPhi, T)
      - fvm::laplacian(kappaf, T)
    );

    TEqn.relax();
    TEqn.solve();

    Info<< "T min " << min(T).value() << " max " << max(T).value() << endl;
}
