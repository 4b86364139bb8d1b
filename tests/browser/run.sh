#!/usr/bin/env bash
# The real-browser check of `capsim run --html`: installs what it needs if
# missing (Debian's chromium, playwright-core pinned in package.json; never a
# downloaded browser build), renders a report and loads it from file://.
# Screenshots go to target/browser/.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
# Only what is missing: a machine's own Node.js (NodeSource's, say) comes
# with npm and conflicts with Debian's npm package.
missing=()
[ -x /usr/bin/chromium ] || missing+=(chromium)
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "browser check: installing ${missing[*]} (apt-get)"
  as_root apt-get update -q
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -q "${missing[@]}"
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
