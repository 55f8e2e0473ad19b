#!/usr/bin/env bash
# Compare two pddo builds bit for bit on fourteen shipped cases that cover every effect (heat on
# fixed points, flow, gravity, the wetting normals at t = 0, surface tension, wetting, Marangoni with and without flow), each
# cut to a few snapshots so that the whole comparison takes a few minutes:
#   scripts/compare_cases.sh OLD_PDDO NEW_PDDO
# Exit status 1 if any case differs (scripts/compare_builds.py prints the first difference).
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1
new=$2
compare() {
    local end=$1 interval=$2
    shift 2
    .venv/bin/python scripts/compare_builds.py "$old" "$new" "$@" \
        --set "run.end_time=$end" --set "run.output_interval=$interval"
}
compare_as_shipped() {
    .venv/bin/python scripts/compare_builds.py "$old" "$new" "$@"
}
status=0
compare 1.0 0.5 cases/conduction_plate.toml cases/conduction_bar.toml || status=1
compare 0.01 0.005 cases/conduction_layered.toml cases/conduction_inclusion.toml cases/marangoni_layer.toml || status=1
compare 0.002 0.001 cases/couette.toml cases/poiseuille.toml || status=1
compare 0.1 0.05 cases/hydrostatic.toml cases/static_drop.toml cases/square_droplet.toml || status=1
compare 0.01 0.005 cases/wetting_90.toml cases/wetting_150.toml || status=1
compare_as_shipped cases/triple_line_30.toml cases/triple_line_90.toml || status=1
compare 0.002 0.001 cases/thermocapillary_migration.toml || status=1
exit $status
