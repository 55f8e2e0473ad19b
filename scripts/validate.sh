#!/usr/bin/env bash
# The long validation runs (the suite's ignored tests, 30-40 min on 2 cores): run before a
# result is reported; CI runs scripts/test.sh, which keeps one representative per effect.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
RAYON_NUM_THREADS=1 cargo test --release --locked --test suite -- --ignored --test-threads 2 "$@"
