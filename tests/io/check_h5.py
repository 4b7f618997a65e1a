#!/usr/bin/python3
"""Check a sidelaunch output set.

  check_h5.py [--state S] [--snapshots N] [--partial] FILE.h5 FILE.xmf|- [FILE.csv]
  check_h5.py --killed DIR...

With h5py: /grid/x, y, z are strictly increasing face coordinates (nx+1, ny+1, nz+1); every
dataset under /fields/<step>/ is cell-centred with shape (nz, ny, nx) and has time/step
attributes on its group; /metadata has version/date/threads/grid; /case is non-empty text;
every /timeseries column has the same length (and the CSV, if given, has that many rows with
the same header); every dataset in the file has non-empty string attributes unit and
description; /status has state (one of running, completed, stopped, failed, interrupted),
t_reached, t_end, wall_time_s and reason. With xml.etree: the XDMF ("-": none is expected) is a
temporal collection of 3DRectMesh grids with VXVYVZ geometry, one per HDF5 snapshot with the
snapshot's time, and every HDF DataItem names a dataset that exists with the dimensions stated.

--state S: /status state must be S. --snapshots N: exactly N snapshots. --partial: the output of
a run that may have been killed at any moment: /case, the /metadata keys and the /timeseries
columns may be missing, the CSV may end in a partial line, and the XDMF may lag the HDF5 file by
the one snapshot that was being written (it must never list one the HDF5 file lacks).

--killed DIR...: each DIR holds what a killed writer left of run.h5 / run.xmf / run.csv. Each is
checked as --partial with state "running"; a missing run.h5 is allowed (killed before the file's
first flush), and so is a missing run.xmf if the HDF5 file has at most one snapshot. Prints one
line per DIR and a summary; exits non-zero if any HDF5 file fails to open or to pass the checks,
or any XDMF is invalid or names a dataset that cannot be read. Objects that cannot be read
otherwise (a kill inside the flush that was extending them, see io/h5_output.cpp) do not fail
the run's check: they are listed on its line and counted as h5_unreadable_parts.

Exits non-zero with a message on the first violation.
"""
import argparse
import csv
import io
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

STATES = ("running", "completed", "stopped", "failed", "interrupted")


class CheckError(Exception):
    pass


def fail(msg):
    raise CheckError(msg)


def text(v):
    """An attribute or scalar string dataset as str (h5py gives bytes for fixed-length strings)."""
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    if isinstance(v, (bytes, np.bytes_)):
        return bytes(v).decode("utf-8")
    return str(v)


def objects(f, unreadable=None):
    """Every (path, object) of the file, link by link: not visititems, whose H5Ovisit asks every
    object for its storage size, which fails on the first unreadable chunk index and ends the
    whole visit. Objects that cannot be opened raise, or, given a list, are recorded in it."""
    def walk(group, prefix):
        try:
            names = list(group.keys())
        except Exception as e:  # noqa: BLE001 - whatever HDF5 refuses to read
            if unreadable is None:
                raise
            unreadable.append(f"{prefix or '/'} (its links): {e}")
            return
        for key in names:
            name = f"{prefix}/{key}"
            try:
                obj = group[key]
            except Exception as e:  # noqa: BLE001
                if unreadable is None:
                    raise
                unreadable.append(f"{name}: {e}")
                continue
            yield name, obj
            if isinstance(obj, h5py.Group):
                yield from walk(obj, name)

    yield from walk(f, "")


def read_everything(f, unreadable=None):
    """Reads every dataset and every attribute of every object. Raises on an unreadable part,
    or, given a list, records "path: error" in it and goes on with the other objects."""
    n = 0
    for key in f.attrs:
        f.attrs[key]
    for name, obj in objects(f, unreadable):
        try:
            for key in obj.attrs:
                obj.attrs[key]
            if isinstance(obj, h5py.Dataset):
                obj[()]
                n += 1
        except Exception as e:  # noqa: BLE001
            if unreadable is None:
                raise
            unreadable.append(f"{name}: {e}")
    return n


def check_descriptions(f, unreadable=None):
    missing = []
    for name, obj in objects(f, unreadable):
        if isinstance(obj, h5py.Dataset):
            for key in ("unit", "description"):
                if key not in obj.attrs or not text(obj.attrs[key]).strip():
                    missing.append(f"{name}: {key}")
    if missing:
        fail("datasets without a unit or description: " + ", ".join(missing[:10]))


def check_status(f, want_state):
    if "status" not in f:
        fail("/status missing")
    a = f["status"].attrs
    for key in ("state", "t_reached", "t_end", "wall_time_s", "reason"):
        if key not in a:
            fail(f"/status attribute {key} missing")
    state = text(a["state"])
    if state not in STATES:
        fail(f"/status state {state!r} is not one of {STATES}")
    if want_state is not None and state != want_state:
        fail(f"/status state is {state!r}, expected {want_state!r}")
    for key in ("t_reached", "t_end", "wall_time_s"):
        if np.asarray(a[key]).dtype != np.float64:
            fail(f"/status {key} is not float64")
    if not np.isfinite(a["t_reached"]) or not np.isfinite(a["wall_time_s"]) or a["wall_time_s"] < 0:
        fail(f"/status t_reached = {a['t_reached']}, wall_time_s = {a['wall_time_s']}")
    if "\n" in text(a["reason"]):
        fail("/status reason is not one line")
    return state


def check_file(h5_path, xmf_path, csv_path=None, want_state=None, want_snapshots=None, partial=False,
               unreadable=None):
    """Checks one output set; returns a one-line summary. Raises CheckError. With a list
    `unreadable`, objects that cannot be read are recorded there instead of failing the check
    (the datasets the XDMF names must still read)."""
    notes = []
    with h5py.File(h5_path, "r") as f:
        ndatasets = read_everything(f, unreadable)
        groups = ("grid", "fields", "metadata", "timeseries", "status") + (() if partial else ("case",))
        for g in groups:
            if g not in f:
                fail(f"/{g} missing")
        state = check_status(f, want_state)
        check_descriptions(f, [] if unreadable is not None else None)
        x, y, z = (np.asarray(f["grid"][a]) for a in ("x", "y", "z"))
        for name, a in (("x", x), ("y", y), ("z", z)):
            if a.ndim != 1 or a.size < 2 or not np.all(np.diff(a) > 0):
                fail(f"/grid/{name} is not a strictly increasing face coordinate array")
        nx, ny, nz = x.size - 1, y.size - 1, z.size - 1
        for key, n in (("nx", nx), ("ny", ny), ("nz", nz)):
            if int(f["grid"].attrs[key]) != n:
                fail(f"/grid attribute {key} = {f['grid'].attrs[key]} but the coordinates give {n}")
        cell_shape = (nz, ny, nx)
        if not partial:
            for key in ("version", "date", "threads", "grid"):
                if key not in f["metadata"].attrs:
                    fail(f"/metadata attribute {key} missing")
        if "case" in f:
            case = text(f["case"][()])
            if "[vessel]" not in case and "[run]" not in case:
                fail("/case does not hold a case file")
        nfields = 0
        steps = sorted(f["fields"], key=int)
        times = []
        for step in steps:
            grp = f["fields"][step]
            for a in ("time", "step"):
                if a not in grp.attrs:
                    fail(f"/fields/{step} has no attribute {a}")
            if int(grp.attrs["step"]) != int(step):
                fail(f"/fields/{step} has step attribute {grp.attrs['step']}")
            times.append(float(grp.attrs["time"]))
            for name, ds in grp.items():
                if ds.shape != cell_shape:
                    fail(f"/fields/{step}/{name} has shape {ds.shape}, the grid's cells are {cell_shape}")
                nfields += 1
        if want_snapshots is not None and len(steps) != want_snapshots:
            fail(f"the HDF5 file has {len(steps)} snapshots, expected {want_snapshots}")
        lengths = {name: ds.shape for name, ds in f["timeseries"].items()}
        if any(len(v) != 1 for v in lengths.values()):
            fail(f"/timeseries columns are not 1D: {lengths}")
        if len(set(lengths.values())) > 1:
            # A kill during the flush that extends the columns: some have the new batch, some not.
            if not partial:
                fail(f"/timeseries columns differ in length: {lengths}")
            lo, hi = min(v[0] for v in lengths.values()), max(v[0] for v in lengths.values())
            notes.append(f"UNEVEN time series: column lengths {lo}..{hi}")
        if not partial and not lengths:
            fail("/timeseries has no columns")
        nsamples = min(v[0] for v in lengths.values()) if lengths else 0
        columns = sorted(lengths, key=lambda c: int(f["timeseries"][c].attrs["column"]))

        items = 0
        ngrids = 0
        if xmf_path != "-":
            # XDMF: every DataItem must point at an existing dataset with the stated dimensions.
            root = ET.parse(xmf_path).getroot()
            if root.tag != "Xdmf":
                fail("the XDMF root element is not <Xdmf>")
            coll = root.find("Domain/Grid")
            if coll is None or coll.get("GridType") != "Collection" or coll.get("CollectionType") != "Temporal":
                fail("the XDMF has no temporal collection")
            h5_name = os.path.basename(h5_path)
            grids = coll.findall("Grid")
            ngrids = len(grids)
            if ngrids == 0:
                fail("the XDMF lists no time step")
            lag_ok = partial and ngrids == len(steps) - 1
            if lag_ok:
                notes.append("XDMF lags by one snapshot")
            if ngrids != len(steps) and not lag_ok:
                fail(f"the XDMF has {ngrids} grids, the HDF5 {len(steps)} snapshots")
            for s, grid in enumerate(grids):
                tm = grid.find("Time")
                if tm is None:
                    fail(f"XDMF grid {grid.get('Name')} has no <Time>")
                if float(tm.get("Value")) != times[s]:
                    fail(f"XDMF grid {s} has time {tm.get('Value')}, /fields/{steps[s]} {times[s]}")
                if grid.get("Name") != "step_" + steps[s]:
                    fail(f"XDMF grid {s} is {grid.get('Name')}, the snapshot step_{steps[s]}")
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
                    try:
                        f[path][()]
                    except Exception as e:  # noqa: BLE001
                        fail(f"XDMF names {path}, which cannot be read: {e}")
                    prec = int(item.get("Precision", "4"))
                    if f[path].dtype.itemsize != prec:
                        fail(f"XDMF states precision {prec} for {path}, the dataset has {f[path].dtype.itemsize} bytes")
                    items += 1

    if csv_path:
        with open(csv_path, newline="") as c:
            content = c.read()
        partial_line = bool(content) and not content.endswith("\n")
        if partial_line and not partial:
            fail("the CSV ends in a partial line")
        if partial_line:
            content = content[: content.rfind("\n") + 1]
            notes.append("CSV partial last line")
        rows = list(csv.reader(io.StringIO(content)))
        if not rows or rows[0] != columns:
            fail(f"CSV header {rows[0] if rows else None} differs from the time-series columns {columns}")
        for r in rows[1:]:
            if len(r) != len(columns):
                fail(f"CSV row {r} does not have {len(columns)} values")
        if not partial and len(rows) - 1 != nsamples:
            fail(f"CSV has {len(rows) - 1} rows, /timeseries {nsamples} samples")
    return (f"state {state}, grid {nx}x{ny}x{nz}, {len(steps)} snapshots, {nfields} field datasets, "
            f"{ndatasets} datasets read, {items} XDMF DataItems in {ngrids} grids, {nsamples} samples of "
            f"{len(columns)} columns" + "".join(", " + n for n in notes))


def check_killed(dirs):
    counts = {"runs": 0, "no_h5": 0, "h5_ok": 0, "h5_open_failed": 0, "h5_check_failed": 0, "h5_unreadable_parts": 0,
              "xmf_ok": 0, "no_xmf": 0, "xmf_bad": 0, "xmf_lags": 0, "ts_uneven": 0, "csv_partial_line": 0}
    bad = False
    for d in dirs:
        counts["runs"] += 1
        h5, xmf, csv_path = (os.path.join(d, "run" + e) for e in (".h5", ".xmf", ".csv"))
        if not os.path.exists(h5):
            counts["no_h5"] += 1
            if os.path.exists(xmf):
                print(f"check_h5: killed {d}: FAIL: an XDMF without its HDF5 file")
                counts["xmf_bad"] += 1
                bad = True
            else:
                print(f"check_h5: killed {d}: no run.h5 (killed before the first flush)")
            continue
        try:
            with h5py.File(h5, "r") as f:
                nsnap = len(f["fields"]) if "fields" in f else 0
        except Exception as e:  # noqa: BLE001 - any failure to open is what is counted
            counts["h5_open_failed"] += 1
            bad = True
            print(f"check_h5: killed {d}: FAIL: h5py cannot open run.h5: {e}")
            continue
        has_xmf = os.path.exists(xmf)
        if not has_xmf and nsnap > 1:
            counts["xmf_bad"] += 1
            bad = True
            print(f"check_h5: killed {d}: FAIL: {nsnap} snapshots but no run.xmf")
            continue
        unreadable = []
        try:
            summary = check_file(h5, xmf if has_xmf else "-", csv_path if os.path.exists(csv_path) else None,
                                 want_state="running", partial=True, unreadable=unreadable)
        except Exception as e:  # noqa: BLE001
            counts["h5_check_failed"] += 1
            bad = True
            print(f"check_h5: killed {d}: FAIL: {type(e).__name__}: {e}" +
                  (f" (unreadable: {'; '.join(unreadable)})" if unreadable else ""))
            continue
        if unreadable:
            # A kill inside the flush that was extending these objects: counted, reported.
            counts["h5_unreadable_parts"] += 1
            summary += ", UNREADABLE: " + "; ".join(unreadable)
        counts["h5_ok"] += 1
        counts["xmf_ok" if has_xmf else "no_xmf"] += 1
        counts["ts_uneven"] += "UNEVEN" in summary
        counts["csv_partial_line"] += "CSV partial" in summary
        counts["xmf_lags"] += "XDMF lags" in summary
        print(f"check_h5: killed {d}: ok: {summary}" + ("" if has_xmf else ", no XDMF yet"))
    print("check_h5: killed summary: " + " ".join(f"{k}={v}" for k, v in counts.items()))
    return 1 if bad else 0


def main(argv):
    ap = argparse.ArgumentParser(description="check a sidelaunch output set")
    ap.add_argument("--state")
    ap.add_argument("--snapshots", type=int)
    ap.add_argument("--partial", action="store_true")
    ap.add_argument("--killed", action="store_true")
    ap.add_argument("paths", nargs="+")
    a = ap.parse_args(argv[1:])
    if a.killed:
        return check_killed(a.paths)
    if len(a.paths) < 2:
        ap.error("FILE.h5 FILE.xmf|- [FILE.csv]")
    try:
        summary = check_file(a.paths[0], a.paths[1], a.paths[2] if len(a.paths) > 2 else None, a.state,
                             a.snapshots, a.partial)
    except CheckError as e:
        print("check_h5: FAIL: " + str(e), file=sys.stderr)
        return 1
    print("check_h5: ok: " + summary)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
