#!/usr/bin/env bash
# The test command: set up, build in release mode, run the Rust suite and the Python checks.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked
cargo test --release --locked
PDDO_BIN="$PWD/target/release/pddo" .venv/bin/python -m pytest -q tests/python
