#!/usr/bin/env bash
# Every test of wec, in order: the Rust workspace (cargo test), then the Python checks in
# tests/python and the tests of the Python package (crates/wec-py/tests), with pytest in a
# virtual environment made here from tests/python/requirements.txt and
# crates/wec-py/requirements.txt (the package's wheel is built with maturin in the same cargo
# target directory, so only the extension module itself is compiled again, and installed
# there), then Capytaine 3.0's post-processing on wec's datasets (tests/capytaine, in a venv
# of its own: capytaine needs pandas < 3), then the browser test of `wec report` in tests/browser (headless Chromium driven by
# playwright-core, pinned in tests/browser/package-lock.json and installed here by `npm ci`).
# A missing tool is an error, never a skip: this script needs cargo, CPython >= 3.9 with venv,
# node >= 18 with npm, and Chromium at /usr/bin/chromium or $CHROMIUM (Debian: apt-get install
# -y chromium; .ci/run installs it).
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "test-all: $*" >&2; exit 1; }
command -v cargo >/dev/null 2>&1 || fail "cargo not found: install Rust (rustup) first"
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
[ -x "$CHROMIUM" ] || fail "no Chromium at $CHROMIUM: the browser test needs it (Debian: apt-get install -y chromium, or set CHROMIUM=...)"
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 \
  || fail "node and npm not found: the browser test needs node >= 18 (Debian: apt-get install -y nodejs npm)"
PY=${PYTHON:-python3}
command -v "$PY" >/dev/null 2>&1 || fail "$PY not found: the Python tests need CPython >= 3.9 (set PYTHON=...)"
"$PY" -c 'import sys, venv; sys.exit(sys.version_info < (3, 9))' \
  || fail "$PY is older than 3.9 or lacks the venv module"

echo "== Rust: cargo test --release --workspace"
cargo test --release --workspace

echo "== the wec binary for the Python tests"
cargo build --release -q -p wec-cli
target=${CARGO_TARGET_DIR:-target}
export WEC_BIN
WEC_BIN="$(cd "$target/release" && pwd)/wec"
[ -x "$WEC_BIN" ] || fail "no wec binary at $WEC_BIN"

echo "== Python: venv .venv-test, pytest tests/python"
venv=.venv-test
[ -x "$venv/bin/python" ] || "$PY" -m venv "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check \
  -r tests/python/requirements.txt -r crates/wec-py/requirements.txt

echo "== Python package: maturin build, install the wheel into $venv"
wheels="$target/wheels"
rm -f "$wheels"/wec-*.whl
"$venv/bin/maturin" build --release -q -m crates/wec-py/Cargo.toml --out "$wheels" \
  --interpreter "$venv/bin/python"
wheel=$(ls -t "$wheels"/wec-*.whl 2>/dev/null | head -n 1)
[ -n "$wheel" ] || fail "maturin built no wheel into $wheels"
"$venv/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$wheel"

# pytest exits 5 when it collects nothing: that is a failure here too (set -e).
"$venv/bin/python" -m pytest tests/python crates/wec-py/tests -q

echo "== Capytaine's post-processing on wec's datasets: venv .venv-capytaine, tests/capytaine"
cvenv=.venv-capytaine
[ -x "$cvenv/bin/python" ] || "$PY" -m venv "$cvenv"
"$cvenv/bin/python" -m pip install -q --disable-pip-version-check -r tests/capytaine/requirements.txt
"$cvenv/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$wheel"
"$cvenv/bin/python" -m pytest tests/capytaine -q

echo "== browser: tests/browser (wec report in headless Chromium)"
(cd tests/browser && npm ci --silent --no-audit --no-fund)
CHROMIUM="$CHROMIUM" BROWSER_TEST_OUT="$target/browser-test" node tests/browser/report.test.mjs
