#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a passing test suite: installs what is
# missing (Debian packages, the pinned npm packages of the browser tests), builds, runs ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh test
if [ -f tests/e2e/package-lock.json ]; then
  (cd tests/e2e && { [ -d node_modules ] || npm ci --no-audit --no-fund --silent; })
fi
scripts/build.sh
cd "${LITSTREAM_BUILD_DIR:-build}"
ctest --output-on-failure --timeout 600 -j2 "$@"
