#!/usr/bin/python3
"""Render a footfe VTU result to a PNG with VTK, off screen.

  xvfb-run -a /usr/bin/python3 tools/render_vtu.py in.vtu out.png --field von_mises \
      [--component N] [--warp displacement --scale S] [--view iso|medial|lateral|plantar|dorsal] \
      [--range MIN MAX] [--size W H] [--title TEXT]

Hexahedra are drawn as their outer surface, rods as lines, both coloured by the field (a cell
or point array; multi-component arrays by magnitude unless --component is given) with one colour
bar that names the field and its unit; cells where a standard field does not apply (stress on
rods, axial force on hexes) are grey and outside the colour range. --warp moves points by the given point vector times
--scale (default 1). Views use footfe's axes (x heel->toes, y medial, z up, right foot):
medial looks from +y, lateral from -y, plantar from below, dorsal from above, iso from
anterior-lateral-above. Exit code 0 on success, 1 on a bad file or field, 2 on usage errors.
"""
import argparse
import sys

try:
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_LINE, vtkDataObject
    from vtkmodules.vtkFiltersExtraction import vtkExtractCells
    from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
    from vtkmodules.vtkFiltersGeneral import vtkWarpVector
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkDataSetMapper, vtkRenderWindow,
                                             vtkRenderer, vtkWindowToImageFilter, vtkTextActor)
    from vtkmodules.vtkCommonCore import vtkIdList, vtkLookupTable
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL back end)
    import vtkmodules.vtkRenderingFreeType  # noqa: F401  (text for the colour bar)
except Exception as exc:
    print(f"render_vtu.py: cannot import vtk ({exc}); run with /usr/bin/python3 (python3-vtk9)", file=sys.stderr)
    sys.exit(1)

# Units of footfe's standard fields (docs/output.md).
UNITS = {
    "displacement": "mm", "reaction_force": "N", "cauchy_stress": "MPa", "von_mises": "MPa",
    "principal_stress": "MPa", "max_principal_strain": "-", "axial_force": "N",
    "material": "index", "rod_flags": "bits",
}

# Fields defined on one element kind only.
HEX_ONLY = {"cauchy_stress", "von_mises", "principal_stress", "max_principal_strain"}
ROD_ONLY = {"axial_force", "rod_flags"}

# Camera direction (from the focal point towards the camera) and view-up per view.
VIEWS = {
    "iso": ((1.0, -1.2, 0.9), (0.0, 0.0, 1.0)),
    "medial": ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    "lateral": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    "plantar": ((0.0, 0.0, -1.0), (1.0, 0.0, 0.0)),
    "dorsal": ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0)),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("vtu")
    ap.add_argument("png")
    ap.add_argument("--field", default="von_mises")
    ap.add_argument("--component", type=int, default=-1, help="component index (default: magnitude)")
    ap.add_argument("--warp", default=None, help="point vector array to displace by, e.g. displacement")
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--view", choices=sorted(VIEWS), default="iso")
    ap.add_argument("--range", type=float, nargs=2, default=None, metavar=("MIN", "MAX"))
    ap.add_argument("--size", type=int, nargs=2, default=(1200, 900), metavar=("W", "H"))
    ap.add_argument("--title", default=None)
    args = ap.parse_args()

    reader = vtkXMLUnstructuredGridReader()
    errors = []
    reader.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    reader.SetFileName(args.vtu)
    reader.Update()
    grid = reader.GetOutput()
    if errors or grid is None or grid.GetNumberOfPoints() == 0:
        print(f"render_vtu.py: cannot read {args.vtu}", file=sys.stderr)
        return 1

    on_cells = grid.GetCellData().GetArray(args.field) is not None
    arr = grid.GetCellData().GetArray(args.field) if on_cells else grid.GetPointData().GetArray(args.field)
    if arr is None:
        names = [grid.GetCellData().GetArrayName(i) for i in range(grid.GetCellData().GetNumberOfArrays())]
        names += [grid.GetPointData().GetArrayName(i) for i in range(grid.GetPointData().GetNumberOfArrays())]
        print(f"render_vtu.py: {args.vtu} has no array {args.field} (has: {', '.join(names)})", file=sys.stderr)
        return 1
    ncomp = arr.GetNumberOfComponents()
    if args.component >= ncomp:
        print(f"render_vtu.py: {args.field} has {ncomp} components", file=sys.stderr)
        return 1
    comp = args.component if ncomp > 1 else 0  # -1: magnitude
    # footfe writes 0 for "does not apply" (hex-only fields on rods, rod-only fields on hexes,
    # docs/output.md); such cells are drawn grey and left out of the colour range.
    applies = {VTK_HEXAHEDRON: args.field not in ROD_ONLY, VTK_LINE: args.field not in HEX_ONLY}
    if not on_cells:
        applies = {VTK_HEXAHEDRON: True, VTK_LINE: True}
    if args.range:
        lo, hi = args.range
    elif on_cells:
        vals = []
        for c in range(grid.GetNumberOfCells()):
            if applies.get(grid.GetCellType(c), True):
                t = arr.GetTuple(c)
                vals.append(t[comp] if comp >= 0 else sum(v * v for v in t) ** 0.5)
        lo, hi = (min(vals), max(vals)) if vals else (0.0, 1.0)
    else:
        lo, hi = arr.GetRange(comp if comp >= 0 else -1)
    if hi <= lo:  # a constant field: widen by 5 % so the colour bar stays readable
        d = 0.05 * abs(lo) if lo else 1.0
        lo, hi = lo - d, hi + d

    src = reader.GetOutputPort()
    if args.warp:
        if grid.GetPointData().GetArray(args.warp) is None:
            print(f"render_vtu.py: no point array {args.warp} to warp by", file=sys.stderr)
            return 1
        warp = vtkWarpVector()
        warp.SetInputConnection(src)
        warp.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, args.warp)
        warp.SetScaleFactor(args.scale)
        src = warp.GetOutputPort()

    lut = vtkLookupTable()
    lut.SetHueRange(0.667, 0.0)  # blue (low) to red (high), the usual FE contour map
    lut.SetNumberOfTableValues(256)
    lut.SetTableRange(lo, hi)
    if ncomp > 1:
        if comp >= 0:
            lut.SetVectorModeToComponent()
            lut.SetVectorComponent(comp)
        else:
            lut.SetVectorModeToMagnitude()
    lut.Build()

    renderer = vtkRenderer()
    renderer.SetBackground(1.0, 1.0, 1.0)
    # vtkExtractCellsByType (VTK 9.1) drops cell data, so select cells by id list instead.
    for cell_type, is_line in ((VTK_HEXAHEDRON, False), (VTK_LINE, True)):
        ids = vtkIdList()
        for c in range(grid.GetNumberOfCells()):
            if grid.GetCellType(c) == cell_type:
                ids.InsertNextId(c)
        if ids.GetNumberOfIds() == 0:
            continue
        ext = vtkExtractCells()
        ext.SetInputConnection(src)
        ext.SetCellList(ids)
        port = ext.GetOutputPort()
        if not is_line:
            surf = vtkDataSetSurfaceFilter()
            surf.SetInputConnection(port)
            port = surf.GetOutputPort()
        mapper = vtkDataSetMapper()
        mapper.SetInputConnection(port)
        mapper.SetLookupTable(lut)
        mapper.UseLookupTableScalarRangeOn()
        mapper.SetScalarVisibility(applies[cell_type])
        if on_cells:
            mapper.SetScalarModeToUseCellFieldData()
        else:
            mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray(args.field)
        actor = vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().SetColor(0.6, 0.6, 0.6)  # used where the field does not apply
        actor.GetProperty().SetAmbient(0.25)
        actor.GetProperty().SetDiffuse(0.8)
        if is_line:
            actor.GetProperty().SetLineWidth(3.0)
        else:
            actor.GetProperty().EdgeVisibilityOn()
            actor.GetProperty().SetEdgeColor(0.25, 0.25, 0.25)
            actor.GetProperty().SetLineWidth(0.5)
        renderer.AddActor(actor)

    unit = UNITS.get(args.field, "")
    # Two short lines so that long field names are not clipped by the bar's width.
    label = args.field
    if ncomp > 1:
        # component names (s11.., x y z) are stored in footfe's files
        cname = arr.GetComponentName(comp) if comp >= 0 else None
        label += (f" {cname}" if cname else f" [{comp}]") if comp >= 0 else " |.|"
    if unit:
        label += f"\n({unit})"
    bar = vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle(label)
    bar.SetNumberOfLabels(6)
    bar.SetLabelFormat("%-#8.3g")
    bar.SetWidth(0.12)
    bar.SetHeight(0.7)
    bar.SetPosition(0.84, 0.12)
    for tp in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        tp.SetColor(0.0, 0.0, 0.0)
        tp.ShadowOff()
        tp.ItalicOff()
    bar.GetTitleTextProperty().SetFontSize(14)
    bar.UnconstrainedFontSizeOn()
    renderer.AddActor2D(bar)

    title = args.title if args.title is not None else f"{args.vtu}  [{args.view} view" + (
        f", {args.warp} x {args.scale:g}]" if args.warp else "]")
    text = vtkTextActor()
    text.SetInput(title)
    text.GetTextProperty().SetColor(0.0, 0.0, 0.0)
    text.GetTextProperty().SetFontSize(16)
    text.SetPosition(10, 10)
    renderer.AddActor2D(text)

    direction, up = VIEWS[args.view]
    cam = renderer.GetActiveCamera()
    cam.SetFocalPoint(0.0, 0.0, 0.0)
    cam.SetPosition(*direction)
    cam.SetViewUp(*up)
    renderer.ResetCamera()
    cam.Zoom(0.9)

    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(renderer)
    win.SetSize(*args.size)
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    png = vtkPNGWriter()
    png.SetFileName(args.png)
    png.SetInputConnection(grab.GetOutputPort())
    png.Write()
    return 0


if __name__ == "__main__":
    sys.exit(main())
