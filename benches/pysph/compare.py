"""pddo against PySPH on the square droplet: throughput and Laplace pressure-jump error.

Run by `benches/pysph/run.sh` with the venv's python (PySPH installed there). Steps:

1. PySPH: one short run to compile the generated OpenMP extension (not timed), then the timed
   runs (`--max-steps`, OMP_NUM_THREADS = each of --threads). The wall time is PySPH's own
   "Run took" (Application.solve: the stepping and the first and last dumps, no setup and no
   compilation), read from its `square_droplet.info` (`cpu_time`). Each throughput run is
   repeated --repeats times and the fastest counts (the machine may be shared).
2. pddo: `pddo run` of the same setup with `--threads N` and `run.outputs=[]`; the wall time is
   `wall_seconds` of its summary.json (the time loop; no set-up).
3. The error runs (one per code, on the largest thread count) to --error-time; pressure jump:
   pddo's `pressure_jump.drop` (bulk points: no other-phase member within the horizon 3 dx);
   for PySPH the same definition on its output arrays (colour 0/1, minimum-image distances in
   the periodic box), R the area-equivalent radius of the drop. Error = |dp / (gamma / R) - 1|.

Setups (see README.md): "pysph-physics" is PySPH's example (one density 1, nu 0.2, c0 20,
sigma 1, periodic box) with pddo's 0.6 m drop, run by both codes at the same dt;
"pddo-spec" is pddo's cases/square_droplet.toml as it is (density ratio 10, walls), pddo only.
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SCENE = ROOT / "cases" / "square_droplet.toml"
APP = HERE / "pysph_square_droplet.py"
DX = 0.0125
N_POINTS = 6400
GAMMA = 1.0
BOX = 1.0

# pddo on PySPH's example physics (pysph.examples.surface_tension.square_droplet):
# rho0 = 1 everywhere, nu = 0.2 (mu = 0.2), c0 = 20, sigma = 1, periodic in x and y, and no
# density diffusion (the example has none).
PYSPH_PHYSICS = [
    "numerics.density_diffusion=0.0",
    'domain.periodic=["x","y"]',
    "fluids.outer.density=1.0",
    "fluids.outer.viscosity=0.2",
    "fluids.outer.sound_speed=20.0",
    "fluids.drop.density=1.0",
    "fluids.drop.viscosity=0.2",
    "fluids.drop.sound_speed=20.0",
]


def log(msg):
    print(msg, flush=True)


def run(cmd, env=None, logfile=None):
    log("  $ " + " ".join(str(c) for c in cmd))
    with open(logfile, "w") if logfile else open(os.devnull, "w") as out:
        p = subprocess.run([str(c) for c in cmd], env=env, stdout=out, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        tail = Path(logfile).read_text()[-3000:] if logfile else ""
        sys.exit(f"command failed ({p.returncode}): {' '.join(map(str, cmd))}\n{tail}")


# ---------------------------------------------------------------- PySPH
def pysph_run(out, threads, dt, steps=None, tf=None, reuse=False):
    if not (reuse and same_args(out / "square_droplet.info", dt, tf)):
        pysph_start(out, threads, dt, steps, tf)
    info = json.loads((out / "square_droplet.info").read_text())
    files = sorted(out.glob("square_droplet_*.npz"), key=lambda p: int(p.stem.split("_")[-1]))
    last = files[-1]
    count = int(last.stem.split("_")[-1])
    return {"wall": float(info["cpu_time"]), "steps": count, "last": last}


def same_args(info, dt, tf):
    """A completed PySPH run in this directory with this dt and tf (for --reuse)."""
    try:
        i = json.loads(info.read_text())
    except (OSError, ValueError):
        return False
    a = i.get("args", [])
    return (i.get("completed") and f"{dt:e}" in a and tf is not None and f"{tf:e}" in a)


def pysph_start(out, threads, dt, steps, tf):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [sys.executable, APP, "--openmp", "--timestep", f"{dt:e}", "-d", out,
           "--pfreq", "100000000", "-q"]
    if steps is not None:
        # tf beyond the last step: --max-steps ends the run
        cmd += ["--max-steps", str(steps), "--tf", f"{dt * (steps + 10):e}"]
    else:
        cmd += ["--tf", f"{tf:e}"]
    out.mkdir(parents=True, exist_ok=True)
    run(cmd, env=env, logfile=out / "stdout.log")


def pysph_jump(npz):
    from pysph.solver.utils import load

    data = load(str(npz))
    pa = data["arrays"]["fluid"]
    x, y, p, color = (pa.get(k) for k in ("x", "y", "p", "color"))
    m, rho = pa.get("m"), pa.get("rho")
    drop = color > 0.5
    horizon = 3.0 * DX * (1.0 + 1e-9)

    def min_dist(a, b):
        # minimum-image distance from each point of a to the nearest point of b (periodic box)
        best = np.full(a[0].size, np.inf)
        for s in range(0, b[0].size, 512):
            dx = a[0][:, None] - b[0][None, s:s + 512]
            dy = a[1][:, None] - b[1][None, s:s + 512]
            dx -= BOX * np.round(dx / BOX)
            dy -= BOX * np.round(dy / BOX)
            best = np.minimum(best, np.sqrt(dx * dx + dy * dy).min(axis=1))
        return best

    pin, pout = (x[drop], y[drop]), (x[~drop], y[~drop])
    bulk_in = min_dist(pin, pout) > horizon
    bulk_out = min_dist(pout, pin) > horizon
    jump = p[drop][bulk_in].mean() - p[~drop][bulk_out].mean()
    area = (m[drop] / rho[drop]).sum()
    radius = np.sqrt(area / np.pi)
    return {"time": float(data["solver_data"]["t"]), "jump": float(jump),
            "radius": float(radius), "bulk": [int(bulk_in.sum()), int(bulk_out.sum())]}


# ---------------------------------------------------------------- pddo
def pddo_run(pddo, out, threads, dt, end_time, sets, reuse=False):
    summary = out / "summary.json"
    if reuse and summary.exists():
        s = json.loads(summary.read_text())
        if s["status"] == "ok" and s["end_time"] == end_time and s["time_step"] == dt:
            return pddo_result(s)
    cmd = [pddo, "run", SCENE, "--out", out, "--threads", threads, "--quiet",
           "--set", "run.outputs=[]", "--set", f"run.end_time={end_time!r}",
           "--set", f"run.output_interval={end_time!r}",
           "--set", f"numerics.time_step={dt!r}"]
    for s in sets:
        cmd += ["--set", s]
    out.mkdir(parents=True, exist_ok=True)
    run(cmd, logfile=out / "stdout.log")
    s = json.loads(summary.read_text())
    if s["status"] != "ok":
        sys.exit(f"pddo run failed: {summary}")
    return pddo_result(s)


def pddo_result(s):
    final = s["final"]
    radius = final["fluids.drop.radius"] if "fluids.drop.radius" in final else None
    jump = final.get("pressure_jump.drop")
    if isinstance(final.get("fluids"), dict):
        radius = final["fluids"]["drop"]["radius"]
    if isinstance(final.get("pressure_jump"), dict):
        jump = final["pressure_jump"]["drop"]
    return {"wall": float(s["wall_seconds"]), "steps": int(s["steps"]),
            "points": int(s["points"]["fluid"]), "jump": jump, "radius": radius,
            "time": float(s["end_time"])}


def laplace_error(jump, radius):
    if jump is None or radius is None:
        return None
    return abs(jump * radius / GAMMA - 1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--pddo", default=str(ROOT / "target" / "release" / "pddo"))
    ap.add_argument("--out", default=str(ROOT / "runs" / "pysph-bench"))
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--steps", type=int, default=500, help="steps of the throughput runs")
    ap.add_argument("--repeats", type=int, default=3,
                    help="throughput runs per code and thread count; the fastest counts")
    ap.add_argument("--dt", type=float, default=8.0e-5,
                    help="common time step (pddo's scene value; PySPH's example would take 1.485e-4)")
    ap.add_argument("--error-time", type=float, default=0.4,
                    help="end time of the error runs (0: skip them)")
    ap.add_argument("--pysph-error-dt", type=float, default=1.485e-4,
                    help="PySPH's time step in its error run (default: the example's own, "
                         "0.9 min(0.25 h/(1.1 c0), 0.125 h^2/nu); pddo's would blow up there)")
    ap.add_argument("--reuse", action="store_true",
                    help="keep the error runs already in OUT with the same parameters")
    ap.add_argument("--json", default=None, help="write the rows here (default OUT/results.json)")
    args = ap.parse_args()
    out = Path(args.out)
    threads = [int(t) for t in args.threads.split(",")]
    rows = []

    log("PySPH: compile run (not timed)")
    pysph_run(out / "pysph-compile", threads[0], args.dt, steps=2)

    def best(runs):
        # the fastest of the repeats: the least disturbed by other jobs on a shared machine
        return min(runs, key=lambda r: r["wall"])

    for t in threads:
        log(f"PySPH: {args.steps} steps, OMP_NUM_THREADS={t}, {args.repeats} repeats")
        r = best([pysph_run(out / f"pysph-t{t}-{k}", t, args.dt, steps=args.steps)
                  for k in range(args.repeats)])
        rows.append(dict(code="PySPH", setup="pysph-physics", threads=t, particles=N_POINTS,
                         steps=r["steps"], wall=r["wall"], error=None))
        log(f"pddo: {args.steps} steps, --threads {t}, {args.repeats} repeats")
        for setup, sets in (("pysph-physics", PYSPH_PHYSICS), ("pddo-spec", [])):
            r = best([pddo_run(args.pddo, out / f"pddo-{setup}-t{t}-{k}", t, args.dt,
                               args.dt * args.steps, sets) for k in range(args.repeats)])
            rows.append(dict(code="pddo", setup=setup, threads=t, particles=r["points"],
                             steps=r["steps"], wall=r["wall"], error=None))

    errors = {}
    if args.error_time > 0:
        t = threads[-1]
        log(f"error runs to t = {args.error_time} s on {t} threads")
        r = pysph_run(out / "pysph-error", t, args.pysph_error_dt, tf=args.error_time,
                      reuse=args.reuse)
        j = pysph_jump(r["last"])
        errors[("PySPH", "pysph-physics")] = dict(j, steps=r["steps"], wall=r["wall"])
        for setup, sets in (("pysph-physics", PYSPH_PHYSICS), ("pddo-spec", [])):
            p = pddo_run(args.pddo, out / f"pddo-{setup}-error", t, args.dt, args.error_time, sets,
                         reuse=args.reuse)
            errors[("pddo", setup)] = dict(time=p["time"], jump=p["jump"], radius=p["radius"],
                                           steps=p["steps"], wall=p["wall"])
        for key, e in errors.items():
            e["error"] = laplace_error(e["jump"], e["radius"])
            e["laplace"] = GAMMA / e["radius"]
    for row in rows:
        e = errors.get((row["code"], row["setup"]))
        row["error"] = None if e is None else e["error"]
        row["rate"] = row["particles"] * row["steps"] / row["wall"]

    def pysph_rate(t):
        return next(r["rate"] for r in rows if r["code"] == "PySPH" and r["threads"] == t)

    head = (f"{'code':<6} {'setup':<14} {'threads':>7} {'particles':>9} {'steps':>6} "
            f"{'wall s':>8} {'pt-steps/s':>11} {'pddo/PySPH':>10} {'dp error':>9}")
    lines = [head]
    for r in rows:
        ratio = r["rate"] / pysph_rate(r["threads"])
        err = "-" if r["error"] is None else f"{100 * r['error']:.1f} %"
        lines.append(f"{r['code']:<6} {r['setup']:<14} {r['threads']:>7} {r['particles']:>9} "
                     f"{r['steps']:>6} {r['wall']:>8.2f} {r['rate']:>11.3e} "
                     f"{ratio if r['code'] == 'pddo' else 1.0:>10.2f} {err:>9}")
    if errors:
        lines.append("")
        lines.append(f"pressure jump at t = {args.error_time} s ({threads[-1]} threads; dt: pddo "
                     f"{args.dt:g}, PySPH {args.pysph_error_dt:g}): dp, gamma/R, R, error")
        for (code, setup), e in errors.items():
            lines.append(f"  {code:<6} {setup:<14} dp = {e['jump']:.4f} Pa  gamma/R = "
                         f"{e['laplace']:.4f} Pa  R = {e['radius']:.5f} m  error = "
                         f"{100 * e['error']:.1f} %  ({e['steps']} steps, {e['wall']:.1f} s)")
    load = os.getloadavg()
    lines.append(f"load average at the end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} "
                 f"({os.cpu_count()} cores)")
    table = "\n".join(lines)
    print()
    print(table)
    (out / "table.txt").write_text(table + "\n")
    res = {"rows": rows, "errors": [dict(code=c, setup=s, **e) for (c, s), e in errors.items()],
           "dt": args.dt, "pysph_error_dt": args.pysph_error_dt, "steps": args.steps, "repeats": args.repeats, "error_time": args.error_time,
           "loadavg": load, "date": time.strftime("%Y-%m-%d %H:%M:%S")}
    Path(args.json or out / "results.json").write_text(json.dumps(res, indent=1, default=str))


if __name__ == "__main__":
    main()
