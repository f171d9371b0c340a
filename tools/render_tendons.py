#!/usr/bin/python3
"""Draw footfe's tendon data (meshes/tendons.yaml) on the default bones, one PNG per stance
subphase with a medial and a lateral view, off screen with VTK:

  xvfb-run -a /usr/bin/python3 tools/render_tendons.py [--meshes DIR] [--out DIR] [--size W H]

Reads only the product's files: <meshes>/tendons.yaml, <meshes>/foot.yaml (the MTP axes) and
<meshes>/*.obj. In each subphase the shank points are turned by its ankle angle and the toes (bones
and tendon points) by its toe turn, as the file says; the foot stays in its own frame (before its
inclination). Drawn: the tendons active in Table 2 in colour (inactive ones thin grey), an arrow
of fixed length at each active insertion along its last segment, the pulley resultants (Table 2's
pulley reaction direction) in black at the wrap points, the ankle load (AJL) down the tibial axis
onto the trochlea in red, and the ground line. Writes <out>/tendons_<subphase>.png (default out:
docs/img). Exit code 0 on success, 1 on bad input.
"""
import argparse
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import derive_tendons as dt  # noqa: E402  (the same posing and lines of action as the file's)

try:
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkCommonTransforms import vtkTransform
    from vtkmodules.vtkFiltersCore import vtkTubeFilter
    from vtkmodules.vtkFiltersGeneral import vtkTransformPolyDataFilter
    from vtkmodules.vtkFiltersSources import vtkArrowSource, vtkSphereSource
    from vtkmodules.vtkIOGeometry import vtkOBJReader
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderWindow, vtkRenderer,
                                             vtkTextActor, vtkWindowToImageFilter)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL back end)
    import vtkmodules.vtkRenderingFreeType  # noqa: F401  (text)
except Exception as exc:
    print("render_tendons.py: cannot import vtk (%s); run with /usr/bin/python3 (python3-vtk9)" % exc,
          file=sys.stderr)
    sys.exit(1)

COLOURS = {"TA": (0.85, 0.10, 0.10), "EHL": (0.95, 0.50, 0.05), "EDL": (0.75, 0.65, 0.00),
           "PT": (0.55, 0.35, 0.15), "TS": (0.10, 0.35, 0.85), "TP": (0.00, 0.60, 0.60),
           "FHL": (0.10, 0.60, 0.10), "FDL": (0.45, 0.80, 0.25), "PL": (0.60, 0.10, 0.70),
           "PB": (0.90, 0.35, 0.70)}
ARROW_MM = 40.0


def model_from_file(meshes):
    """The tendon file read back into derive_tendons' rounded-model form, plus its raw contents."""
    with open(os.path.join(meshes, "tendons.yaml")) as f:
        tf = yaml.safe_load(f)
    with open(os.path.join(meshes, "foot.yaml")) as f:
        foot = yaml.safe_load(f)
    mtp = {m["toe"]: (m["point"], dt.unit(m["axis"])) for m in foot["positioning"]["mtp"]}
    m = {"ankle_point": tf["ankle"]["point"], "ankle_axis": dt.unit(tf["ankle"]["axis"]),
         "tibial": dt.unit(tf["tibial_axis"]), "mtp": mtp,
         "paths": {t["name"]: [(p["point"], p["body"]) for p in t["path"]] for t in tf["tendons"]},
         "angles": {s["name"]: (s["ankle_deg"], s["toe_turn_deg"]) for s in tf["subphases"]}}
    return tf, m


def polyline(points):
    pts, lines = vtkPoints(), vtkCellArray()
    for p in points:
        pts.InsertNextPoint(*p)
    lines.InsertNextCell(len(points))
    for i in range(len(points)):
        lines.InsertCellPoint(i)
    pd = vtkPolyData()
    pd.SetPoints(pts)
    pd.SetLines(lines)
    return pd


def actor_of(port_or_data, colour, opacity=1.0):
    mapper = vtkPolyDataMapper()
    if isinstance(port_or_data, vtkPolyData):
        mapper.SetInputData(port_or_data)
    else:
        mapper.SetInputConnection(port_or_data)
    a = vtkActor()
    a.SetMapper(mapper)
    a.GetProperty().SetColor(*colour)
    a.GetProperty().SetOpacity(opacity)
    return a


def tube(points, radius, colour):
    t = vtkTubeFilter()
    t.SetInputData(polyline(points))
    t.SetRadius(radius)
    t.SetNumberOfSides(10)
    return actor_of(t.GetOutputPort(), colour)


def arrow(start, direction, length, colour):
    """An arrow from start along the unit direction (vtkArrowSource points along +x, length 1)."""
    src = vtkArrowSource()
    src.SetTipResolution(16)
    src.SetShaftResolution(12)
    src.SetShaftRadius(0.05)
    src.SetTipRadius(0.12)
    src.SetTipLength(0.3)
    x = dt.unit(direction)
    helper = [0.0, 0.0, 1.0] if abs(x[2]) < 0.9 else [1.0, 0.0, 0.0]
    z = dt.unit(dt.cross(x, helper))
    y = dt.cross(z, x)
    tr = vtkTransform()
    tr.Translate(*start)
    tr.Concatenate([x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0, 0, 0, 0, 1])
    tr.Scale(length, length, length)
    f = vtkTransformPolyDataFilter()
    f.SetInputConnection(src.GetOutputPort())
    f.SetTransform(tr)
    return actor_of(f.GetOutputPort(), colour)


def sphere(centre, radius, colour):
    s = vtkSphereSource()
    s.SetCenter(*centre)
    s.SetRadius(radius)
    s.SetThetaResolution(16)
    s.SetPhiResolution(12)
    return actor_of(s.GetOutputPort(), colour)


def bone_actor(meshes, bone, m, sp):
    r = vtkOBJReader()
    r.SetFileName(os.path.join(meshes, bone + ".obj"))
    port = r.GetOutputPort()
    toes = m["angles"][sp][1]
    if bone in m["mtp"] and toes != 0.0:
        point, axis = m["mtp"][bone]
        tr = vtkTransform()
        tr.PostMultiply()
        tr.Translate(-point[0], -point[1], -point[2])
        tr.RotateWXYZ(toes, *axis)
        tr.Translate(*point)
        f = vtkTransformPolyDataFilter()
        f.SetInputConnection(port)
        f.SetTransform(tr)
        port = f.GetOutputPort()
    a = actor_of(port, (0.93, 0.89, 0.80), 0.45)
    a.GetProperty().SetAmbient(0.6)  # soft shading: the bones are the backdrop, the tendons the subject
    a.GetProperty().SetDiffuse(0.4)
    return a


def pulley_resultant(tf, m, sp_name, region, loads):
    """Where and along what Table 2's pulley reaction acts: the tendons' wrap resultants weighted by
    their Table 2 forces (by 1 each when none of them is listed), drawn at the first one's wrap point."""
    members = [t for t in tf["tendons"] if t["pulley"] and t["pulley"]["region"] == region]
    weighted = any(loads.get(t["name"], 0) > 0 for t in members)
    total, at = [0.0, 0.0, 0.0], None
    for t in members:
        k = t["pulley"]["index"]
        p = dt.posed(m, t["name"], sp_name)
        w = dt.add(dt.unit(dt.sub(p[k - 1], p[k])), dt.unit(dt.sub(p[k + 1], p[k])))
        total = dt.add(total, dt.scale(loads.get(t["name"], 0) if weighted else 1.0, w))
        at = at or p[k]
    return at, total


def scene(meshes, tf, m, sp, view):
    """Renderer of one subphase seen from +y (medial) or -y (lateral)."""
    ren = vtkRenderer()
    ren.SetBackground(1.0, 1.0, 1.0)
    name = sp["name"]
    loads = sp.get("table2_N") or {}
    for bone in dt.OS_BONES:
        ren.AddActor(bone_actor(meshes, bone, m, name))
    ren.AddActor(tube([[-40.0, 0.0, 0.0], [290.0, 0.0, 0.0]], 0.6, (0.3, 0.3, 0.3)))  # the ground, z = 0
    tib = dt.tibial_at(m, name)
    ap = m["ankle_point"]
    ren.AddActor(tube([ap, dt.add(ap, dt.scale(150.0, tib))], 0.5, (0.55, 0.55, 0.55)))
    for t in tf["tendons"]:
        n = t["name"]
        p = dt.posed(m, n, name)
        active = loads.get(n, 0) > 0
        ren.AddActor(tube(p, 1.3 if active else 0.5, COLOURS[n] if active else (0.6, 0.6, 0.6)))
        if active:
            ren.AddActor(arrow(p[-1], dt.unit(dt.sub(p[-2], p[-1])), ARROW_MM, COLOURS[n]))
            if t["pulley"]:
                ren.AddActor(sphere(p[t["pulley"]["index"]], 2.5, COLOURS[n]))
    for region, abbrev in dt.PULLEY_LOAD.items():
        if loads.get(abbrev, 0) > 0 and region.startswith(view):  # each pulley on its own side
            at, v = pulley_resultant(tf, m, name, region, loads)
            ren.AddActor(arrow(at, v, ARROW_MM, (0.0, 0.0, 0.0)))
    if loads.get("AJL", 0) > 0:
        top = dt.add(ap, dt.scale(ARROW_MM + 20.0, tib))
        ren.AddActor(arrow(top, dt.scale(-1.0, tib), ARROW_MM, (0.9, 0.0, 0.0)))
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    cam.SetFocalPoint(128.0, 0.0, 112.0)
    cam.SetPosition(128.0, 1000.0 if view == "medial" else -1000.0, 112.0)
    cam.SetViewUp(0.0, 0.0, 1.0)
    cam.SetParallelScale(131.0)
    ren.ResetCameraClippingRange()
    label = vtkTextActor()
    label.SetInput("%s, %s: ankle %+.2f deg, toes %+.1f deg" % (
        name.replace("_", " "), view, sp["ankle_deg"], sp["toe_turn_deg"]))
    label.GetTextProperty().SetColor(0.0, 0.0, 0.0)
    label.GetTextProperty().SetFontSize(13)
    label.SetPosition(10, 8)
    ren.AddActor2D(label)
    return ren


def legend(tf, sp):
    loads = sp.get("table2_N") or {}
    names = [t["name"] for t in tf["tendons"] if loads.get(t["name"], 0) > 0]
    text = "active (Table 2): " + ", ".join("%s %.0f N" % (n, loads[n]) for n in names)
    extra = [k for k in ("MED_PULLEY", "LAT_PULLEY", "AJL", "AH") if loads.get(k, 0) > 0]
    if extra:
        text += "\n" + ", ".join("%s %.0f N" % (k, loads[k]) for k in extra)
    text += "\narrows: each insertion along its last segment (40 mm)"
    text += "\nblack: pulley reaction (its own side); red: AJL; grey line: tibial axis"
    a = vtkTextActor()
    a.SetInput(text)
    a.GetTextProperty().SetColor(0.1, 0.1, 0.1)
    a.GetTextProperty().SetFontSize(11)
    a.SetPosition(8, 390)
    return a


def render(meshes, tf, m, sp, path, size):
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetMultiSamples(0)
    win.SetSize(*size)
    for i, view in enumerate(("medial", "lateral")):
        ren = scene(meshes, tf, m, sp, view)
        ren.SetViewport(0.5 * i, 0.0, 0.5 * (i + 1), 1.0)
        if i == 0:
            ren.AddActor2D(legend(tf, sp))
        win.AddRenderer(ren)
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    w = vtkPNGWriter()
    w.SetFileName(path)
    w.SetInputConnection(grab.GetOutputPort())
    w.Write()


def main(argv):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--meshes", default=os.path.join(here, "meshes"))
    ap.add_argument("--out", default=os.path.join(here, "docs", "img"))
    ap.add_argument("--size", type=int, nargs=2, default=(1000, 470), metavar=("W", "H"))
    a = ap.parse_args(argv)
    try:
        tf, m = model_from_file(a.meshes)
    except (OSError, yaml.YAMLError, KeyError, TypeError) as e:
        print("render_tendons.py: cannot read the tendon data in %s (%s)" % (a.meshes, e), file=sys.stderr)
        return 1
    os.makedirs(a.out, exist_ok=True)
    for sp in tf["subphases"]:
        render(a.meshes, tf, m, sp, os.path.join(a.out, "tendons_%s.png" % sp["name"]), a.size)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
