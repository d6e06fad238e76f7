#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build (Release), run the default scenario
# end to end as separate processes (recorded), write its report, and print where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
out=${1:-results/default}
build/release/bin/constellation run scenarios/default.yaml --out "$out" --plot
echo "results: $(cd "$out" && pwd)/summary.json, recording.mcap, report/index.html (and logs/)"
