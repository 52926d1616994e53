"""wec.sweep: local Rust threads against wec sweep (the same library), and a Dask
LocalCluster with 2 workers equal to the local run bit for bit (each task one shard of the
cells; shards merge by the library's merge, proved bit-identical by its own tests)."""
import json
import os
import pathlib
import subprocess

import numpy as np
import pandas as pd
import pytest

import wec

REPO = pathlib.Path(__file__).resolve().parents[3]
CASE = REPO / "examples" / "rm3-sweep.toml"
CLUSTERS = REPO / "data" / "sites" / "pacwave_cluster_32.csv"


@pytest.fixture(scope="module")
def sea_states():
    t = pd.read_csv(CLUSTERS)
    cols = {c.lower(): c for c in t.columns}
    hs = cols.get("hm0") or cols.get("hs")
    te = cols.get("te")
    w = cols.get("weights") or cols.get("weight")
    return pd.DataFrame({"hs": t[hs], "te": t[te], "weight": t[w]}).head(12)


@pytest.fixture(scope="module")
def local(sea_states):
    return wec.sweep(wec.Case(CASE), sea_states, progress=False)


def test_local_sweep_equals_wec_sweep(local, sea_states, tmp_path):
    exe = os.environ.get("WEC_BIN") or str(REPO / "target" / "release" / "wec")
    csv = tmp_path / "cells.csv"
    sea_states.to_csv(csv, index=False)
    out = tmp_path / "cli.json"
    r = subprocess.run([exe, "sweep", str(CASE), "--sea-states", str(csv), "--out", str(out), "--quiet", "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    cli = json.loads(out.read_text())
    for key in ("cells", "power_matrix", "maep_kwh", "mean_power", "complete"):
        assert local.raw[key] == cli[key], key
    assert local.maep_kwh > 0
    pm = local.power_matrix()
    assert pm.shape == (len(local.raw["power_matrix"]["hs_edges"]) - 1, len(local.raw["power_matrix"]["te_edges"]) - 1)
    # MAEP = Σ P f · 8766 h from the cells themselves.
    cells = local.cells()
    p = np.array([c["mean_power"] for c in local.raw["cells"]])
    f = np.array([c["cell"]["weight"] if "cell" in c else c["weight"] for c in local.raw["cells"]])
    assert local.maep_kwh == pytest.approx(np.sum(p * f) * 8766 / 1e3, rel=1e-12)
    assert len(cells) == len(sea_states)


def test_dask_local_cluster_equals_local_bit_for_bit(local, sea_states, monkeypatch):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, host="127.0.0.1") as cluster, \
            distributed.Client(cluster) as client:
        remote = wec.sweep(wec.Case(CASE), sea_states, client=client, chunks=5)
        assert remote.raw == local.raw
        assert remote.json_text == local.json_text
        # A case given by a relative path is rebuilt from its absolute path on the workers;
        # the result still names it as given.
        monkeypatch.chdir(REPO)
        rel = wec.Case("examples/rm3-sweep.toml")
        here = wec.sweep(rel, sea_states, progress=False)
        there = wec.sweep(rel, sea_states, client=client, chunks=3)
        assert there.json_text == here.json_text
        assert here.raw["meta"]["case"] == "examples/rm3-sweep.toml"


def test_sweep_bad_input():
    case = wec.Case(CASE)
    with pytest.raises(ValueError, match="optimize"):
        wec.sweep(case, {"hs": [1.0], "te": [8.0], "weight": [1.0]}, optimize="speed")
    with pytest.raises(ValueError):
        wec.sweep(case, {"hs": [-1.0], "te": [8.0], "weight": [1.0]})
    with pytest.raises(TypeError):
        wec.sweep(case, 42)
