#!/usr/bin/env bash
# The real-browser check of `capsim run --html`: installs what it needs if
# missing (Debian's chromium, playwright-core pinned in package.json; never a
# downloaded browser build), renders a report and loads it from file://.
# Screenshots go to target/browser/.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
if ! [ -x /usr/bin/chromium ] || ! command -v npm >/dev/null; then
  echo "browser check: installing chromium and npm (apt-get)"
  as_root apt-get update -q
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -q chromium nodejs npm
fi
if ! [ -d tests/browser/node_modules/playwright-core ]; then
  echo "browser check: installing playwright-core (npm)"
  (cd tests/browser && npm install --no-audit --no-fund --no-package-lock)
fi

out=target/browser
rm -rf "$out/run"
cargo build --release --quiet
./target/release/capsim run paper-fig6-rho0.9 --engine both --set run.duration_periods=10 \
  --html --out "$out/run" -q
node tests/browser/check.mjs "$out/run/report.html" "$out"
echo "screenshots: $root/$out/"
