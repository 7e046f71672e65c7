#!/usr/bin/env bash
# Installs the Debian packages placewise needs (scripts/install-deps.sh), then configures and
# builds it in build/ (Release, two jobs). Re-running only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
