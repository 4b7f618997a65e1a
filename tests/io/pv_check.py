"""ParaView check of an XDMF sidecar: pvbatch pv_check.py FILE.xmf NCELLS NSTEPS ARRAY...

Opens FILE.xmf with ParaView's readers (the one OpenDataFile picks, and the legacy XDMF2
reader), and exits non-zero unless each reports a vtkRectilinearGrid with NCELLS cells, NSTEPS
time steps and every named cell array.
"""
import sys

from paraview.simple import OpenDataFile, XDMFReader


def check(reader, label, ncells, nsteps, arrays):
    steps = list(reader.TimestepValues) if reader.TimestepValues else []
    if isinstance(reader.TimestepValues, float):
        steps = [reader.TimestepValues]
    reader.UpdatePipeline(max(steps) if steps else 0.0)
    info = reader.GetDataInformation()
    got = (info.GetDataSetTypeAsString(), info.GetNumberOfCells(), max(len(steps), 1), sorted(reader.CellData.keys()))
    print(f"pv_check: {label}: {got}")
    if got[0] != "vtkRectilinearGrid" or got[1] != ncells or got[2] != nsteps or any(a not in got[3] for a in arrays):
        print(f"pv_check: FAIL: {label} expected ({ncells} cells, {nsteps} steps, arrays {arrays})", file=sys.stderr)
        sys.exit(1)


def main():
    path, ncells, nsteps, arrays = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
    check(OpenDataFile(path), "OpenDataFile", ncells, nsteps, arrays)
    check(XDMFReader(FileNames=[path]), "XDMFReader", ncells, nsteps, arrays)
    print("pv_check: ok")


main()
