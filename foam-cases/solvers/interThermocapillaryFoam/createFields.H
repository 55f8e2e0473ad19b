// interThermocapillaryFoam: the fields and properties (interFoam's p_rgh, U, phi, mixture, rho,
// rhoPhi, turbulence, gh, p; then the thermal ones). constant/transportProperties holds, besides
// interFoam's entries (phases, per phase nu and rho, sigma = sigma0 of Eq. 25):
//   per phase   cp [J/(kg K)], kappa [W/(m K)]
//   dSigmadT    dsigma/dT [N/(m K)]           TSigma0  T0 of Eq. 25 [K]
//   curvatureSmoothing  passes of alpha1 smoothing before the curvature (default 0: interFoam's)

#include "createRDeltaT.H"
#include "initContinuityErrs.H"

Info<< "Reading field p_rgh\n" << endl;
volScalarField p_rgh
(
    IOobject("p_rgh", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

#include "createPhi.H"

Info<< "Reading transportProperties\n" << endl;
immiscibleIncompressibleTwoPhaseMixture mixture(U, phi);

volScalarField& alpha1(mixture.alpha1());
volScalarField& alpha2(mixture.alpha2());

const dimensionedScalar& rho1 = mixture.rho1();
const dimensionedScalar& rho2 = mixture.rho2();

volScalarField rho
(
    IOobject("rho", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT),
    alpha1*rho1 + alpha2*rho2
);
rho.oldTime();

surfaceScalarField rhoPhi
(
    IOobject("rhoPhi", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    fvc::interpolate(rho)*phi
);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, mixture)
);

#include "readGravitationalAcceleration.H"
#include "readhRef.H"
#include "gh.H"

volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    p_rgh + rho*gh
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, p_rgh, pimple.dict(), pRefCell, pRefValue);

#include "setPressureLevel.H"

mesh.setFluxRequired(p_rgh.name());
mesh.setFluxRequired(alpha1.name());

surfaceScalarField alphaPhiUn
(
    IOobject("alphaPhiUn", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedScalar(phi.dimensions(), Zero)
);


// --- heat: per-phase properties, T, the mixture rho cp and conductivity ----------------------

const dictionary& phase1Dict = mixture.subDict(mixture.phase1Name());
const dictionary& phase2Dict = mixture.subDict(mixture.phase2Name());
const dimensionSet dimCp(dimEnergy/dimMass/dimTemperature);
const dimensionSet dimKappa(dimPower/dimLength/dimTemperature);
const dimensionedScalar cp1("cp", dimCp, phase1Dict);
const dimensionedScalar cp2("cp", dimCp, phase2Dict);
const dimensionedScalar kappa1("kappa", dimKappa, phase1Dict);
const dimensionedScalar kappa2("kappa", dimKappa, phase2Dict);

Info<< "Reading field T\n" << endl;
volScalarField T
(
    IOobject("T", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

volScalarField rhoCp
(
    IOobject("rhoCp", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    alpha1*rho1*cp1 + alpha2*rho2*cp2
);
rhoCp.oldTime();

volScalarField kappa
(
    IOobject("kappa", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    alpha1*kappa1 + alpha2*kappa2
);

surfaceScalarField rhoCpPhi
(
    IOobject("rhoCpPhi", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    fvc::interpolate(rhoCp)*phi
);


// --- surface tension sigma(T) (Eq. 25) and the Marangoni force (Eq. 83) -----------------------

const dimensionedScalar sigma0("sigma", dimForce/dimLength, mixture);
const dimensionedScalar dSigmadT("dSigmadT", dimForce/dimLength/dimTemperature, mixture);
const dimensionedScalar TSigma0("TSigma0", dimTemperature, mixture);
const label curvatureSmoothing(mixture.lookupOrDefault<label>("curvatureSmoothing", 0));
if (curvatureSmoothing < 0)
{
    FatalIOErrorInFunction(mixture)
        << "curvatureSmoothing " << curvatureSmoothing << ": a number of passes >= 0"
        << exit(FatalIOError);
}
Info<< "sigma(T) = " << sigma0.value() << " + " << dSigmadT.value()
    << " (T - " << TSigma0.value() << ") N/m, curvature from alpha1 smoothed "
    << curvatureSmoothing << " time(s)" << nl << endl;

volScalarField sigma
(
    IOobject("sigma", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    sigma0 + dSigmadT*(T - TSigma0)
);

volScalarField interfaceDelta
(
    IOobject("interfaceDelta", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    mag(fvc::grad(alpha1))
);

volVectorField Fmarangoni
(
    IOobject("Fmarangoni", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    mesh,
    dimensionedVector(dimForce/dimVolume, Zero)
);

volScalarField curvature
(
    IOobject("curvature", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedScalar(dimless/dimLength, Zero)
);

// the face force of the pressure equation: (F_n + F_t) . n_f (N/m^3), surfaceForces.H
surfaceScalarField surfaceForce
(
    IOobject("surfaceForce", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedScalar(dimForce/dimVolume, Zero)
);
