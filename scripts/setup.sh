#!/usr/bin/env bash
# Install what pddo needs on a fresh Debian machine (idempotent): the HDF5 C library for the
# hdf5 crate, OpenFOAM v1912 (Debian's openfoam: interFoam for `pddo crosscheck openfoam`) with
# interThermocapillaryFoam built against it (scripts/build_openfoam_solver.sh), and a
# Python virtual environment (.venv) with numpy, h5py, meshio, matplotlib, FiPy, scikit-fem,
# foamlib, pyvista, pytest and maturin, into which the pddo Python package (python/) is built;
# ParaView's pvpython with xvfb for the client tests.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
for pkg in libhdf5-dev pkg-config openfoam build-essential; do
    dpkg -s "$pkg" >/dev/null 2>&1 || need_apt+=("$pkg")
done
if [ ${#need_apt[@]} -gt 0 ]; then
    echo "setup: installing ${need_apt[*]} (apt)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

# ParaView 5.11 (pvpython) and an X server for off-screen rendering, for tests/python/test_clients.py
need_viewer=()
for pkg in paraview python3-paraview xvfb xauth; do
    dpkg -s "$pkg" >/dev/null 2>&1 || need_viewer+=("$pkg")
done
if [ ${#need_viewer[@]} -gt 0 ]; then
    echo "setup: installing ${need_viewer[*]} (apt, about 2 min)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need_viewer[@]}" >/dev/null
fi

# the Marangoni solver for OpenFOAM (source package, wmake, solver; cached in .openfoam-src/)
scripts/build_openfoam_solver.sh

if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv"
    python3 -m venv .venv
fi
if ! .venv/bin/python -c "import meshio, h5py, numpy, pytest, matplotlib, fipy, skfem, foamlib, maturin, pyvista" >/dev/null 2>&1; then
    echo "setup: installing Python packages into .venv"
    .venv/bin/pip install -q --disable-pip-version-check -r python/requirements-test.txt
fi

# The pddo package (pyo3 extension + python/pddo), editable: rebuilt on every call, which cargo
# keeps quick when nothing changed.
echo "setup: building the pddo Python package into .venv (maturin)"
VIRTUAL_ENV="$PWD/.venv" .venv/bin/maturin develop --release --locked -q -m python/Cargo.toml
