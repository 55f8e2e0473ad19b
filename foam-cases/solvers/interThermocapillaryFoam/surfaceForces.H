// interThermocapillaryFoam: the surface-tension force of a temperature-dependent sigma
// (spec §3.3 Eqs. 24-29, §4.7 Eqs. 80-83; Brackbill, Kothe & Zemach 1992):
//   sigma(T) = sigma0 + dsigma/dT (T - T0)                                     (Eq. 25)
//   F_n = sigma(T) kappa grad(alpha1)       on the faces: interpolate(sigma kappa) snGrad(alpha1)
//   F_t = dsigma/dT [grad T - (n . grad T) n] |grad alpha1|,  n = grad alpha1 / |grad alpha1|
//                                          (Eq. 83 with delta = |grad alpha1|; cell centres,
//                                           interpolated to the faces and projected on n_f)
// kappa is interfaceProperties' curvature -div(nHat_f) (with the contact-angle walls), or with
// curvatureSmoothing N > 0 the same expression of alpha1 smoothed N times by the cell-face-cell
// average alpha <- average(interpolate(alpha)) (Lafaurie et al. 1994, Brackbill et al. 1992);
// the smoothed normal does not apply the contact-angle correction at walls.
{
    sigma == sigma0 + dSigmadT*(T - TSigma0);

    if (curvatureSmoothing > 0)
    {
        volScalarField alphaSmooth("alphaSmooth", alpha1);
        for (label pass = 0; pass < curvatureSmoothing; ++pass)
        {
            alphaSmooth = fvc::average(fvc::interpolate(alphaSmooth));
            alphaSmooth.correctBoundaryConditions();
        }
        const volVectorField gradSmooth(fvc::grad(alphaSmooth, "nHat"));
        const surfaceVectorField gradSmoothf(fvc::interpolate(gradSmooth));
        const surfaceVectorField nSmoothf(gradSmoothf/(mag(gradSmoothf) + mixture.deltaN()));
        curvature = -fvc::div(nSmoothf & mesh.Sf());
    }
    else
    {
        curvature = mesh.lookupObject<volScalarField>("interfaceProperties:K");
    }

    const volVectorField gradAlpha(fvc::grad(alpha1));
    interfaceDelta == mag(gradAlpha);
    const volVectorField nHat(gradAlpha/(mag(gradAlpha) + mixture.deltaN()));
    const volVectorField gradT(fvc::grad(T));
    Fmarangoni == dSigmadT*(gradT - (nHat & gradT)*nHat)*interfaceDelta;

    surfaceForce =
        fvc::interpolate(sigma*curvature)*fvc::snGrad(alpha1)
      + (fvc::interpolate(Fmarangoni) & mesh.Sf())/mesh.magSf();
}
