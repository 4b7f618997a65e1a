#!/usr/bin/python3
"""Check a sidelaunch output pair: check_h5.py FILE.h5 FILE.xmf [FILE.csv]

With h5py: /grid/x, y, z are strictly increasing face coordinates (nx+1, ny+1, nz+1); every
dataset under /fields/<step>/ is cell-centred with shape (nz, ny, nx) and has time/step
attributes on its group; /metadata has version/date/threads/grid; /case is non-empty text;
every /timeseries column has the same length (and the CSV, if given, has that many rows with
the same header). With xml.etree: the XDMF is a temporal collection of 3DRectMesh grids with
VXVYVZ geometry, and every HDF DataItem names a dataset that exists with the dimensions stated.
Exits non-zero with a message on the first violation.
"""
import csv
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np


def fail(msg):
    print("check_h5: FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def main(argv):
    if len(argv) < 3:
        fail("usage: check_h5.py FILE.h5 FILE.xmf [FILE.csv]")
    h5_path, xmf_path = argv[1], argv[2]
    csv_path = argv[3] if len(argv) > 3 else None
    with h5py.File(h5_path, "r") as f:
        for g in ("grid", "fields", "metadata", "timeseries", "case"):
            if g not in f:
                fail(f"/{g} missing")
        x, y, z = (np.asarray(f["grid"][a]) for a in ("x", "y", "z"))
        for name, a in (("x", x), ("y", y), ("z", z)):
            if a.ndim != 1 or a.size < 2 or not np.all(np.diff(a) > 0):
                fail(f"/grid/{name} is not a strictly increasing face coordinate array")
        nx, ny, nz = x.size - 1, y.size - 1, z.size - 1
        for key, n in (("nx", nx), ("ny", ny), ("nz", nz)):
            if int(f["grid"].attrs[key]) != n:
                fail(f"/grid attribute {key} = {f['grid'].attrs[key]} but the coordinates give {n}")
        cell_shape = (nz, ny, nx)
        for key in ("version", "date", "threads", "grid"):
            if key not in f["metadata"].attrs:
                fail(f"/metadata attribute {key} missing")
        case = f["case"][()]
        case = case.decode() if isinstance(case, bytes) else str(case)
        if "[vessel]" not in case and "[run]" not in case:
            fail("/case does not hold a case file")
        nfields = 0
        for step, grp in f["fields"].items():
            for a in ("time", "step"):
                if a not in grp.attrs:
                    fail(f"/fields/{step} has no attribute {a}")
            if int(grp.attrs["step"]) != int(step):
                fail(f"/fields/{step} has step attribute {grp.attrs['step']}")
            for name, ds in grp.items():
                if ds.shape != cell_shape:
                    fail(f"/fields/{step}/{name} has shape {ds.shape}, the grid's cells are {cell_shape}")
                nfields += 1
        lengths = {name: ds.shape for name, ds in f["timeseries"].items()}
        if len({s for s in lengths.values()}) > 1:
            fail(f"/timeseries columns differ in length: {lengths}")
        nsamples = next(iter(lengths.values()))[0] if lengths else 0
        columns = sorted(lengths, key=lambda c: int(f["timeseries"][c].attrs["column"]))

        # XDMF: every DataItem must point at an existing dataset with the stated dimensions.
        root = ET.parse(xmf_path).getroot()
        if root.tag != "Xdmf":
            fail("the XDMF root element is not <Xdmf>")
        coll = root.find("Domain/Grid")
        if coll is None or coll.get("GridType") != "Collection" or coll.get("CollectionType") != "Temporal":
            fail("the XDMF has no temporal collection")
        h5_name = os.path.basename(h5_path)
        items = 0
        grids = coll.findall("Grid")
        if len(grids) != len(f["fields"]):
            fail(f"the XDMF has {len(grids)} grids, the HDF5 {len(f['fields'])} snapshots")
        for grid in grids:
            if grid.find("Time") is None:
                fail(f"XDMF grid {grid.get('Name')} has no <Time>")
            topo = grid.find("Topology")
            if topo is None or topo.get("TopologyType") != "3DRectMesh":
                fail("XDMF topology is not 3DRectMesh")
            if tuple(int(v) for v in topo.get("Dimensions").split()) != (nz + 1, ny + 1, nx + 1):
                fail(f"XDMF topology dimensions {topo.get('Dimensions')} do not match the grid's points")
            geo = grid.find("Geometry")
            if geo is None or geo.get("GeometryType") != "VXVYVZ" or len(geo.findall("DataItem")) != 3:
                fail("XDMF geometry is not VXVYVZ with three DataItems")
            for attr in grid.findall("Attribute"):
                if attr.get("Center") != "Cell":
                    fail(f"XDMF attribute {attr.get('Name')} is not cell-centred")
            for item in grid.iter("DataItem"):
                if item.get("Format") != "HDF":
                    fail("XDMF DataItem is not in HDF format")
                fname, _, path = item.text.strip().partition(":")
                if fname != h5_name:
                    fail(f"XDMF DataItem names file {fname}, expected {h5_name}")
                if path not in f:
                    fail(f"XDMF names {path}, which is not in the HDF5 file")
                dims = tuple(int(v) for v in item.get("Dimensions").split())
                if f[path].shape != dims:
                    fail(f"XDMF states {path} has dimensions {dims}, the HDF5 dataset has {f[path].shape}")
                prec = int(item.get("Precision", "4"))
                if f[path].dtype.itemsize != prec:
                    fail(f"XDMF states precision {prec} for {path}, the dataset has {f[path].dtype.itemsize} bytes")
                items += 1

    if csv_path:
        with open(csv_path, newline="") as c:
            rows = list(csv.reader(c))
        if not rows or rows[0] != columns:
            fail(f"CSV header {rows[0] if rows else None} differs from the time-series columns {columns}")
        if len(rows) - 1 != nsamples:
            fail(f"CSV has {len(rows) - 1} rows, /timeseries {nsamples} samples")
    print(f"check_h5: ok: grid {nx}x{ny}x{nz}, {nfields} field datasets, {items} XDMF DataItems, "
          f"{nsamples} samples of {len(columns)} columns")


if __name__ == "__main__":
    main(sys.argv)
