#!/usr/bin/env bash
# The Python package's tests: a venv under target/py-venv, maturin, NumPy and
# pytest from PyPI, `pip install ./python` (maturin builds the extension into
# the repo's target/, reusing the compiled dependencies), the CLI binary the
# tests compare against (`cargo build --release`), then pytest. Exits
# non-zero on any failure, and when pytest collects no test (its exit 5).
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$REPO"
export CARGO_TARGET_DIR="$REPO/target"
export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-2}"
VENV="$REPO/target/py-venv"

[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "maturin>=1.9.4,<2" numpy pytest
# --force-reinstall --no-deps: rebuild and reinstall capsim even when its version is unchanged.
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps ./python
cargo build --release

set +e
"$VENV/bin/python" -m pytest -q python/tests "$@"
code=$?
set -e
if [ "$code" -eq 5 ]; then
    echo "python/tests/run.sh: pytest collected no tests" >&2
    exit 1
fi
exit "$code"
