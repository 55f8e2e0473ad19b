// interThermocapillaryFoam: interFoam's momentum equation,
//   d(rho U)/dt + div(rhoPhi U) - div(mu_eff dev2 grad U) = reconstruct((F - gh snGrad rho
//   - snGrad p_rgh) |S_f|), with the face force F = (F_n + F_t) . n_f of surfaceForces.H.
fvVectorMatrix UEqn
(
    fvm::ddt(rho, U) + fvm::div(rhoPhi, U)
  + turbulence->divDevRhoReff(rho, U)
);

UEqn.relax();

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        fvc::reconstruct
        (
            (
                surfaceForce
              - ghf*fvc::snGrad(rho)
              - fvc::snGrad(p_rgh)
            )*mesh.magSf()
        )
    );
}
