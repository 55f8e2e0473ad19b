"""Run two pddo binaries on the same scenes and compare their outputs bit for bit.

    .venv/bin/python scripts/compare_builds.py OLD_BIN NEW_BIN SCENE [SCENE ...] [--set KEY=VALUE]...

Each scene runs once per binary (one thread, so that the summation order is fixed) into a
temporary directory. The script compares every dataset and attribute of the HDF5 files and
every entry of summary.json except the wall-clock ones (timings, wall_seconds,
point_steps_per_second, peak_memory_bytes, threads, version), and prints one line per scene with
the number of equal datasets, or the first difference. `--ignore NAME` leaves out a dataset or
attribute (e.g. `/@scene`, the resolved scene text, when a build adds keys to it). Exit status 1
if any scene differs.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

CLOCK = {"timings", "wall_seconds", "point_steps_per_second", "peak_memory_bytes", "threads", "version"}


def run(binary: Path, scene: Path, out: Path, overrides: list[str]) -> Path:
    args = [str(binary), "run", str(scene), "--out", str(out), "--quiet", "--threads", "1"]
    for o in overrides:
        args += ["--set", o]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{binary} on {scene}: exit {done.returncode}\n{done.stderr}")
    return out


def datasets(path: Path) -> dict:
    found = {}
    with h5py.File(path, "r") as f:

        def visit(name, obj):
            for key, value in obj.attrs.items():
                found[f"{name}@{key}"] = np.asarray(value)
            if isinstance(obj, h5py.Dataset):
                found[name] = obj[()]

        f.visititems(visit)
        for key, value in f.attrs.items():
            found[f"/@{key}"] = np.asarray(value)
    return found


def summary(path: Path) -> dict:
    return {k: v for k, v in json.loads(path.read_text()).items() if k not in CLOCK}


def compare(old: Path, new: Path, ignore: set[str]) -> tuple[int, str | None]:
    a, b = summary(old / "summary.json"), summary(new / "summary.json")
    if a != b:
        keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        return 0, f"summary.json differs in {keys}"
    (h_old,) = old.glob("*.h5")
    (h_new,) = new.glob("*.h5")
    da, db = datasets(h_old), datasets(h_new)
    for name in ignore:
        da.pop(name, None)
        db.pop(name, None)
    if set(da) != set(db):
        return 0, f"datasets differ: {sorted(set(da) ^ set(db))[:5]}"
    for name in sorted(da):
        x, y = da[name], db[name]
        if x.shape != y.shape or x.dtype != y.dtype or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
            return 0, f"{name} differs"
    return len(da), None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("scenes", type=Path, nargs="+")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--ignore", action="append", default=[], metavar="NAME")
    args = parser.parse_args()
    failed = False
    with tempfile.TemporaryDirectory() as tmp:
        for i, scene in enumerate(args.scenes):
            old = run(args.old, scene, Path(tmp) / f"old{i}", args.overrides)
            new = run(args.new, scene, Path(tmp) / f"new{i}", args.overrides)
            equal, difference = compare(old, new, set(args.ignore))
            if difference:
                failed = True
                print(f"{scene}: DIFFERENT: {difference}")
            else:
                print(f"{scene}: identical ({equal} datasets and attributes, summary.json)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
