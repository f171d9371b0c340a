#!/usr/bin/python3
"""Read a `footfe mesh` mesh.vtu with VTK's reader and print one line:
npoints ncells nhex nlines tissue0 tissue1 tissue2 tissue3 tissue4 arrays(comma-separated)
Exit 77 if VTK cannot be imported (the calling test skips that part), 1 on a read error."""
import sys

try:
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
except Exception as exc:
    print(f"check_mesh_vtu.py: cannot import vtk ({exc})", file=sys.stderr)
    sys.exit(77)

r = vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1])
r.Update()
g = r.GetOutput()
if g is None or g.GetNumberOfCells() == 0:
    print("check_mesh_vtu.py: nothing read", file=sys.stderr)
    sys.exit(1)
n = g.GetNumberOfCells()
nhex = sum(1 for i in range(n) if g.GetCellType(i) == 12)
nline = sum(1 for i in range(n) if g.GetCellType(i) == 3)
t = g.GetCellData().GetArray("tissue")
counts = [0] * 5
for i in range(t.GetNumberOfTuples()):
    counts[int(t.GetValue(i))] += 1
names = [g.GetCellData().GetArrayName(i) for i in range(g.GetCellData().GetNumberOfArrays())]
names += [g.GetPointData().GetArrayName(i) for i in range(g.GetPointData().GetNumberOfArrays())]
print(g.GetNumberOfPoints(), n, nhex, nline, *counts, ",".join(names))
