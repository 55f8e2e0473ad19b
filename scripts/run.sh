#!/usr/bin/env bash
# The main job: set up, build, and run a case (default: the spec §6.4 conduction case).
# Usage: scripts/run.sh [cases/NAME.toml] [pddo run options...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked
case_file="${1:-cases/marangoni_layer.toml}"
shift || true
target/release/pddo check "$case_file"
target/release/pddo run "$case_file" "$@"
