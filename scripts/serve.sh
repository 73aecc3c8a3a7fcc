#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a running server: installs what is missing,
# builds, and serves. Arguments go to `litstream serve` (default: 127.0.0.1:8080).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh build
scripts/build.sh
exec "${LITSTREAM_BUILD_DIR:-build}/litstream" serve "$@"
