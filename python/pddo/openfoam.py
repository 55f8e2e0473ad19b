"""OpenFOAM interFoam cases from pddo scenes (OpenFOAM v1912, the Debian ``openfoam`` package).

``FoamProblem.from_scene(scene, cells)`` reads a two-fluid flow scene (``pddo.Scene``) and
``write_case(problem, directory)`` writes a complete case for interFoam, the algebraic VOF solver
of OpenFOAM (Weller's compressive MULES scheme; surface tension by the CSF model of Brackbill,
Kothe & Zemach, J. Comput. Phys. 100 (1992) 335; Deshpande, Anumolu & Trujillo, Comput. Sci.
Disc. 5 (2012) 014016 for the method and its validation):

- ``system/blockMeshDict``: the box [0, Lx] x [0, Ly] in ``cells`` x round(Ly / dx) square
  cells of side dx = Lx / cells, one cell (dx) thick with ``empty`` front and back (2D); patches
  ``bottom``, ``top``, ``left``, ``right`` (``cyclic`` pairs in the scene's periodic directions).
- ``constant/transportProperties``: ``phases (DROP OUTER)`` named after the scene's fluids:
  alpha1 = ``alpha.DROP`` is the **second** fluid (the one the regions paint), the first fluid
  (the one that fills the box) is phase 2; rho and nu = mu / rho of each; sigma = the
  surface-tension coefficient (0 without ``[effects.surface_tension]``).
- ``constant/g``: ``[effects.gravity]`` acceleration (zero without it);
  ``constant/turbulenceProperties``: laminar.
- ``0/U``: the initial velocity; walls ``noSlip`` (no-slip), ``slip`` (free-slip),
  ``movingWallVelocity`` (a moving wall [u, v]), ``partialSlip`` with ``valueFraction`` =
  (dx/2) / (L + dx/2) (a Navier slip length L: the face velocity L / (L + dx/2) of the cell's,
  the linear profile through the cell centre with u = L du/dn at the wall). ``0/p_rgh``: zero,
  ``fixedFluxPressure`` on walls. ``0/alpha.DROP``: the cell area fractions of the second fluid, by sub-sampling each cell
  on ``SAMPLES`` x ``SAMPLES`` points painted like the pddo lattice (``pddo.heat.paint``: the
  first fluid everywhere, each region repaints what it covers, in order), which is exact for
  rectangles on cell faces and within 1 / SAMPLES of a cell for a curved boundary crossing it;
  walls ``zeroGradient`` (90 degrees), or ``constantAlphaContactAngle`` on the walls of
  ``[effects.wetting]`` with theta0 measured through alpha.DROP (the scene's contact angle when
  its wetting fluid is the second fluid, 180 degrees minus it otherwise).
- ``system/controlDict``: endTime = run.end_time, written every run.output_interval
  (``adjustableRunTime``), adaptive steps at maxCo = maxAlphaCo = ``foamdicts.COURANT`` and at most half
  the capillary limit sqrt((rho1 + rho2) dx^3 / (4 pi sigma)) (Brackbill et al. 1992, Eq. 61;
  Denner & van Wachem, J. Comput. Phys. 285 (2015) 24).
- ``system/fvSchemes``, ``system/fvSolution``: the laminar damBreak tutorial of v1912, with
  ``pRefCell 0; pRefValue 0;`` (a closed box fixes no pressure level) and the interface normal
  (``nHat``, whose divergence is the CSF curvature) from point-interpolated face values
  (``Gauss pointLinear``): on the static drop at R/dx 16 its jump is 12 % below sigma / R,
  against 18 % with the cell-face ``Gauss linear`` of the tutorial.
- ``Allrun``: the explicit steps (Debian has no RunFunctions): blockMesh, the cell centres and
  volumes of the mesh (``postProcess -func writeCellCentres|writeCellVolumes``), interFoam, each
  into ``log.STEP``; it sets ``WM_PROJECT_DIR=/usr/share/openfoam`` unless set.

A scene with ``[effects.heat]`` (and ``[effects.marangoni]`` with the temperature-dependent surface
tension of spec Eq. 25) is written for **interThermocapillaryFoam** (``foam-cases/solvers/``, built
by ``scripts/build_openfoam_solver.sh``: interFoam + the energy equation d(rho cp T)/dt +
div(rho cp U T) = div(k grad T) + the Marangoni force dsigma/dT (I - n n) grad T |grad alpha| of
Eq. 83, with sigma(T) in the normal CSF force), with these additions:

- ``0/T``: the initial temperature at the cell centres (uniform, or the scene's linear field);
  walls ``fixedValue`` (a Dirichlet ``temperature``) or ``zeroGradient`` (``"insulated"``).
- ``constant/transportProperties``: per phase ``cp`` and ``kappa`` (the scene's
  ``heat_capacity`` and ``conductivity``); ``sigma`` = sigma0 (``coefficient``), ``dSigmadT``
  (``temperature_coefficient``), ``TSigma0`` (``reference_temperature``), ``curvatureSmoothing 0``.
- ``system/fvSchemes``: ``div(rhoCpPhi,T) Gauss vanLeer``; ``system/fvSolution``: a ``T`` solver,
  and ``frozenFlow yes`` in PIMPLE for a scene without ``[effects.flow]`` (spec §6.4: conduction
  on the fixed interface, the force evaluated and written as ``Fmarangoni``).
- ``system/controlDict``: the capillary limit with the largest sigma(T) over the wall and initial
  temperatures; ``Allrun`` runs interThermocapillaryFoam.

Scenes the solvers cannot represent are refused with ``ValueError("FILE: KEY: MESSAGE")``: other
than two fluids, fluid names that are not OpenFOAM words, heat without a surface tension, a
sigma(T) without ``[effects.marangoni]`` (the solver always applies the tangential force of its
sigma(T)), a temperature-dependent surface tension without heat; ``from_scene(..., thermal=False)``
(the drop cross-check of ``pddo.checks.openfoam``) refuses heat and Marangoni as interFoam cannot run them. The solvers differ in one more way the
case cannot remove: pddo is weakly compressible (sound speed c0), interFoam incompressible.

The files are plain text (``pddo.foamdicts`` writes each dictionary; no foamlib needed to
generate): deterministic, so the committed cases of ``foam-cases/`` are checked by regenerating
them (``python -m pddo.openfoam``). foamlib reads every one back; its writer is not used, as
foamlib 1.7.10 (the last for Python 3.11) writes a 3-value scalar field as a uniform vector of
class volVectorField and cannot write the banner that says how to regenerate a case. ``case_files`` and ``write_case`` are this module's.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .foamdicts import case_files
from .heat import SIDES, paint

SAMPLES = 16
SUPPORTED_EFFECTS = ("flow", "gravity", "surface_tension", "wetting")
THERMAL_EFFECTS = ("heat", "marangoni")
THERMOCAPILLARY_SOLVER = "interThermocapillaryFoam"
WORD = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


@dataclass
class FoamProblem:
    """What the interFoam case of a scene needs."""

    name: str
    source: str
    size: tuple[float, float]
    cells: tuple[int, int]
    fluids: list[dict]  # [outer (fills the box), drop (alpha1)]: name, density, viscosity
    regions: list[dict]
    walls: dict[str, object]  # side -> "no-slip" | "free-slip" | [u, v] | {"slip_length": L}
    periodic: list[str]
    gravity: tuple[float, float]
    sigma: float
    velocity: tuple[float, float]
    end_time: float
    output_interval: float
    horizon: float  # pddo's delta / dx (the bulk margin of the pressure jump)
    wetting: dict | None  # {"theta0": degrees through alpha1, "walls": [...]}
    thermal: dict | None = None  # heat + Marangoni for interThermocapillaryFoam, see thermal_of
    flow: bool = True  # False: PIMPLE frozenFlow (heat and the force on the fixed interface)
    curvature_smoothing: int = 0  # passes of the smoothed CSF curvature (interThermocapillaryFoam)

    @staticmethod
    def from_scene(
        scene, cells: int | None = None, thermal: bool = True, curvature_smoothing: int = 0
    ) -> "FoamProblem":
        """Read a ``pddo.Scene``; ``cells`` across Lx (default Lx / the scene's spacing).

        ``curvature_smoothing`` N > 0 writes the case for interThermocapillaryFoam with the CSF
        curvature of alpha1 smoothed N times (``curvatureSmoothing N``); a scene without heat is
        then isothermal (``isothermal``). Refused with wetting walls, whose contact-angle
        correction the smoothed normal skips.

        With ``thermal`` (the default) a scene with ``[effects.heat]`` (and ``[effects.marangoni]``)
        is written for interThermocapillaryFoam; without it such a scene is refused (the drop
        cross-check of ``pddo.checks.openfoam`` compares interFoam runs only)."""
        source = str(scene.source)
        effects = scene.effects
        supported = SUPPORTED_EFFECTS + (THERMAL_EFFECTS if thermal else ())
        for effect in sorted(effects):
            if effect not in supported:
                raise ValueError(
                    f"{source}: effects.{effect}: interFoam cannot run it (no temperature equation or "
                    f"Marangoni force in the stock solver); the OpenFOAM cross-check supports "
                    f"{', '.join(SUPPORTED_EFFECTS)}"
                )
        heat = "heat" in effects
        if "flow" not in effects and not heat:
            raise ValueError(f"{source}: effects.flow: the OpenFOAM cross-check needs [effects.flow]")
        fluids = scene.fluids
        if len(fluids) != 2:
            raise ValueError(
                f"{source}: fluids: interFoam is a two-phase solver, the scene has {len(fluids)} fluid(s)"
            )
        for fluid in fluids:
            if not WORD.match(fluid["name"]):
                raise ValueError(
                    f"{source}: fluids.{fluid['name']}.name: not an OpenFOAM word "
                    "(a letter, then letters, digits or _)"
                )
        tension = effects.get("surface_tension", {})
        if tension.get("temperature_coefficient", 0.0) and not heat:
            raise ValueError(
                f"{source}: effects.surface_tension.temperature_coefficient: interFoam has a constant sigma"
            )
        domain = scene.domain
        lx, ly = (float(v) for v in domain["size"])
        n = int(round(lx / float(domain["spacing"]))) if cells is None else int(cells)
        if n < 4:
            raise ValueError(f"{source}: --cells: at least 4 cells across Lx, got {n}")
        dx = lx / n
        ny = int(round(ly / dx))
        if ny < 1 or abs(ny * dx - ly) > 1e-9 * ly:
            raise ValueError(f"{source}: domain.size: Ly = {ly:g} m is not a whole number of cells of {dx:g} m")
        wetting = None
        if "wetting" in effects:
            w = effects["wetting"]
            angle = float(w["contact_angle"])
            wetting = {
                "theta0": angle if w["fluid"] == fluids[1]["name"] else 180.0 - angle,
                "walls": list(w["walls"]),
            }
        if curvature_smoothing < 0 or int(curvature_smoothing) != curvature_smoothing:
            raise ValueError(f"{source}: --curvature-smoothing: a whole number >= 0, got {curvature_smoothing}")
        if curvature_smoothing and wetting is not None:
            raise ValueError(
                f"{source}: --curvature-smoothing: the smoothed curvature skips the contact-angle walls "
                "of effects.wetting; use 0 with wetting"
            )
        walls = {side: scene.walls[side]["velocity"] for side in SIDES if side in scene.walls}
        run = scene.run
        flow = "flow" in effects
        return FoamProblem(
            name=scene.name,
            source=source,
            size=(lx, ly),
            cells=(n, ny),
            fluids=[
                {"name": f["name"], "density": f["density"], "viscosity": f.get("viscosity") if flow else f.get("viscosity", 0.0)}
                for f in fluids
            ],
            regions=[dict(r) for r in scene.regions],
            walls=walls,
            periodic=list(domain.get("periodic", [])),
            gravity=tuple(float(g) for g in effects.get("gravity", {}).get("acceleration", [0.0, 0.0])),
            sigma=float(tension.get("coefficient", 0.0)),
            velocity=tuple(float(v) for v in scene.initial["velocity"]),
            end_time=float(run["end_time"]),
            output_interval=float(run["output_interval"]),
            horizon=float(domain["horizon"]),
            wetting=wetting,
            thermal=thermal_of(scene) if heat else (isothermal() if curvature_smoothing else None),
            flow=flow,
            curvature_smoothing=curvature_smoothing,
        )

    @property
    def spacing(self) -> float:
        return self.size[0] / self.cells[0]

    @property
    def drop(self) -> str:
        """The alpha1 phase: the second fluid."""
        return self.fluids[1]["name"]

    @property
    def outer(self) -> str:
        return self.fluids[0]["name"]

    def cell_centres(self) -> np.ndarray:
        """(nx ny, 2) centres in blockMesh order (x fastest)."""
        nx, ny = self.cells
        dx = self.spacing
        gx, gy = np.meshgrid((np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx)
        return np.column_stack([gx.ravel(), gy.ravel()])

    def alpha(self) -> np.ndarray:
        """(nx ny,) area fraction of the second fluid in each cell (SAMPLES^2 sub-samples)."""
        nx, ny = self.cells
        dx = self.spacing
        offsets = (np.arange(SAMPLES) + 0.5) / SAMPLES * dx
        names = [f["name"] for f in self.fluids]
        fraction = np.zeros((ny, nx))
        xs = np.arange(nx) * dx
        for j in range(ny):
            sx = (xs[:, None] + offsets[None, :]).ravel()
            sy = j * dx + offsets
            px, py = np.meshgrid(sx, sy)
            drop = paint(self.regions, names, px, py) == 1
            fraction[j] = drop.reshape(SAMPLES, nx, SAMPLES).mean(axis=(0, 2))
        return fraction.ravel()

    @property
    def solver(self) -> str:
        return THERMOCAPILLARY_SOLVER if self.thermal is not None else "interFoam"

    def largest_sigma(self) -> float:
        """sigma, or with sigma(T) its largest value over the wall and initial temperatures."""
        if self.thermal is None:
            return self.sigma
        t = self.thermal
        lx, ly = self.size
        corners = self.temperature_at(np.array([0.0, lx, 0.0, lx]), np.array([0.0, 0.0, ly, ly]))
        temperatures = [*corners, *(v for v in t["walls"].values() if v is not None)]
        return max(self.sigma + t["dsigma_dT"] * (T - t["T0"]) for T in temperatures)

    def temperature_at(self, x, y) -> np.ndarray:
        """The scene's initial temperature at (x, y)."""
        initial = self.thermal["initial"]
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if isinstance(initial, dict):
            (ax, ay), (gx, gy) = initial["at"], initial["gradient"]
            return initial["value"] + gx * (x - ax) + gy * (y - ay)
        return np.full(np.broadcast(x, y).shape, float(initial))

    def max_delta_t(self) -> float:
        """Half the capillary time-step limit (the output interval without surface tension)."""
        limit = self.output_interval
        sigma = self.largest_sigma()
        if sigma > 0:
            rho = sum(f["density"] for f in self.fluids)
            limit = min(limit, 0.5 * math.sqrt(rho * self.spacing**3 / (4 * math.pi * sigma)))
        return limit


def isothermal() -> dict:
    """The thermal data of a scene without heat run by interThermocapillaryFoam (for its smoothed
    curvature): a uniform T = 0 with insulated walls stays uniform whatever cp and k (1 here:
    k = 0 would make the harmonic face conductivity 0/0), and dsigma/dT = 0."""
    return {
        "walls": {side: None for side in SIDES},
        "initial": 0.0,
        "phases": [{"cp": 1.0, "kappa": 1.0}, {"cp": 1.0, "kappa": 1.0}],
        "dsigma_dT": 0.0,
        "T0": 0.0,
    }


def thermal_of(scene) -> dict:
    """The heat and Marangoni data of a scene with ``[effects.heat]`` (validated by ``pddo.Scene``):
    walls {side: Dirichlet K | None (insulated)}, the initial temperature (a number or the linear
    {value, at, gradient}), per phase [outer, drop] cp and k, dsigma/dT and T0 of Eq. 25.
    ``ValueError("FILE: KEY: MESSAGE")`` for what interThermocapillaryFoam cannot represent."""
    source = str(scene.source)
    effects = scene.effects
    tension = effects.get("surface_tension")
    if tension is None:
        raise ValueError(
            f"{source}: effects.surface_tension: {THERMOCAPILLARY_SOLVER} needs a surface tension "
            "(sigma0 of Eq. 25) with [effects.heat]"
        )
    coefficient = float(tension.get("temperature_coefficient", 0.0))
    if coefficient and "marangoni" not in effects:
        raise ValueError(
            f"{source}: effects.marangoni: {THERMOCAPILLARY_SOLVER} always applies the tangential force "
            "of a temperature-dependent sigma; a sigma(T) without [effects.marangoni] is not supported"
        )
    for fluid in scene.fluids:
        for key in ("conductivity", "heat_capacity"):
            if fluid.get(key) is None:
                raise ValueError(f"{source}: fluids.{fluid['name']}.{key}: required with [effects.heat]")
    walls = {}
    for side in SIDES:
        value = scene.walls[side]["temperature"] if side in scene.walls else "insulated"
        walls[side] = None if value == "insulated" else float(value)
    initial = scene.initial["temperature"]
    return {
        "walls": walls,
        "initial": dict(initial) if isinstance(initial, dict) else float(initial),
        "phases": [
            {"cp": float(f["heat_capacity"]), "kappa": float(f["conductivity"])} for f in scene.fluids
        ],
        "dsigma_dT": coefficient,
        "T0": float(tension.get("reference_temperature", 0.0)),
    }


def write_case(problem: FoamProblem, directory: Path) -> list[Path]:
    """Write the case into ``directory`` (created; existing files of the case overwritten)."""
    directory = Path(directory)
    written = []
    for relative, text in case_files(problem).items():
        path = directory / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        if relative == "Allrun":
            path.chmod(0o755)
        written.append(path)
    return written


def main(argv=None) -> int:
    """``python -m pddo.openfoam SCENE... [--out DIR] [--cells N]``: write foam-cases/NAME/."""
    import pddo

    parser = argparse.ArgumentParser(prog="python -m pddo.openfoam", description=__doc__.split("\n\n")[0])
    parser.add_argument("scenes", type=Path, nargs="+")
    parser.add_argument("--out", type=Path, default=Path("foam-cases"), help="parent directory (default foam-cases)")
    parser.add_argument("--cells", type=int, help="cells across Lx (default Lx / the scene's spacing)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    try:
        problems = [FoamProblem.from_scene(pddo.Scene.load(s, args.overrides), args.cells) for s in args.scenes]
    except (pddo.SceneError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    for problem in problems:
        write_case(problem, args.out / problem.name)
        print(f"{args.out / problem.name}: {problem.cells[0]}x{problem.cells[1]} cells", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
