#!/usr/bin/env bash
# The robustness matrix (tests/robustness): every seeded scene on the defaults, one JSON line
# each into target/robustness.jsonl, then docs/robustness.md and docs/robustness.png from them.
# Hours at one thread (each scene up to 3e8 point-steps; the heavy drop 3.8e8). Exit 1 when a
# scene fails its checks.
set -euo pipefail
cd "$(dirname "$0")/.."
out="$PWD/target/robustness.jsonl"
status=0
PDDO_ROBUSTNESS_OUT="$out" cargo test --release --locked --test robustness -- --ignored \
    --exact whole_matrix --nocapture || status=$?
.venv/bin/python scripts/robustness_report.py "$out" docs/robustness.md docs/robustness.png
exit "$status"
