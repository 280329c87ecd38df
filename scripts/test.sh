#!/usr/bin/env bash
# Set-up, build, and run every test (unit, integration, headless Blender). Tests that need the
# optional third-party samples in ../shared/data skip when that folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j "${GESTUREGEN_JOBS:-$(nproc)}" "$@"
