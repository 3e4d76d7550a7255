#!/usr/bin/env bash
# Browser tests of `wheelrail explore` (tests/explorer/): installs Debian's chromium with
# apt-get and playwright-core with `npm ci` from the lockfile (no browser download), then runs
# `node --test` against the release binary, which it builds if it is missing.
#
# Usage: scripts/explorer_tests.sh            (from anywhere in the repository)
# Env:   CHROMIUM=/path/to/chromium  WHEELRAIL_BIN=/path/to/wheelrail  EXPLORER_TIMEOUT_MS=…
# Screenshots of each tested state land in target/explorer-shots/.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ -z "${CHROMIUM:-}" ] && ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update
    apt-get install -y --no-install-recommends chromium
  else
    sudo apt-get update
    sudo apt-get install -y --no-install-recommends chromium
  fi
fi
export CHROMIUM="${CHROMIUM:-$(command -v chromium)}"

if [ -z "${WHEELRAIL_BIN:-}" ]; then
  [ -x target/release/wheelrail ] || cargo build --release -p wheelrail-cli
  export WHEELRAIL_BIN="$PWD/target/release/wheelrail"
fi

(cd tests/explorer && npm ci --no-audit --no-fund)
node --test --test-concurrency=1 tests/explorer/
