"""Shared fixtures: the `wec` binary (env WEC_BIN, set by scripts/test-all.sh)."""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def wec_bin() -> str:
    path = os.environ.get("WEC_BIN") or str(REPO / "target" / "release" / "wec")
    if not os.access(path, os.X_OK):
        pytest.fail(f"no wec binary at {path}: build it (cargo build --release -p wec-cli) or set WEC_BIN")
    return path


@pytest.fixture(scope="session")
def wec_json(wec_bin):
    """Run `wec ARGS... --json` and return the parsed object (fails on a non-zero exit)."""

    def run(*args: str) -> dict:
        out = subprocess.run([wec_bin, *args, "--json"], capture_output=True, text=True)
        assert out.returncode == 0, f"wec {' '.join(args)} exited {out.returncode}: {out.stderr}"
        return json.loads(out.stdout)

    return run
