"""wec.read_hydro / wec.write_hydro: Capytaine's dataset layout, cross-checked against the
files themselves as xarray opens them, and round trips through every writable format."""
import pathlib

import numpy as np
import pytest
import xarray as xr

import wec
from wec._hydro import VARIABLES, _merge_complex

DATA = pathlib.Path(__file__).resolve().parents[3] / "data"

CYL_NC = DATA / "bem-formats" / "capytaine" / "cylinder_hydrodynamics.nc"
CYL_NC4 = DATA / "bem-formats" / "capytaine" / "cylinder_netcdf4.nc"
RM3_NC = DATA / "rm3" / "rm3_capytaine_hydrodynamics.nc"
RM3_WAMIT = DATA / "rm3" / "rm3.out"

COORDS = ("omega", "radiating_dof", "influenced_dof", "wave_direction", "rho", "g", "water_depth",
          "freq", "period", "wavenumber", "wavelength")


def assert_same_as_file(ours, path):
    """`ours` equals xarray.open_dataset(path) (complex merged) on the rows wec keeps.

    The reader drops frequencies whose values the file leaves unsolved (NaN) and says so in
    the provenance; every other value must be bit for bit the file's (A, B, C, M pass
    unchanged; the excitation is conjugated twice, exp(-iωt) -> exp(+iωt) -> exp(-iωt)).
    """
    theirs = xr.open_dataset(path, engine="scipy")
    dropped = sorted(set(theirs.omega.values) - set(ours.omega.values))
    for w in dropped:
        row = theirs.sel(omega=w)
        assert any(np.isnan(row[v].values).any() for v in ("added_mass", "radiation_damping", "excitation_force")), w
        assert "dropped" in ours.attrs["source"]
    theirs = theirs.sel(omega=ours.omega.values)
    for v in VARIABLES:
        a = ours[v]
        b = _merge_complex(theirs[v]).transpose(*a.dims)
        assert a.dims == b.dims
        np.testing.assert_array_equal(a.values, b.values, err_msg=v)
        assert np.iscomplexobj(a.values) == v.endswith("force"), v
    for c in COORDS:
        a, b = ours[c].values, theirs[c].values
        assert a.dtype.kind == b.dtype.kind or (a.dtype.kind in "OU" and b.dtype.kind in "OU"), c
        if c in ("wavenumber", "wavelength"):
            # k solves ω² = g k tanh(kh): ours to rounding, Capytaine's finite-depth solver
            # stops at a relative residual of ~2e-9 (deep water: k = ω²/g exactly in both).
            np.testing.assert_allclose(a, b, rtol=1e-8, atol=0, err_msg=c)
        elif a.dtype.kind == "f":
            np.testing.assert_allclose(a, b, rtol=1e-15, atol=0, err_msg=c)
        else:
            np.testing.assert_array_equal(a, b, err_msg=c)
    w, k, h, g = ours.omega.values, ours.wavenumber.values, float(ours.water_depth), float(ours.g)
    th = np.tanh(k * h) if np.isfinite(h) else 1.0
    assert np.abs(w**2 - g * k * th).max() <= 1e-14 * (w**2).max()
    for c in ("omega", "radiating_dof", "influenced_dof", "wave_direction", "rho", "g", "water_depth"):
        np.testing.assert_array_equal(ours[c].values, theirs[c].values, err_msg=c)


def test_read_capytaine_cylinder_equals_open_dataset():
    ds = wec.read_hydro(CYL_NC)
    assert set(VARIABLES) <= set(ds.data_vars)
    assert ds.added_mass.dims == ("omega", "radiating_dof", "influenced_dof")
    assert ds.excitation_force.dims == ("omega", "wave_direction", "influenced_dof")
    assert ds.hydrostatic_stiffness.dims == ("influenced_dof", "radiating_dof")
    assert_same_as_file(ds, CYL_NC)


def test_read_capytaine_rm3_equals_open_dataset():
    # Capytaine's RM3 spar has negative surge/roll damping at high frequency (irregular
    # frequencies): the import checks refuse it as the CLI does, force=True accepts it.
    with pytest.raises(ValueError, match="negative radiation damping"):
        wec.read_hydro(RM3_NC)
    ds = wec.read_hydro(RM3_NC, force=True)
    assert ds.radiating_dof.values[0] == "rm3_float__Surge"
    assert_same_as_file(ds, RM3_NC)


def test_netcdf4_in_the_same_layout():
    # A NetCDF-4 (HDF5) Capytaine file of the same cylinder at 8 frequencies.
    a, b = wec.read_hydro(CYL_NC), wec.read_hydro(CYL_NC4)
    assert list(b.radiating_dof.values) == list(a.radiating_dof.values)
    assert b.omega.size == 8 and set(VARIABLES) <= set(b.data_vars)
    diag = np.einsum("wii->wi", b.radiation_damping.values)
    assert (diag >= -1e-9 * np.abs(diag).max()).all()


def test_excitation_is_froude_krylov_plus_diffraction():
    ds = wec.read_hydro(CYL_NC)
    scale = np.abs(ds.excitation_force).max()
    err = np.abs(ds.excitation_force - ds.Froude_Krylov_force - ds.diffraction_force).max()
    assert err <= 1e-12 * scale


def test_capytaine_convention_low_frequency_heave():
    """exp(-iωt) with the elevation as phase reference: the heave excitation tends to
    +ρgS = C33 with zero phase, and the surge excitation lags by 90° (Capytaine's sign)."""
    ds = wec.read_hydro(CYL_NC)
    low = ds.isel(omega=0, wave_direction=0)
    f3 = complex(low.excitation_force.sel(influenced_dof="Heave"))
    c33 = float(ds.hydrostatic_stiffness.sel(influenced_dof="Heave", radiating_dof="Heave"))
    assert abs(f3 - c33) < 0.05 * c33
    f1 = complex(low.excitation_force.sel(influenced_dof="Surge"))
    assert f1.imag < 0 and abs(f1.real) < abs(f1.imag)


def read_rm3_wamit():
    # No force: the import checks accept the set (the spar's yaw, whose damping is round-off
    # of either sign, radiates nothing and is not taken for a sign error).
    return wec.read_hydro(RM3_WAMIT)


def test_read_wamit_in_capytaine_layout():
    ds = read_rm3_wamit()
    assert "float__Heave" in ds.radiating_dof.values
    # WAMIT keeps .3fk/.3sc: the two parts add up to the total.
    assert "Froude_Krylov_force" in ds
    err = np.abs(ds.excitation_force - ds.Froude_Krylov_force - ds.diffraction_force).max()
    assert err <= 1e-6 * np.abs(ds.excitation_force).max()
    b = ds.radiation_damping.sel(radiating_dof="float__Heave", influenced_dof="float__Heave")
    assert float(b.min()) >= -0.01 * float(b.max())  # the import checks' noise threshold


@pytest.mark.parametrize("ext", ["nc", "json", "out", "h5"])
def test_write_read_round_trip(tmp_path, ext):
    ds = wec.read_hydro(CYL_NC)
    out = tmp_path / f"cyl.{ext}"
    wec.write_hydro(ds, out)
    back = wec.read_hydro(out)
    # nc, json and h5 keep every bit; WAMIT's text has 7 significant digits.
    rtol = 1e-6 if ext == "out" else 1e-12
    for v in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness"):
        scale = np.abs(ds[v].values).max()
        np.testing.assert_allclose(back[v].values, ds[v].values, rtol=rtol, atol=rtol * scale, err_msg=v)
    np.testing.assert_allclose(back.omega.values, ds.omega.values, rtol=1e-6)


def test_written_netcdf_opens_in_xarray_as_capytaine_layout(tmp_path):
    ds = read_rm3_wamit()
    out = tmp_path / "rm3.nc"
    wec.write_hydro(ds, out, force=True)
    x = xr.open_dataset(out, engine="scipy")
    for v in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness", "inertia_matrix"):
        assert v in x
        np.testing.assert_allclose(_merge_complex(x[v]).transpose(*ds[v].dims).values, ds[v].values,
                                   rtol=1e-12, atol=0, err_msg=v)
    assert list(x.radiating_dof.values) == list(ds.radiating_dof.values)


def test_write_accepts_open_dataset_of_capytaine_file(tmp_path):
    """xarray.open_dataset of a Capytaine file (complex split on `complex`, the NaN row of
    an unsolved problem) is accepted as Capytaine's in-memory dataset would be."""
    raw = xr.open_dataset(CYL_NC, engine="scipy")
    out = tmp_path / "cyl.json"
    wec.write_hydro(raw, out)
    back = wec.read_hydro(out)
    assert "dropped 1 frequencies" in back.attrs["source"]
    assert_same_as_file(wec.read_hydro(CYL_NC), CYL_NC)
    ref = wec.read_hydro(CYL_NC)
    for v in ("added_mass", "radiation_damping", "excitation_force"):
        np.testing.assert_array_equal(back[v].values, ref[v].values, err_msg=v)
    # Dimension order is matched by name: a transposed dataset writes the same data.
    wec.write_hydro(raw.transpose("influenced_dof", "radiating_dof", ...), tmp_path / "t.json")
    t = wec.read_hydro(tmp_path / "t.json")
    np.testing.assert_array_equal(t.added_mass.values, ref.added_mass.values)


def test_write_refuses_bad_data(tmp_path):
    ds = wec.read_hydro(CYL_NC)
    bad = ds.copy(deep=True)
    bad["radiation_damping"][:, 2, 2] *= -1
    with pytest.raises(ValueError, match="negative radiation damping"):
        wec.write_hydro(bad, tmp_path / "x.nc")
    assert not (tmp_path / "x.nc").exists()
    with pytest.raises(ValueError, match="cannot tell the output format"):
        wec.write_hydro(ds, tmp_path / "x.csv")
    with pytest.raises(ValueError, match="format = 'csv'"):
        wec.write_hydro(ds, tmp_path / "x.nc", format="csv")
    with pytest.raises(ValueError, match="no added_mass"):
        wec.write_hydro(ds.drop_vars("added_mass"), tmp_path / "x.nc")
    with pytest.raises(ValueError):
        wec.read_hydro(tmp_path / "missing.nc")
