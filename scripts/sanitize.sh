#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer: installs clang 14,
# builds everything in build-sanitize/ (Release, ASan + UBSan, the fuzz targets too), runs ctest.
# Any sanitizer report fails its test. Extra arguments go to ctest (-R scene, -j1, ...).
# About 25 minutes on 2 cores from scratch.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --sanitizers
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DPLACEWISE_SANITIZE=ON -DPLACEWISE_FUZZ=ON -DPLACEWISE_BUILD_PYTHON=OFF -DPLACEWISE_BUILD_BENCH=OFF
cmake --build build-sanitize -j2
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-sanitize -j2 --output-on-failure "$@"
