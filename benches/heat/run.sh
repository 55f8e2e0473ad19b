#!/usr/bin/env bash
# Time to accuracy of heat conduction against FiPy and scikit-fem (benches/heat/time_to_accuracy.py).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -q
PDDO_PYTHON="$PWD/.venv/bin/python" .venv/bin/python benches/heat/time_to_accuracy.py "$@"
