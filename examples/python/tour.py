"""A notebook-style tour of the Python package ``wec`` (run from the repository root:
``python examples/python/tour.py``; install first with ``pip install ./crates/wec-py``).

Each cell is independent of a plotting library; with matplotlib installed, the commented
lines draw the figures.
"""
import os
import tempfile

import numpy as np

import wec

# %% 1. Read a Capytaine dataset (any format wec reads gives the same layout)
ds = wec.read_hydro("data/bem-formats/capytaine/cylinder_hydrodynamics.nc")
print(ds)
a33 = ds.added_mass.sel(radiating_dof="Heave", influenced_dof="Heave")
b33 = ds.radiation_damping.sel(radiating_dof="Heave", influenced_dof="Heave")
print("A33 at the lowest frequency:", float(a33[0]), "kg")
# a33.plot()  # xarray + matplotlib

# %% 2. Our own BEM on a generated hemisphere, written for Capytaine/WEC-Sim users
hemi = wec.bem(wec.mesh.hemisphere(radius=5), omega=np.linspace(0.2, 2.0, 10), dofs=["heave"])
out = os.path.join(tempfile.mkdtemp(), "hemisphere.nc")
wec.write_hydro(hemi, out)                      # Capytaine-layout NetCDF (xarray opens it)
print(hemi.attrs["mesh"], hemi.attrs["n_panels"], "panels")

# %% 3. Run a case file: the same summary as `wec run --json`, time series as numpy arrays
case = wec.Case("examples/rm3-regular.toml")
res = case.run()
print(res.summary["ptos"], "total", res.total_power, "W")
ts = res.to_xarray()                             # dims time, dof
print(ts.position.sel(dof="float_heave").max().item(), "m")

# Frequency domain of the same case, body-to-body coupling off
print(case.run(domain="frequency", coupling=False).total_power, "W")

# %% 4. The one-body conveniences mirror `wec freq` / `wec time`
print(wec.freq(radius=5, period=9, amplitude=1, optimize="damping").summary["ptos"]["pto"])
td = wec.time(radius=5, spectrum="pm", hs=2, te=9, damping=4e5, duration=1800)
print(td.summary["time_domain"]["mean_absorbed_power"], "W over", td.summary["time"]["duration"], "s")

# %% 5. A case as a dict (the case-file schema), e.g. built in a loop
for c in (2e5, 4e5, 8e5):
    r = wec.Case({
        "hydro": {"h": {"hemisphere": {"radius": 5.0}}},
        "body": [{"name": "buoy", "hydro": "h"}],
        "pto": [{"name": "pto", "body": "buoy", "damping": c}],
        "waves": {"kind": "irregular", "spectrum": "pm", "hs": 2.0, "te": 9.0},
    }).run()
    print(f"C = {c:.0e} N s/m: {r.total_power / 1e3:.1f} kW")
