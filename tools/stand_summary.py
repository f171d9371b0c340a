#!/usr/bin/env python3
"""What a standing solve did, in figures (docs/pipeline.md, "The standing solve").

    python3 tools/stand_summary.py DIR

DIR is the output of `footfe mesh ... --stand N -o DIR` with `footfe solve DIR/mesh.inp -o
DIR/solve` run in it. Prints the ground reaction (total and per PLANTAR_<box>), the trochlea's
(REG_AJL) horizontal reaction and the moment of the plantar reactions about the trochlea, the
largest von Mises stress per tissue and per bone with where it is (element centroid in the
reference configuration) and the nearest ligament-rod end, the largest displacement per bone, the rods in tension per ligament, and the largest
fat-pad strain. Plain Python (no numpy), reads mesh.inp, solve/nodes.csv and solve/elements.csv.
"""
import csv
import math
import os
import sys


def read_deck(path):
    """Node coordinates, element connectivity (hex only) and the node / element sets."""
    x, hexes, nsets, elsets = {}, {}, {}, {}
    mode, cur = None, None
    with open(path) as f:
        for line in f:
            if line.startswith("**"):
                continue
            if line.startswith("*"):
                kw = line.upper()
                mode, cur = None, None
                if kw.startswith("*NODE") and not kw.startswith("*NODE PRINT"):
                    mode = "node"
                elif kw.startswith("*ELEMENT"):
                    mode = "hex" if "C3D8" in kw else "other"
                elif kw.startswith("*NSET") or kw.startswith("*ELSET"):
                    name = [p.split("=")[1].strip() for p in line.split(",") if "SET=" in p.upper()][0]
                    mode = "nset" if kw.startswith("*NSET") else "elset"
                    cur = (nsets if mode == "nset" else elsets).setdefault(name, [])
                elif kw.startswith("*STEP"):
                    break
                continue
            vals = [v for v in line.strip().split(",") if v.strip()]
            if mode == "node":
                x[int(vals[0])] = tuple(float(v) for v in vals[1:4])
            elif mode == "hex":
                hexes[int(vals[0])] = [int(v) for v in vals[1:9]]
            elif mode in ("nset", "elset"):
                cur.extend(int(v) for v in vals)
    return x, hexes, nsets, elsets


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    x, hexes, nsets, elsets = read_deck(os.path.join(d, "mesh.inp"))
    u, rf = {}, {}
    with open(os.path.join(d, "solve", "nodes.csv")) as f:
        for r in csv.DictReader(f):
            i = int(r["id"])
            u[i] = (float(r["ux"]), float(r["uy"]), float(r["uz"]))
            rf[i] = (float(r["rfx"]), float(r["rfy"]), float(r["rfz"]))
    vm, mat, axial = {}, {}, {}
    with open(os.path.join(d, "solve", "elements.csv")) as f:
        for r in csv.DictReader(f):
            i = int(r["id"])
            mat[i] = r["material"]
            if r["type"] == "C3D8":
                vm[i] = float(r["von_mises"])
            else:
                axial[i] = float(r["axial_force"] or 0)

    def total(nodes):
        return [sum(rf[n][k] for n in nodes) for k in range(3)]

    skin = nsets["PLANTAR_SKIN"]
    g = total(skin)
    print("ground reaction (PLANTAR_SKIN, %d nodes): (%.4f, %.4f, %.6f) N" % (len(skin), *g))
    for name in sorted(s for s in nsets if s.startswith("PLANTAR_") and s != "PLANTAR_SKIN"):
        print("  %-22s %8.1f N  (%4.1f %%)" % (name, total(nsets[name])[2], 100 * total(nsets[name])[2] / g[2]))
    ajl = nsets.get("REG_AJL", [])
    if ajl:
        a = total(ajl)
        c = [sum(x[n][k] for n in ajl) / len(ajl) for k in range(3)]
        print("trochlea (REG_AJL, %d nodes) reaction (%.2f, %.2f, %.2f) N, |horizontal| %.2f N, centre (%.1f %.1f %.1f)"
              % (len(ajl), *a, math.hypot(a[0], a[1]), *c))
        # Moment of the ground reactions about the trochlea centre (deformed positions).
        m = [0.0, 0.0, 0.0]
        for n in skin:
            r = [x[n][k] + u[n][k] - c[k] for k in range(3)]
            f = rf[n]
            m[0] += r[1] * f[2] - r[2] * f[1]
            m[1] += r[2] * f[0] - r[0] * f[2]
            m[2] += r[0] * f[1] - r[1] * f[0]
        cop = [sum((x[n][k] + u[n][k]) * rf[n][2] for n in skin) / g[2] for k in range(2)]
        print("  centre of ground pressure (%.1f, %.1f) mm; ground moment about the trochlea (%.0f, %.0f, %.0f) N mm"
              % (*cop, *m))
    # Tissue and bone of every hex.
    bone_of = {}
    for name, items in elsets.items():
        if name.startswith("BONE_") and name != "BONE_ALL":
            for e in items:
                bone_of[e] = name[5:]

    def centroid(e):  # reference position, to find it on mesh.vtu
        return [sum(x[n][k] for n in hexes[e]) / 8 for k in range(3)]

    best = {}
    for e, v in vm.items():
        key = mat[e]
        if key not in best or v > vm[best[key]]:
            best[key] = e
    for key, e in sorted(best.items()):
        where = bone_of.get(e, "")
        print("max von Mises %-14s %8.4f MPa at element %d %s, reference centroid (%.1f %.1f %.1f)" % (key, vm[e], e, where,
                                                                                           *centroid(e)))
    per_bone = {}
    for e, b in bone_of.items():
        if b not in per_bone or vm[e] > vm[per_bone[b]]:
            per_bone[b] = e
    rod_end = {}
    with open(os.path.join(d, "mesh.inp")) as f:
        on = False
        for line in f:
            if line.startswith("*"):
                on = line.upper().startswith("*ELEMENT") and "T3D2" in line.upper()
                continue
            if on:
                v = [int(t) for t in line.strip().split(",") if t.strip()]
                rod_end.setdefault(v[1], []).append(v[0])
                rod_end.setdefault(v[2], []).append(v[0])

    def nearest_rod(e):
        c = centroid(e)
        dmin, fz = 1e30, 0.0
        for n, rs in rod_end.items():
            dd = math.dist(x[n], c)
            if dd < dmin:
                dmin, fz = dd, max(axial.get(r, 0.0) for r in rs)
        return dmin, fz

    print("per bone: max von Mises (MPa), at reference (x y z), nearest rod end (mm) and its force (N), largest |u| (mm)")
    umax = {}
    for e, b in bone_of.items():
        for n in hexes[e]:
            umax[b] = max(umax.get(b, 0.0), math.sqrt(sum(c * c for c in u[n])))
    for b, e in sorted(per_bone.items(), key=lambda t: -vm[t[1]]):
        print("  %-22s %8.4f  (%.0f %.0f %.0f)  rod end %4.1f mm %6.1f N  %.2f" % (b, vm[e], *centroid(e),
                                                                            *nearest_rod(e), umax[b]))
    lig = {}
    for name, items in elsets.items():
        if name.startswith("LIG_"):
            for e in items:
                lig[e] = name[4:]
    sums = {}
    for e, fa in axial.items():
        s = sums.setdefault(lig.get(e, "?"), [0, 0, 0.0, 0.0])
        s[0] += 1
        if fa > 0:
            s[1] += 1
            s[2] += fa
            s[3] = max(s[3], fa)
    taut = sum(s[1] for s in sums.values())
    print("rods in tension: %d of %d; bundles by total force (N):" % (taut, len(axial)))
    for name, s in sorted(sums.items(), key=lambda t: -t[1][2])[:12]:
        print("  %-36s %2d/%2d taut  total %7.1f  largest %6.1f" % (name, s[1], s[0], s[2], s[3]))


if __name__ == "__main__":
    main()
