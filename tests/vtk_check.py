#!/usr/bin/python3
"""Check footfe's VTK output with VTK's own readers.

  vtk_check.py vtu FILE.vtu EXPECTED.json
  vtk_check.py pvd FILE.pvd EXPECTED.json

vtu: FILE.vtu is read with vtkXMLUnstructuredGridReader and compared with EXPECTED.json:
  npoints, ncells, types (VTK cell types), connectivity (flat point ids, optional),
  hex_volumes (VTK's volume of each hexahedron, optional, 1e-12 relative), points (flat x y z), time (field data TimeValue, optional), field_strings {name: [strings]},
  point_arrays / cell_arrays [{name, ncomp, int, values (flat)}]. The listed arrays must be the
  only ones present, in that order; values must match exactly (binary round trip) unless
  "rtol" is given.
pvd: FILE.pvd is parsed as XML (VTK's collection reader is part of ParaView, not VTK) and must
  list EXPECTED's "files" with "times" in order; each file is then read with
  vtkXMLGenericDataObjectReader and must hold "npoints" points.

Exit codes: 0 match, 1 mismatch or read error, 2 usage, 77 VTK not importable (test skipped).
Run with /usr/bin/python3 (Debian's python3-vtk9).
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLGenericDataObjectReader
except Exception as exc:  # any import failure means: cannot check here
    print(f"vtk_check.py: cannot import vtk ({exc}); skipped", file=sys.stderr)
    sys.exit(77)

errors = []


def fail(msg):
    errors.append(msg)


class ErrorObserver:
    """Collects VTK error events (the readers report problems this way, not by raising)."""

    def __init__(self):
        self.messages = []

    def __call__(self, obj, event, calldata=None):
        self.messages.append(f"{obj.GetClassName()}: {event}")


def read(reader_cls, path):
    reader = reader_cls()
    obs = ErrorObserver()
    reader.AddObserver(vtkCommand.ErrorEvent, obs)
    reader.SetFileName(path)
    reader.Update()
    if obs.messages:
        fail(f"{path}: VTK reported errors: {obs.messages}")
    return reader.GetOutputDataObject(0)


def close(a, b, rtol):
    if rtol == 0.0:
        return a == b
    return abs(a - b) <= rtol * max(1.0, abs(a), abs(b))


def compare_values(what, got, want, rtol):
    if len(got) != len(want):
        fail(f"{what}: {len(got)} values, expected {len(want)}")
        return
    bad = [i for i, (g, w) in enumerate(zip(got, want)) if not close(g, w, rtol)]
    if bad:
        i = bad[0]
        fail(f"{what}: {len(bad)} values differ, first at {i}: got {got[i]!r}, expected {want[i]!r}")


def check_arrays(kind, data, expected, rtol):
    names = [data.GetAbstractArray(i).GetName() for i in range(data.GetNumberOfArrays())]
    want_names = [a["name"] for a in expected]
    if names != want_names:
        fail(f"{kind} arrays {names}, expected {want_names}")
    for a in expected:
        arr = data.GetAbstractArray(a["name"])
        if arr is None:
            continue
        if arr.GetNumberOfComponents() != a["ncomp"]:
            fail(f"{kind} array {a['name']}: {arr.GetNumberOfComponents()} components, expected {a['ncomp']}")
            continue
        is_int = arr.GetDataType() in (6, 12, 16)  # VTK_INT, VTK_ID_TYPE, VTK_LONG_LONG
        if bool(a["int"]) != is_int:
            fail(f"{kind} array {a['name']}: data type {arr.GetDataTypeAsString()}, expected "
                 f"{'an integer' if a['int'] else 'a floating-point'} type")
        n = arr.GetNumberOfTuples() * arr.GetNumberOfComponents()
        got = [arr.GetValue(i) for i in range(n)]
        compare_values(f"{kind} array {a['name']}", got, a["values"], rtol)


def check_vtu(path, exp):
    grid = read(vtkXMLUnstructuredGridReader, path)
    if grid is None:
        fail(f"{path}: no output")
        return
    rtol = float(exp.get("rtol", 0.0))
    if grid.GetNumberOfPoints() != exp["npoints"]:
        fail(f"{grid.GetNumberOfPoints()} points, expected {exp['npoints']}")
    if grid.GetNumberOfCells() != exp["ncells"]:
        fail(f"{grid.GetNumberOfCells()} cells, expected {exp['ncells']}")
    types = [grid.GetCellType(i) for i in range(grid.GetNumberOfCells())]
    if types != exp["types"]:
        fail(f"cell types {types}, expected {exp['types']}")
    if "connectivity" in exp:
        conn = []
        for c in range(grid.GetNumberOfCells()):
            ids = grid.GetCell(c).GetPointIds()
            conn += [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
        compare_values("connectivity", conn, exp["connectivity"], 0.0)
    if "hex_volumes" in exp:
        # VTK's own volume of each hexahedron: positive only if the node order (Abaqus C3D8,
        # written unchanged) is also a valid VTK_HEXAHEDRON order.
        q = vtkMeshQuality()
        q.SetInputData(grid)
        q.SetHexQualityMeasureToVolume()
        q.Update()
        qa = q.GetOutput().GetCellData().GetArray("Quality")
        vols = [qa.GetValue(c) for c in range(grid.GetNumberOfCells()) if grid.GetCellType(c) == 12]
        compare_values("hex volumes", vols, exp["hex_volumes"], 1e-12)
    pts = grid.GetPoints()
    got = [] if pts is None else [pts.GetPoint(i)[k] for i in range(pts.GetNumberOfPoints()) for k in range(3)]
    compare_values("points", got, exp["points"], rtol)
    fd = grid.GetFieldData()
    if "time" in exp:
        arr = fd.GetArray("TimeValue")
        if arr is None:
            fail("no TimeValue field data")
        elif not close(arr.GetValue(0), exp["time"], rtol):
            fail(f"TimeValue {arr.GetValue(0)}, expected {exp['time']}")
    for name, strings in exp.get("field_strings", {}).items():
        arr = fd.GetAbstractArray(name)
        if arr is None:
            fail(f"no field data {name}")
            continue
        got = [arr.GetValue(i) for i in range(arr.GetNumberOfValues())]
        if got != strings:
            fail(f"field data {name} = {got}, expected {strings}")
    check_arrays("point", grid.GetPointData(), exp["point_arrays"], rtol)
    check_arrays("cell", grid.GetCellData(), exp["cell_arrays"], rtol)


def check_pvd(path, exp):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        fail(f"{path}: not well-formed XML ({exc})")
        return
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(f"{path}: root is <{root.tag} type={root.get('type')}>, expected <VTKFile type=Collection>")
    sets = root.findall("./Collection/DataSet")
    files = [d.get("file") for d in sets]
    times = [float(d.get("timestep")) for d in sets]
    if files != exp["files"]:
        fail(f"files {files}, expected {exp['files']}")
    compare_values("timesteps", times, exp["times"], 0.0)
    base = os.path.dirname(os.path.abspath(path))
    for f in files:
        data = read(vtkXMLGenericDataObjectReader, os.path.join(base, f))
        if data is None or data.GetNumberOfPoints() != exp["npoints"]:
            fail(f"{f}: could not be read as a data set of {exp['npoints']} points")


def main(argv):
    if len(argv) != 4 or argv[1] not in ("vtu", "pvd"):
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[3]) as f:
        exp = json.load(f)
    (check_vtu if argv[1] == "vtu" else check_pvd)(argv[2], exp)
    for e in errors:
        print(f"vtk_check.py {argv[2]}: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
