/*---------------------------------------------------------------------------*\
interThermocapillaryFoam: two incompressible immiscible fluids (algebraic VOF,
interFoam's MULES alpha equation) with heat conduction and a temperature-
dependent surface tension, for the pddo cross-check (spec /work/shared/spec
method.md §3.3 Eqs. 24-29, §3.5 Eq. 48, §4.7 Eqs. 80-83). Written for the
Debian OpenFOAM v1912 libraries; built by scripts/build_openfoam_solver.sh.

Per time step (PIMPLE outer loop):
  alpha1  MULES transport (VoF/alphaEqnSubCycle.H), rho = alpha1 rho1 + alpha2 rho2
  T       d(rho cp T)/dt + div(rhoCpPhi T) = div(k grad T)           (TEqn.H, Eq. 48)
          rho cp = alpha1 rho1 cp1 + alpha2 rho2 cp2, rhoCpPhi the mass flux of
          the alpha equation weighted by cp (consistent with MULES),
          k = alpha1 k1 + alpha2 k2 in the cells, harmonic mean on the faces
  forces  sigma(T) = sigma0 + dsigma/dT (T - T0)                     (Eq. 25)
          F_n = sigma(T) kappa grad(alpha1)        (CSF, Eq. 24; on faces)
          F_t = dsigma/dT [grad T - (n.grad T) n] |grad alpha1|      (Eq. 29/83)
          (surfaceForces.H), both in the face force of the pressure equation
  U, p_rgh  interFoam's momentum and pressure equations with that force
With PIMPLE { frozenFlow yes; } the flow is not solved: T is conducted on the
fixed interface and F_t is evaluated (spec §6.4). Fields written besides
interFoam's: T, sigma, Fmarangoni (F_t, N/m^3), interfaceDelta (|grad alpha1|).
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "CMULES.H"
#include "EulerDdtScheme.H"
#include "localEulerDdtScheme.H"
#include "CrankNicolsonDdtScheme.H"
#include "subCycle.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "interFoam with an energy equation and the thermo-capillary"
        " (Marangoni) force of a linear sigma(T)."
    );

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createPimpleControl.H"
    #include "createTimeControls.H"
    #include "createFields.H"
    #include "createAlphaFluxes.H"

    turbulence->validate();

    #include "CourantNo.H"
    #include "setInitialDeltaT.H"

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"
        #include "CourantNo.H"
        #include "alphaCourantNo.H"
        #include "setDeltaT.H"

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        while (pimple.loop())
        {
            #include "alphaControls.H"
            if (nAlphaSubCycles != 1)
            {
                FatalErrorInFunction
                    << "nAlphaSubCycles " << nAlphaSubCycles << " in "
                    << "solvers." << alpha1.name() << ": the energy flux"
                    << " rhoCpPhi needs the alpha flux of one cycle (1)"
                    << exit(FatalError);
            }
            #include "alphaEqnSubCycle.H"

            mixture.correct();

            #include "TEqn.H"
            #include "surfaceForces.H"

            if (pimple.frozenFlow())
            {
                continue;
            }

            #include "UEqn.H"

            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            if (pimple.turbCorr())
            {
                turbulence->correct();
            }
        }

        runTime.write();

        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
