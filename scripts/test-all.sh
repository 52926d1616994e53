#!/usr/bin/env bash
# Every test of wec, in order: the Rust workspace (cargo test), then the Python checks in
# tests/python (pytest, in a virtual environment made here from tests/python/requirements.txt).
# A missing tool is an error, never a skip: this script needs cargo and CPython >= 3.9 with venv.
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "test-all: $*" >&2; exit 1; }
command -v cargo >/dev/null 2>&1 || fail "cargo not found: install Rust (rustup) first"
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
"$venv/bin/python" -m pip install -q --disable-pip-version-check -r tests/python/requirements.txt
# pytest exits 5 when it collects nothing: that is a failure here too (set -e).
"$venv/bin/python" -m pytest tests/python -q
