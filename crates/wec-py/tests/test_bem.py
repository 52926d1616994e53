"""wec.bem and wec.mesh: the heaving hemisphere against Hulme's Table 3.1, and the same
numbers as ``wec bem`` (same mesh library, same solver).

Tolerance: docs/validation.md measures the default mesh (64 x 16 panels graded towards the
waterline, lid on) within 0.2 % (A*) and 0.6 % (B*) of Table 3.1 for ka <= 3, and the
acceptance bound there is 1 % for ka in [0.1, 3]; the table itself has four decimals.
"""
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import wec

REPO = pathlib.Path(__file__).resolve().parents[3]

# Hulme (1982), Table 3.1: ka, A* = A/(2/3 ρ π a³), B* = B/(2/3 ρ π a³ ω).
TABLE_3_1 = [
    (0.1, 0.8627, 0.1816),
    (0.5, 0.5861, 0.3391),
    (1.0, 0.4284, 0.2484),
    (2.0, 0.3884, 0.1031),
    (3.0, 0.4111, 0.0452),
]
RHO, G, A = 1025.0, 9.81, 5.0


@pytest.fixture(scope="module")
def hemisphere_ds():
    ka = np.array([r[0] for r in TABLE_3_1])
    omega = np.sqrt(ka / A * G)  # deep water: k = ω²/g
    return wec.bem(wec.mesh.hemisphere(radius=A), omega, dofs=["heave"], density=RHO, gravity=G)


def test_hemisphere_against_table_3_1(hemisphere_ds):
    ds = hemisphere_ds
    scale = 2 / 3 * RHO * math.pi * A**3
    a = ds.added_mass.sel(radiating_dof="Heave", influenced_dof="Heave").values / scale
    b = ds.radiation_damping.sel(radiating_dof="Heave", influenced_dof="Heave").values / (scale * ds.omega.values)
    for (ka, a_ref, b_ref), a_got, b_got in zip(TABLE_3_1, a, b):
        assert a_got == pytest.approx(a_ref, rel=1e-2), f"A* at ka = {ka}"
        assert b_got == pytest.approx(b_ref, rel=1e-2), f"B* at ka = {ka}"
    # Layout and physics: FK + diffraction = excitation, low-frequency heave force -> ρgS.
    assert set(("Froude_Krylov_force", "diffraction_force")) <= set(ds.data_vars)
    exc = ds.excitation_force.values
    np.testing.assert_allclose(exc, ds.Froude_Krylov_force.values + ds.diffraction_force.values,
                               rtol=0, atol=1e-12 * np.abs(exc).max())
    c33 = float(ds.hydrostatic_stiffness.sel(influenced_dof="Heave", radiating_dof="Heave"))
    assert c33 == pytest.approx(RHO * G * math.pi * A**2, rel=5e-3)  # the panel waterplane
    assert ds.attrs["n_panels"] > 0 and "hemisphere" in ds.attrs["mesh"]


def test_haskind_in_the_dataset(hemisphere_ds):
    # Haskind (3.40) for an axisymmetric body in deep water: |Γ3|² = 2 ρ g³ B33 / ω³.
    ds = hemisphere_ds
    b = ds.radiation_damping.sel(radiating_dof="Heave", influenced_dof="Heave").values
    f = np.abs(ds.excitation_force.isel(wave_direction=0).sel(influenced_dof="Heave").values)
    w = ds.omega.values
    np.testing.assert_allclose(f**2, 2 * RHO * G**3 * b / w**3, rtol=2.5e-2)  # validation.md: ≤ 1.2 % on |Γ|


def test_same_numbers_as_wec_bem(tmp_path):
    exe = os.environ.get("WEC_BIN") or str(REPO / "target" / "release" / "wec")
    omega = [0.5, 1.0]
    out = subprocess.run([exe, "bem", "--body", "hemisphere", "--radius", "5", "--omega", "0.5,1",
                          "--dofs", "heave", "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    cli = json.loads(out.stdout)
    ds = wec.bem(wec.mesh.hemisphere(radius=5), omega, dofs=["heave"])
    np.testing.assert_array_equal(ds.added_mass.values[:, 0, 0], [m[0][0] for m in cli["added_mass"]])
    np.testing.assert_array_equal(ds.radiation_damping.values[:, 0, 0], [m[0][0] for m in cli["radiation_damping"]])
    # Capytaine's exp(-iωt) is the conjugate of wec's exp(+iωt).
    np.testing.assert_array_equal(ds.excitation_force.values[:, 0, 0].imag, [-v[0] for v in cli["excitation_im"]])
    assert ds.attrs["n_panels"] == cli["n_panels"]


def test_numpy_mesh_and_file_mesh_agree_with_generated(tmp_path):
    body = wec.mesh.cylinder(radius=2, draft=1.5, panels=32, symmetry="none")
    v, f = wec.mesh.arrays(body)
    # Triangles repeat their last index in the (m, 4) face array: accepted back as given.
    from_np = wec.mesh.from_arrays(v, f)
    assert from_np.n_panels == body.n_panels
    w = [0.8, 1.6]
    a = wec.bem(body, w, dofs=["heave", "surge"])
    b = wec.bem((v, f), w, dofs=["heave", "surge"])
    np.testing.assert_allclose(b.added_mass.values, a.added_mass.values, rtol=1e-9,
                               atol=1e-9 * np.abs(a.added_mass.values).max())
    gdf = REPO / "data" / "bem-formats" / "cylinder" / "mesh" / "cylinder.dat"
    c = wec.bem(gdf, w, dofs=["heave"])
    assert (c.radiation_damping.values[:, 0, 0] > 0).all()


def test_bem_dataset_writes_and_reads_back(tmp_path, hemisphere_ds):
    wec.write_hydro(hemisphere_ds, tmp_path / "hemi.nc")
    back = wec.read_hydro(tmp_path / "hemi.nc")
    np.testing.assert_array_equal(back.added_mass.values, hemisphere_ds.added_mass.values)
