//! Reading the binary BEM files (Capytaine NetCDF classic and NetCDF-4, BEMIO HDF5) into
//! `HydroData`, with the raw read of the same bytes (`std::fs::read`) as the same-run
//! baseline. The in-repository copies always; the shared set's larger files (cubes, OSWEC,
//! 4 MB each) when `WEC_SHARED_DATA` names the folder holding `bem-formats/` and `rm3/`.
//! Run: `cargo bench -p wec-hydro --bench read_formats`.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion};
use wec_hydro::formats::{bemio, netcdf};

fn files() -> Vec<(String, PathBuf)> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    let mut v = vec![
        (
            "rm3_capytaine.nc".to_string(),
            repo.join("rm3/rm3_capytaine_hydrodynamics.nc"),
        ),
        (
            "cylinder_capytaine.nc".to_string(),
            repo.join("bem-formats/capytaine/cylinder_hydrodynamics.nc"),
        ),
        (
            "cylinder_netcdf4.nc".to_string(),
            repo.join("bem-formats/capytaine/cylinder_netcdf4.nc"),
        ),
        (
            "sphere.h5".to_string(),
            repo.join("bem-formats/bemio/sphere.h5"),
        ),
    ];
    if let Some(dir) = std::env::var_os("WEC_SHARED_DATA").map(PathBuf::from) {
        for (name, rel) in [
            (
                "cubes_capytaine.nc",
                "bem-formats/cubes/capytaine/outputs/cubes_hydrodynamics.nc",
            ),
            (
                "oswec_capytaine.nc",
                "bem-formats/oswec/capytaine/outputs/oswec_hydrodynamics.nc",
            ),
        ] {
            v.push((name.to_string(), dir.join(rel)));
        }
    }
    v
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("read");
    g.sample_size(20);
    for (name, path) in files() {
        let h5 = name.ends_with(".h5");
        g.bench_function(format!("{name}/decode"), |b| {
            b.iter(|| {
                if h5 {
                    black_box(bemio::read_bemio_h5(&path).unwrap());
                } else {
                    black_box(netcdf::read_capytaine_nc(&path).unwrap());
                }
            })
        });
        g.bench_function(format!("{name}/raw_read"), |b| {
            b.iter(|| black_box(std::fs::read(&path).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
