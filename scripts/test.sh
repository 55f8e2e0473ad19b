#!/usr/bin/env bash
# The test command: set up, build in release mode, run the Rust suite and the Python checks.
# The long validation runs (ignored in a plain `cargo test`) are scripts/validate.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked
status=0
cargo test --release --locked || status=$?
PDDO_BIN="$PWD/target/release/pddo" .venv/bin/python -m pytest -q tests/python || status=$?
if [ "$status" -ne 0 ]; then
    echo "failed: cargo test / pytest (exit $status)" >&2
    exit 1
fi
