#!/usr/bin/env bash
# The test command: set up, build in release mode, run the Rust suite and the Python checks.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked
cargo test --release --locked
# the long validation runs (ignored in a plain `cargo test`); the ignored tests not named here
# are targets not met yet (see their reasons)
cargo test --release --locked --test suite -- --ignored \
    static_drop_at_r_over_dx_32 square_droplet_relaxes_to_the_laplace_circle \
    thermocapillary_migration_reaches_the_confined_plateau \
    density_ratio_1000_migration_stays_stable
PDDO_BIN="$PWD/target/release/pddo" .venv/bin/python -m pytest -q tests/python
