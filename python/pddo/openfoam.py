"""OpenFOAM interFoam cases from pddo scenes (OpenFOAM v1912, the Debian ``openfoam`` package).

``FoamProblem.from_scene(scene, cells)`` reads a two-fluid flow scene (``pddo.Scene``) and
``write_case(problem, directory)`` writes a complete case for interFoam (algebraic VOF with
MULES, CSF surface tension: Brackbill, Kothe & Zemach, J. Comput. Phys. 100 (1992) 335;
Deshpande, Anumolu & Trujillo, Comput. Sci. Disc. 5 (2012) 014016), or, for a scene with
``[effects.heat]``, for interThermocapillaryFoam (``foam-cases/solvers/``: interFoam with the
energy equation and the Marangoni force of spec Eq. 83).

The box is one cell thick (2D), ``cells`` x round(Ly / dx) square cells; alpha1 is the scene's
second fluid, initialised from sub-sampled cell fractions painted like the pddo lattice; walls
map to noSlip / slip / movingWallVelocity / partialSlip and, on wetting walls,
constantAlphaContactAngle. Scenes the solvers cannot represent are refused with
``ValueError("FILE: KEY: MESSAGE")``. The files are plain, deterministic text (``pddo.foamdicts``),
so the committed ``foam-cases/`` are checked by regenerating them (``python -m pddo.openfoam``);
foamlib reads every one back.

Every dictionary, the boundary conditions and the refusals: ``docs/crosschecks.md``.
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
