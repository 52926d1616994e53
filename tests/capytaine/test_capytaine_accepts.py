"""Capytaine 3.0's own post-processing accepts the datasets of ``wec.read_hydro`` and the
NetCDF files of ``wec.write_hydro``.

Run by scripts/test-all.sh in a venv of its own (tests/capytaine/requirements.txt) with the
wheel of crates/wec-py installed. The device is the cross-code cylinder (r = 0.35 m, draught
0.63 m, depth 3 m) from WAMIT's files in data/bem-formats.
"""

from pathlib import Path

import numpy as np
import xarray as xr
from capytaine.io.xarray import merge_complex_values
from capytaine.post_pro.rao import rao

import wec

REPO = Path(__file__).resolve().parents[2]
CYL = REPO / "data/bem-formats/cylinder/wamit/cyl.out"


def test_capytaine_rao_of_a_wec_dataset_is_physical():
    ds = wec.read_hydro(str(CYL))
    r = rao(ds, wave_direction=0.0)
    heave = np.abs(r.sel(radiating_dof="Heave").values)
    # A free-floating body follows long waves (heave RAO -> 1 as omega -> 0: excitation
    # -> rho g S, the hydrostatic stiffness, dominates the impedance) and is transparent
    # to short ones. Measured 1.000015 at the lowest and 3.2e-5 at the highest omega of
    # the file; bounds from the first neglected terms, O((omega^2 (m + A)/C33)) ~ 1e-4 at
    # omega = 0.06 rad/s.
    assert abs(heave[0] - 1.0) < 1e-3
    assert heave[-1] < 1e-3


def test_capytaine_reads_a_netcdf_file_wec_wrote(tmp_path):
    ds = wec.read_hydro(str(CYL))
    out = tmp_path / "cyl.nc"
    wec.write_hydro(ds, str(out))
    back = merge_complex_values(xr.open_dataset(out))
    a = rao(ds, wave_direction=0.0).values
    b = rao(back, wave_direction=0.0).values
    assert np.allclose(a, b, rtol=1e-9, atol=0.0)
