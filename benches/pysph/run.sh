#!/usr/bin/env bash
# pddo against PySPH on the square droplet (issue 8). Idempotent:
#   1. benches/pysph/.venv with PySPH and its build dependencies (pinned below), if missing;
#   2. target/release/pddo (cargo build --release);
#   3. benches/pysph/compare.py: PySPH and pddo runs, one table (see README.md).
# Usage: benches/pysph/run.sh [compare.py options: --steps 500 --threads 1,2 --error-time 0.5 ...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
py="${PYTHON:-python3.11}"

# Versions that build and run together on Python 3.11 (Debian 12, gcc 12). PySPH 1.0b2's
# setup.py cythonizes against cyarray's .pxd files, so cyarray, compyle and Cython must be in
# the venv before it (hence --no-build-isolation).
PINS_BUILD=("cython==3.0.12" "numpy==2.4.6" "mako==1.4.3" "setuptools" "wheel")
PINS_DEPS=("cyarray==1.2" "compyle==0.9.1" "pytools==2026.1.1" "beaker==1.14.1")
PIN_PYSPH="pysph==1.0b2"

fail() { echo "benches/pysph/run.sh: $*" >&2; exit 1; }

if ! "$venv/bin/python" -c "import pysph, compyle, cyarray" 2>/dev/null; then
    command -v "$py" >/dev/null || fail "no $py (set PYTHON=...)"
    command -v gcc >/dev/null || fail "PySPH needs a C/C++ compiler with OpenMP: apt-get install g++"
    echo "installing PySPH into $venv (compiles its Cython extensions: several minutes)"
    [ -x "$venv/bin/python" ] || "$py" -m venv "$venv" || fail "could not create $venv"
    pip=("$venv/bin/python" -m pip install --disable-pip-version-check -q)
    "${pip[@]}" --upgrade pip || fail "pip upgrade failed"
    "${pip[@]}" "${PINS_BUILD[@]}" || fail "could not install ${PINS_BUILD[*]}"
    "${pip[@]}" --no-build-isolation "${PINS_DEPS[@]}" || fail "could not install ${PINS_DEPS[*]}"
    nice "${pip[@]}" --no-build-isolation "$PIN_PYSPH" ||
        fail "pip install $PIN_PYSPH failed (see the messages above)"
    "$venv/bin/python" -c "import pysph.examples.surface_tension.square_droplet" ||
        fail "PySPH installed but its square_droplet example does not import"
fi
echo "PySPH $("$venv/bin/python" -c 'import pysph; print(pysph.__version__)') in $venv"

(cd "$root" && nice cargo build --release --quiet) || fail "cargo build --release failed"

cd "$root"
exec nice "$venv/bin/python" "$here/compare.py" "$@"
