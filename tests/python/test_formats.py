"""Files written by wec's format writers, opened by the tools their users have.

* Capytaine-layout NetCDF (classic CDF-2) opened in xarray (scipy engine): the variable,
  dimension and coordinate names Capytaine uses, the `complex` dimension, the values of the
  source file, and Capytaine's exp(-iωt) convention.
* BEMIO .h5 opened in h5py: the dataset paths and shapes WEC-Sim's readBEMIOH5 and
  HydroChrono read (C-order shapes as h5py shows a MATLAB-written file), BEMIO's normalised
  storage (A/ρ, B/(ρω), X/(ρg), C/(ρg)), and the radiation IRF, which is checked here against
  an independent numpy quadrature of K(t) = (2/π)∫B(ω)cos(ωt)dω and against the IRF that
  WEC-Sim's BEMIO stored in the original sphere file.

Files are made by the Rust example `convert_formats` (crates/wec-time/examples), built here
with cargo unless env WEC_CONVERT points at a built one. Packages: numpy, scipy, xarray, h5py.
"""
import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest
import xarray as xr

trapezoid = getattr(np, "trapezoid", None) or np.trapz

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "data"
RM3_NC = DATA / "rm3" / "rm3_capytaine_hydrodynamics.nc"
CYL_NC = DATA / "bem-formats" / "capytaine" / "cylinder_hydrodynamics.nc"
SPHERE_H5 = DATA / "bem-formats" / "bemio" / "sphere.h5"


@pytest.fixture(scope="session")
def convert():
    exe = os.environ.get("WEC_CONVERT")
    if not exe:
        target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "wec-time", "--example", "convert_formats"],
            cwd=REPO, check=True,
        )
        exe = str(target / "release" / "examples" / "convert_formats")

    def run(src: pathlib.Path, dst: pathlib.Path) -> pathlib.Path:
        out = subprocess.run([exe, str(src), str(dst)], capture_output=True, text=True)
        assert out.returncode == 0, f"convert_formats {src} {dst}: {out.stderr}"
        assert dst.exists()
        return dst

    return run


def open_nc(path):
    # The scipy engine reads NetCDF classic without netCDF4/libnetcdf.
    return xr.open_dataset(path, engine="scipy")


def test_netcdf_has_capytaine_names_shapes_and_values(convert, tmp_path):
    out = convert(RM3_NC, tmp_path / "rm3.nc")
    ours, theirs = open_nc(out), open_nc(RM3_NC)
    for name in ["added_mass", "radiation_damping"]:
        assert ours[name].dims == ("omega", "radiating_dof", "influenced_dof")
        assert ours[name].shape == (260, 12, 12)
    assert ours["excitation_force"].dims == ("complex", "omega", "wave_direction", "influenced_dof")
    assert list(ours["complex"].values) == ["re", "im"]
    assert list(ours["radiating_dof"].values) == list(theirs["radiating_dof"].values)
    assert ours["radiating_dof"].values[8] == "rm3_spar__Heave"
    assert ours["hydrostatic_stiffness"].dims == ("influenced_dof", "radiating_dof")
    assert float(ours["rho"]) == 1000.0 and float(ours["g"]) == 9.81
    assert np.isinf(float(ours["water_depth"]))
    np.testing.assert_array_equal(ours["omega"].values, theirs["omega"].values)
    # Same values, same exp(-iωt) convention as Capytaine (the reader conjugates, the writer
    # conjugates back): exactly the source numbers.
    for name in ["added_mass", "radiation_damping", "excitation_force", "inertia_matrix",
                 "hydrostatic_stiffness"]:
        np.testing.assert_array_equal(ours[name].values, theirs[name].values, err_msg=name)
    # Coordinates Capytaine adds along omega.
    np.testing.assert_allclose(ours["period"].values, 2 * np.pi / theirs["omega"].values, rtol=1e-15)
    k_deep = theirs["omega"].values ** 2 / 9.81
    np.testing.assert_allclose(ours["wavenumber"].values, k_deep, rtol=1e-12)


def test_bemio_h5_has_the_layout_wecsim_and_hydrochrono_read(convert, tmp_path):
    out = convert(SPHERE_H5, tmp_path / "sphere.h5")
    with h5py.File(out, "r") as f, h5py.File(SPHERE_H5, "r") as ref:
        nw = 240
        shapes = {
            "simulation_parameters/w": (nw, 1),
            "simulation_parameters/T": (nw, 1),
            "simulation_parameters/rho": (1, 1),
            "simulation_parameters/g": (1, 1),
            "simulation_parameters/water_depth": (1, 1),
            "simulation_parameters/wave_dir": (1, 1),
            "simulation_parameters/scaled": (1, 1),
            "body1/properties/cg": (3, 1),
            "body1/properties/cb": (3, 1),
            "body1/properties/disp_vol": (1, 1),
            "body1/properties/dof": (1, 1),
            "body1/hydro_coeffs/linear_restoring_stiffness": (6, 6),
            "body1/hydro_coeffs/added_mass/all": (6, 6, nw),
            "body1/hydro_coeffs/added_mass/inf_freq": (6, 6),
            "body1/hydro_coeffs/radiation_damping/all": (6, 6, nw),
            "body1/hydro_coeffs/excitation/re": (6, 1, nw),
            "body1/hydro_coeffs/excitation/im": (6, 1, nw),
            "body1/hydro_coeffs/excitation/mag": (6, 1, nw),
            "body1/hydro_coeffs/excitation/phase": (6, 1, nw),
            "body1/hydro_coeffs/radiation_damping/state_space/D/all": (6, 6),
            "body1/hydro_coeffs/radiation_damping/state_space/it": (6, 6),
        }
        for path, shape in shapes.items():
            assert f[path].shape == shape, path
            assert f[path].dtype == np.float64, path
        assert f["body1/properties/name"][()] == b"sphere"
        nt = f["body1/hydro_coeffs/radiation_damping/impulse_response_fun/t"].shape[0]
        assert f["body1/hydro_coeffs/radiation_damping/impulse_response_fun/K"].shape == (6, 6, nt)
        o = f["body1/hydro_coeffs/radiation_damping/state_space/A/all"].shape[2]
        assert f["body1/hydro_coeffs/radiation_damping/state_space/A/all"].shape == (6, 6, o, o)
        assert f["body1/hydro_coeffs/radiation_damping/state_space/B/all"].shape == (6, 6, o, 1)
        assert f["body1/hydro_coeffs/radiation_damping/state_space/C/all"].shape == (6, 6, 1, o)
        ne = f["body1/hydro_coeffs/excitation/impulse_response_fun/t"].shape[0]
        assert f["body1/hydro_coeffs/excitation/impulse_response_fun/f"].shape == (6, 1, ne)
        assert f["body1/hydro_coeffs/added_mass/all"].attrs["description"].startswith(b"Added mass")
        # BEMIO's normalised storage: the same numbers as WEC-Sim's own file.
        for path in ["body1/hydro_coeffs/added_mass/all", "body1/hydro_coeffs/radiation_damping/all",
                     "body1/hydro_coeffs/excitation/re", "body1/hydro_coeffs/excitation/im",
                     "body1/hydro_coeffs/linear_restoring_stiffness",
                     "body1/hydro_coeffs/added_mass/inf_freq", "simulation_parameters/w"]:
            np.testing.assert_allclose(f[path][()], ref[path][()], rtol=1e-14, atol=1e-300, err_msg=path)
        re = f["body1/hydro_coeffs/excitation/re"][()]
        im = f["body1/hydro_coeffs/excitation/im"][()]
        np.testing.assert_allclose(f["body1/hydro_coeffs/excitation/mag"][()], np.hypot(re, im), rtol=1e-14)
        # The radiation IRF: against WEC-Sim's (stored in the source file) and against an
        # independent quadrature here, both of the normalised K = g/ρ.
        k = f["body1/hydro_coeffs/radiation_damping/impulse_response_fun/K"][2, 2, :]
        t = f["body1/hydro_coeffs/radiation_damping/impulse_response_fun/t"][:, 0]
        k_ref = ref["body1/hydro_coeffs/radiation_damping/impulse_response_fun/K"][2, 2, :]
        t_ref = ref["body1/hydro_coeffs/radiation_damping/impulse_response_fun/t"][:, 0]
        peak = np.abs(k_ref).max()
        dt = t[1] - t[0]
        on_grid = np.abs(t_ref / dt - np.round(t_ref / dt)) < 1e-6
        sel = on_grid & (t_ref <= 40.0)
        assert sel.sum() > 50
        ours = k[np.round(t_ref[sel] / dt).astype(int)]
        assert np.abs(ours - k_ref[sel]).max() < 1e-3 * peak
        w = ref["simulation_parameters/w"][:, 0]
        b = ref["body1/hydro_coeffs/radiation_damping/all"][2, 2, :] * w  # B/ρ
        ww = np.concatenate([[0.0], w])
        bb = np.concatenate([[0.0], b])
        for tt in [0.5, 2.0, 5.0]:
            mine = 2 / np.pi * trapezoid(bb * np.cos(ww * tt), ww)
            assert abs(k[int(round(tt / dt))] - mine) < 2e-3 * peak, tt


def test_capytaine_to_bemio_conjugates_and_normalises(convert, tmp_path):
    out = convert(CYL_NC, tmp_path / "cylinder.h5")
    cpt = open_nc(CYL_NC).isel(omega=slice(1, None))  # the first row is unsolved (NaN)
    rho, g = 1000.0, 9.81
    with h5py.File(out, "r") as f:
        w = f["simulation_parameters/w"][:, 0]
        np.testing.assert_array_equal(w, cpt["omega"].values)
        assert f["simulation_parameters/water_depth"][0, 0] == 50.0
        a33 = f["body1/hydro_coeffs/added_mass/all"][2, 2, :] * rho
        b33 = f["body1/hydro_coeffs/radiation_damping/all"][2, 2, :] * rho * w
        sel = dict(radiating_dof="Heave", influenced_dof="Heave")
        np.testing.assert_allclose(a33, cpt["added_mass"].sel(**sel).values, rtol=1e-14)
        np.testing.assert_allclose(b33, cpt["radiation_damping"].sel(**sel).values, rtol=1e-14)
        x = (f["body1/hydro_coeffs/excitation/re"][0, 0, :]
             + 1j * f["body1/hydro_coeffs/excitation/im"][0, 0, :]) * rho * g
        e = cpt["excitation_force"].sel(influenced_dof="Surge", wave_direction=0.0)
        capy = e.sel(complex="re").values + 1j * e.sel(complex="im").values
        # BEMIO (exp(+iωt)) holds the conjugate of Capytaine's exp(-iωt) value.
        np.testing.assert_allclose(x, np.conj(capy), rtol=1e-13, atol=1e-9)
        assert np.angle(x[0], deg=True) == pytest.approx(90.0, abs=1.0)


def test_bemio_to_netcdf_opens_in_xarray(convert, tmp_path):
    out = convert(SPHERE_H5, tmp_path / "sphere.nc")
    ds = open_nc(out)
    assert ds["added_mass"].shape == (240, 6, 6)
    assert list(ds["radiating_dof"].values) == ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    with h5py.File(SPHERE_H5, "r") as f:
        a = f["body1/hydro_coeffs/added_mass/all"][2, 2, :] * 1000.0
        x = (f["body1/hydro_coeffs/excitation/re"][2, 0, :]
             + 1j * f["body1/hydro_coeffs/excitation/im"][2, 0, :]) * 1000.0 * 9.81
    np.testing.assert_allclose(ds["added_mass"].sel(radiating_dof="Heave", influenced_dof="Heave").values,
                               a, rtol=1e-14)
    e = ds["excitation_force"].sel(influenced_dof="Heave").isel(wave_direction=0)
    # Capytaine's convention in the .nc: the conjugate of BEMIO's.
    np.testing.assert_allclose(e.sel(complex="re").values + 1j * e.sel(complex="im").values,
                               np.conj(x), rtol=1e-13, atol=1e-6)
    assert float(ds["water_depth"]) == 200.0


def test_bad_input_fails_cleanly_and_writes_nothing(convert, tmp_path):
    bad = tmp_path / "bad.h5"
    bad.write_bytes(SPHERE_H5.read_bytes()[:5000])
    out = tmp_path / "out.nc"
    with pytest.raises(AssertionError):
        convert(bad, out)
    assert not out.exists()
