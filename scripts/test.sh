#!/usr/bin/env bash
# The whole test suite: set-up (scripts/bootstrap.sh), then every CTest test
# (GoogleTest units, deck tests serial and on 2 MPI ranks, validation, plugin smoke tests, pytest).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/bootstrap.sh
cd build
# fail when a test fails or when no test ran
ctest --output-on-failure --no-tests=error -j "$(nproc)" "$@"
