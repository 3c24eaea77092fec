#!/usr/bin/python3
"""The measurement behind the binary map format (docs/sweep.md, "Formats"): the columns of a
10^6-cell survival map (1000 x 1000 grid, cell values of the kind a sweep writes) stored as
NetCDF-4 (netCDF4) and as plain HDF5 (h5py), both chunked 2^16 cells, shuffled and deflated at
levels 1 and 4. Prints size, write time and read time (xarray for NetCDF, which opens it with its
dimensions and coordinates; h5py for HDF5, which xarray cannot open as a grid without the
NetCDF dimension scales) per variant.
    bench/format_choice.py [--cells-per-side 1000]
"""
import argparse
import os
import tempfile
import time

import numpy as np


def columns(n):
    rng = np.random.default_rng(1)
    # a basin map: outcome codes in blocks (a boundary through the grid), counts, reals, NaN where walking
    f = np.linspace(0, 1, n)[:, None]
    p = np.linspace(0, 1, n)[None, :]
    walking = (f + 0.3 * np.sin(6 * p)) < 0.6
    outcome = np.where(walking, 0, 1 + (rng.random((n, n)) < 0.2)).astype(np.int8)
    cols = {
        "outcome": outcome,
        "bsps_survived": np.where(walking, 12, rng.integers(0, 6, (n, n))).astype(np.int32),
        "time_to_fall": np.where(walking, np.nan, rng.random((n, n)) * 3),
        "distance": rng.random((n, n)) * 8,
        "min_hip_height": 0.7 + 0.2 * rng.random((n, n)),
        "steps_to_recover": np.where(walking, rng.integers(0, 5, (n, n)), -2147483648).astype(np.int32),
        "no_gait_reason": np.zeros((n, n), np.int8),
        "cell_checksum": rng.integers(0, 2**63, (n, n), dtype=np.uint64),
    }
    return cols


def chunks(n):
    return (max(1, 65536 // n), n)


def write_netcdf(path, cols, n, level):
    import netCDF4
    with netCDF4.Dataset(path, "w", format="NETCDF4") as ds:
        ds.createDimension("force", n)
        ds.createDimension("phi_c", n)
        for d in ("force", "phi_c"):
            v = ds.createVariable(d, "f8", (d,))
            v[:] = np.linspace(0, 1, n)
        for name, a in cols.items():
            v = ds.createVariable(name, a.dtype, ("force", "phi_c"), zlib=True, complevel=level, shuffle=True,
                                  chunksizes=chunks(n))
            v[:] = a


def write_hdf5(path, cols, n, level):
    import h5py
    with h5py.File(path, "w") as f:
        for name, a in cols.items():
            f.create_dataset(name, data=a, chunks=chunks(n), compression="gzip", compression_opts=level, shuffle=True)


def read_netcdf(path):
    import xarray as xr
    with xr.open_dataset(path, mask_and_scale=False) as ds:
        return sum(int(np.asarray(ds[v].values).size) for v in ds.data_vars)


def read_hdf5(path):
    import h5py
    with h5py.File(path, "r") as f:
        return sum(int(f[k][...].size) for k in f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cells-per-side", type=int, default=1000)
    n = ap.parse_args().cells_per_side
    cols = columns(n)
    raw = sum(a.nbytes for a in cols.values())
    print(f"{n * n} cells, {raw / 1e6:.1f} MB of columns uncompressed")
    print("format   level  size_MB  write_s  read_s")
    with tempfile.TemporaryDirectory() as d:
        for fmt, write, read in (("netcdf4", write_netcdf, read_netcdf), ("hdf5", write_hdf5, read_hdf5)):
            for level in (1, 4):
                path = os.path.join(d, f"m{level}.{fmt}")
                t0 = time.perf_counter()
                write(path, cols, n, level)
                t1 = time.perf_counter()
                read(path)
                t2 = time.perf_counter()
                print(f"{fmt:8} {level:5}  {os.path.getsize(path) / 1e6:7.2f}  {t1 - t0:7.2f}  {t2 - t1:6.2f}")


if __name__ == "__main__":
    main()
