#!/usr/bin/env bash
# The whole test suite once more, built with AddressSanitizer and
# UndefinedBehaviorSanitizer (MARSSIM_SANITIZE=ON) into build-sanitize/.
# -O1 keeps the build and the run fast enough for CI while the reports keep
# file:line (-g1). Any sanitizer report fails the test that caused it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --tests
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release -DMARSSIM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG"
cmake --build build-sanitize -j"$(nproc)"
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)"
