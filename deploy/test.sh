#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install what is missing, configure, build, run every test
# (unit tests of the models and the scenario loader, multi-process integration tests) with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
cmake --workflow --preset release
