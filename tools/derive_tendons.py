#!/usr/bin/python3
"""Derive footfe's tendon data (meshes/tendons.yaml, format footfe-tendons-1) from the OpenSim
gait2392 right leg, once, with provenance. footfe itself never reads ../shared: it reads the file
this tool writes.

  /usr/bin/python3 tools/derive_tendons.py [--shared DIR] [--meshes DIR] [-o FILE] [--doc FILE]

--shared  the shared data folder (default: ../shared beside the repository, else ../../shared)
--meshes  footfe's default bones and foot.yaml (default: meshes/ of the repository)
-o        the tendon file to write (default: <meshes>/tendons.yaml)
--doc     a markdown file whose section between the lines '<!-- derive_tendons: begin -->' and
          '<!-- derive_tendons: end -->' is replaced by the tables of the lines of action
          (docs/loads.md)

Reads ../shared/anatomy/opensim_gait2392_right (muscle_paths.csv, joint_axes.csv, the bone OBJs),
../shared/gait (inverse-kinematics angles, ground reaction), ../shared/spec (Tables 1 and 2 of
seed 001) and footfe's meshes/*.obj and meshes/foot.yaml. The method is docs/loads.md's; every
number written is computed here, and the output is the same byte for byte on every run.
Plain python 3 with Debian's python3-yaml; exit code 0 on success, 1 on bad input.
"""
import argparse
import csv
import math
import os
import sys

import yaml

FORMAT = "footfe-tendons-1"
BODY_WEIGHT = 600.0  # N, seed 001's body weight (Table 2)
FAR_MM = 8.0         # a path point farther than this from its body's surface is flagged
OS_DIR = "anatomy/opensim_gait2392_right"

# footfe bone -> the gait2392 surfaces that make it (the phalanges of a toe are one body)
OS_BONES = {
    "calcaneus": ["calcaneous_rv"], "talus": ["talus_rv"], "navicular": ["navicular_rv"],
    "cuboid": ["cuboid_rv"], "cuneiform_medial": ["first_cuneiform_rv"],
    "cuneiform_intermediate": ["second_cuneiform_rv"], "cuneiform_lateral": ["third_cuneiform_rv"],
    **{"metatarsal_%d" % i: ["metatarsal%d_rv" % i] for i in range(1, 6)},
    "toe_1": ["prox_phalanx1_rvs", "distal_phalanx1_rvs"],
    **{"toe_%d" % i: ["prox_phalanx%d_rvs" % i, "mid_phalanx%d_rvs" % i, "distal_phalanx%d_rvs" % i]
       for i in range(2, 6)},
}
TOES = ["toe_%d" % i for i in range(1, 6)]

# Table 2's muscles that gait2392 has: footfe name, OpenSim muscle, muscles sharing its
# insertion, and the pulley region of foot.yaml it wraps around (None: no pulley)
MUSCLES = [
    ("TA", "tib_ant_r", [], None), ("EHL", "ext_hal_r", [], None), ("EDL", "ext_dig_r", [], None),
    ("PT", "per_tert_r", [], None), ("TS", "soleus_r", ["med_gas_r", "lat_gas_r"], None),
    ("TP", "tib_post_r", [], "medial_pulley"), ("FHL", "flex_hal_r", [], "medial_pulley"),
    ("FDL", "flex_dig_r", [], "medial_pulley"), ("PL", "per_long_r", [], "lateral_pulley"),
    ("PB", "per_brev_r", [], "lateral_pulley"),
]
PULLEY_LOAD = {"medial_pulley": "MED_PULLEY", "lateral_pulley": "LAT_PULLEY"}


class InputError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# small vector algebra (3-vectors as lists, 3x3 matrices as lists of rows)

def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def add(a, b): return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
def scale(s, a): return [s * a[0], s * a[1], s * a[2]]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def norm(a): return math.sqrt(dot(a, a))
def unit(a): return scale(1.0 / norm(a), a)
def matvec(m, v): return [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
def matmul(a, b): return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def angle_deg(a, b): return math.degrees(math.acos(max(-1.0, min(1.0, dot(unit(a), unit(b))))))


def axis_rotation(axis, deg):
    """Rotation matrix by deg about a unit axis, right-hand rule (Rodrigues)."""
    a, q = unit(axis), math.radians(deg)
    c, s = math.cos(q), math.sin(q)
    return [[c + (1 - c) * a[0] * a[0], (1 - c) * a[0] * a[1] - s * a[2], (1 - c) * a[0] * a[2] + s * a[1]],
            [(1 - c) * a[1] * a[0] + s * a[2], c + (1 - c) * a[1] * a[1], (1 - c) * a[1] * a[2] - s * a[0]],
            [(1 - c) * a[2] * a[0] - s * a[1], (1 - c) * a[2] * a[1] + s * a[0], c + (1 - c) * a[2] * a[2]]]


def turn_about(point, axis, deg, p):
    """p turned by deg about the line through point along axis."""
    return add(point, matvec(axis_rotation(axis, deg), sub(p, point)))


def osim_to_footfe_axes(p):
    """The axis change of docs/foot_model.md: (x, y, z)_footfe = (x, -z, y)_OpenSim."""
    return [p[0], -p[2], p[1]]


def jacobi_eigen(a):
    """Eigenvalues and eigenvectors (columns) of a small symmetric matrix, cyclic Jacobi."""
    n = len(a)
    a = [row[:] for row in a]
    v = [[float(i == j) for j in range(n)] for i in range(n)]
    for _ in range(100):
        if sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j) < 1e-24:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if a[p][q] == 0.0:
                    continue
                th = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = (1.0 if th >= 0 else -1.0) / (abs(th) + math.sqrt(th * th + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for m in (a, v):
                    for k in range(n):
                        mkp, mkq = m[k][p], m[k][q]
                        m[k][p], m[k][q] = c * mkp - s * mkq, s * mkp + c * mkq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return [a[i][i] for i in range(n)], v


def rigid_fit(src, dst):
    """Rotation R, translation t and the least-squares scale s minimising sum |R src_i + t - dst_i|^2
    (Horn 1987, J. Opt. Soc. Am. A 4: 629, unit quaternions); s is reported, not applied."""
    n = len(src)
    cs = [sum(p[k] for p in src) / n for k in range(3)]
    cd = [sum(p[k] for p in dst) / n for k in range(3)]
    s = [[sum((src[i][a] - cs[a]) * (dst[i][b] - cd[b]) for i in range(n)) for b in range(3)] for a in range(3)]
    (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = s
    nmat = [[xx + yy + zz, yz - zy, zx - xz, xy - yx], [yz - zy, xx - yy - zz, xy + yx, zx + xz],
            [zx - xz, xy + yx, -xx + yy - zz, yz + zy], [xy - yx, zx + xz, yz + zy, -xx - yy + zz]]
    val, vec = jacobi_eigen(nmat)
    k = max(range(4), key=lambda i: val[i])
    w, x, y, z = (vec[i][k] for i in range(4))
    r = [[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (y * x + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
         [2 * (z * x - w * y), 2 * (z * y + w * x), w * w - x * x - y * y + z * z]]
    t = sub(cd, matvec(r, cs))
    num = sum(dot(sub(dst[i], cd), matvec(r, sub(src[i], cs))) for i in range(n))
    den = sum(dot(sub(src[i], cs), sub(src[i], cs)) for i in range(n))
    return r, t, num / den


# ---------------------------------------------------------------------------------------------
# surfaces

def read_obj(path):
    """Vertices and triangles of a Wavefront OBJ (v and triangular f lines)."""
    verts, tris = [], []
    try:
        with open(path) as f:
            for lineno, line in enumerate(f, 1):
                w = line.split()
                if not w or w[0] not in ("v", "f"):
                    continue
                try:
                    if w[0] == "v":
                        verts.append([float(x) for x in w[1:4]])
                    else:
                        tris.append([int(x.split("/")[0]) - 1 for x in w[1:4]])
                except ValueError:
                    raise InputError("%s:%d: expected 'v x y z' or 'f a b c'" % (path, lineno))
    except OSError as e:
        raise InputError("%s: cannot read (%s)" % (path, e.strerror))
    if not tris:
        raise InputError("%s: no triangles" % path)
    return verts, tris


def surface_centroid(mesh):
    """Area-weighted centroid of the triangles (as tests/test_mesh_geometry_obj.h's geo_principal)."""
    verts, tris = mesh
    area, c = 0.0, [0.0, 0.0, 0.0]
    for t in tris:
        a, b, d = (verts[i] for i in t)
        n = cross(sub(b, a), sub(d, a))
        ar = 0.5 * norm(n)
        area += ar
        c = add(c, scale(ar / 3.0, add(add(a, b), d)))
    return scale(1.0 / area, c)


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def point_triangle_d2(p, a, b, c):
    """Squared distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5)."""
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return dot(ap, ap)
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return dot(bp, bp)
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        q = sub(add(a, scale(d1 / (d1 - d3), ab)), p)
        return dot(q, q)
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return dot(cp, cp)
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        q = sub(add(a, scale(d2 / (d2 - d6), ac)), p)
        return dot(q, q)
    va = d3 * d6 - d5 * d4
    if va <= 0 and d4 - d3 >= 0 and d5 - d6 >= 0:
        q = sub(add(b, scale((d4 - d3) / ((d4 - d3) + (d5 - d6)), sub(c, b))), p)
        return dot(q, q)
    den = 1.0 / (va + vb + vc)
    q = sub(add(a, add(scale(vb * den, ab), scale(vc * den, ac))), p)
    return dot(q, q)


def surface_distance(mesh, p):
    verts, tris = mesh
    return math.sqrt(min(point_triangle_d2(p, verts[t[0]], verts[t[1]], verts[t[2]]) for t in tris))


def nearest_bone(meshes, names, p):
    """(distance, bone) of the surface nearest to p among names."""
    return min((surface_distance(meshes[b], p), b) for b in names)


# ---------------------------------------------------------------------------------------------
# inputs

def read_csv(path):
    """Rows of a CSV whose comment lines start with '#', as dicts of strings."""
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(line for line in f if not line.startswith("#")))
    except OSError as e:
        raise InputError("%s: cannot read (%s)" % (path, e.strerror))


def number(row, key, path):
    try:
        return float(row[key])
    except (KeyError, TypeError, ValueError):
        raise InputError("%s: expected a number in column '%s', row %s" % (path, key, row))


def read_inputs(shared, meshes_dir):
    d = {"shared": shared}
    osd = os.path.join(shared, OS_DIR)
    d["os_mesh"] = {}
    for bone, files in OS_BONES.items():
        verts, tris = [], []
        for f in files:
            v, t = read_obj(os.path.join(osd, f + ".obj"))
            tris += [[i + len(verts) for i in tri] for tri in t]
            verts += [osim_to_footfe_axes(p) for p in v]
        d["os_mesh"][bone] = (verts, tris)
    d["ff_mesh"] = {b: read_obj(os.path.join(meshes_dir, b + ".obj")) for b in OS_BONES}
    foot_path = os.path.join(meshes_dir, "foot.yaml")
    try:
        with open(foot_path) as f:
            d["foot"] = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise InputError("%s: cannot read (%s)" % (foot_path, e))
    d["paths"] = read_csv(os.path.join(osd, "muscle_paths.csv"))
    d["joints"] = {r["joint"]: r for r in read_csv(os.path.join(osd, "joint_axes.csv"))}
    d["table1"] = read_csv(os.path.join(shared, "spec/stance_kinematics.csv"))
    d["table2"] = {r["abbrev"]: r for r in read_csv(os.path.join(shared, "spec/stance_loads.csv"))}
    d["angles"] = read_csv(os.path.join(shared, "gait/opensim_subject01_walk1_angles_right.csv"))
    d["grf"] = read_csv(os.path.join(shared, "gait/opensim_subject01_walk1_grf_right.csv"))
    return d


def joint(d, name):
    r = d["joints"].get(name)
    if r is None:
        raise InputError("joint_axes.csv: no joint '%s'" % name)
    p = "joint_axes.csv"
    return ([number(r, k, p) for k in ("ax", "ay", "az")], [number(r, k, p) for k in ("cx_mm", "cy_mm", "cz_mm")])


# ---------------------------------------------------------------------------------------------
# the frame: OpenSim's bones placed on footfe's

def frame_fit(d):
    """Least squares on the 17 bone centroids (OpenSim after the axis change -> footfe), the
    residual of each bone, and the offset that carries a point of that bone onto footfe's bone."""
    names = list(OS_BONES)
    cos_ = {b: surface_centroid(d["os_mesh"][b]) for b in names}
    cff = {b: surface_centroid(d["ff_mesh"][b]) for b in names}
    r, t, s = rigid_fit([cos_[b] for b in names], [cff[b] for b in names])
    offset = {b: sub(cff[b], add(matvec(r, cos_[b]), t)) for b in names}
    rms = math.sqrt(sum(dot(o, o) for o in offset.values()) / len(names))
    return {"R": r, "t": t, "scale": s, "offset": offset, "rms": rms, "c_os": cos_, "c_ff": cff}


def place(fit, bone, p_osim):
    """An OpenSim point (calcaneus frame, mm) in footfe's frame, carried with `bone`."""
    return add(add(matvec(fit["R"], osim_to_footfe_axes(p_osim)), fit["t"]), fit["offset"][bone])


def subtalar_angle(d):
    """The IK subtalar angle: constant over the stance in this walk (checked), baked into the
    shank's zero posture."""
    vals = [number(r, "subtalar_angle_r", "angles") for r in d["angles"]]
    if max(vals) - min(vals) > 0.01:
        raise InputError("gait angles: the subtalar angle varies over stance (%.2f..%.2f deg); "
                         "footfe-tendons-1 holds one shank posture" % (min(vals), max(vals)))
    return vals[0]


def ankle_frame(d, fit):
    """The ankle in footfe's frame: centre, axis (+ = dorsiflexion of the shank against the foot),
    the subtalar turn applied to every shank point, and the tibial axis at ankle angle 0."""
    a_os, c_os = joint(d, "ankle_r")
    s_os, cs_os = joint(d, "subtalar_r")
    if norm(sub(c_os, cs_os)) > 1e-6:
        raise InputError("joint_axes.csv: ankle and subtalar centres differ; the shank turn assumes one centre")
    centre = place(fit, "talus", c_os)
    st_axis = unit(matvec(fit["R"], osim_to_footfe_axes(s_os)))
    st_deg = subtalar_angle(d)
    # gait2392 turns the child by +q about the axis: the foot against the talus (subtalar), the
    # talus against the tibia (ankle). The shank against the foot is the inverse: -q.
    st_rot = axis_rotation(st_axis, -st_deg)
    axis = scale(-1.0, unit(matvec(st_rot, matvec(fit["R"], osim_to_footfe_axes(a_os)))))
    # gait2392's tibia frame is parallel to the calcaneus frame at zero angles (the tibia points of
    # muscle_paths.csv differ from their calcaneus-frame copies by a translation only); its knee
    # (the frame origin) and ankle centre lie on its +y axis, so +y is the tibial axis.
    tibial = unit(matvec(st_rot, matvec(fit["R"], osim_to_footfe_axes([0.0, 1.0, 0.0]))))
    return {"point": centre, "axis": axis, "tibial": tibial, "st_axis": st_axis, "st_deg": st_deg,
            "st_rot": st_rot, "a_os": a_os}


def shank_point(fit, ank, p_osim):
    return add(ank["point"], matvec(ank["st_rot"], sub(place(fit, "talus", p_osim), ank["point"])))


# ---------------------------------------------------------------------------------------------
# the tendon paths

def region_parts(d, name):
    parts = (d["foot"].get("regions") or {}).get(name)
    if not parts:
        raise InputError("foot.yaml: no region '%s'" % name)
    return parts


def region_centre(d, name):
    parts = region_parts(d, name)
    w = sum(p.get("weight", 1.0) for p in parts)
    return [sum(p.get("weight", 1.0) * p["at"][k] for p in parts) / w for k in range(3)]


def region_bones(d, name):
    """The bones of a region's parts, in order, each once."""
    out = []
    for p in region_parts(d, name):
        if p["bone"] not in out:
            out.append(p["bone"])
    return out


def muscle_rows(d, muscle):
    rows = sorted((r for r in d["paths"] if r["muscle"] == muscle), key=lambda r: int(r["point"]))
    if not rows:
        raise InputError("muscle_paths.csv: no muscle '%s'" % muscle)
    return rows


def os_segment_bones(os_body):
    """The footfe bones a point on an OpenSim body may lie on."""
    if os_body == "toes_r":
        return TOES
    if os_body == "calcn_r":
        return [b for b in OS_BONES if b not in TOES]
    raise InputError("muscle_paths.csv: unexpected foot body '%s'" % os_body)


def path_point(d, fit, ank, row, role, region):
    """One path point in footfe's frame with its body; role is 'insertion', 'wrap' or ''."""
    src = "muscle_paths.csv"
    p_os = [number(row, k, src) for k in ("x_calcn_mm", "y_calcn_mm", "z_calcn_mm")]
    pt = {"source": row["name"], "os_body": row["body"], "role": role}
    if row["body"] == "tibia_r":
        pt.update(point=shank_point(fit, ank, p_os), body="shank", host="talus")
        return pt
    allowed = os_segment_bones(row["body"])
    host = nearest_bone(d["os_mesh"], allowed, osim_to_footfe_axes(p_os))[1]
    p = place(fit, host, p_os)
    near_d, near_b = nearest_bone(d["ff_mesh"], allowed, p)
    # an insertion or wrap point lies on its region's bone: the one of them nearest to it
    body = nearest_bone(d["ff_mesh"], region_bones(d, region), p)[1] if role else near_b
    dist = surface_distance(d["ff_mesh"][body], p)
    pt.update(point=p, body=body, host=host, surface_mm=dist, nearest=near_b, nearest_mm=near_d)
    notes = []
    if body != near_b:
        notes.append("nearest bone %s (%.1f mm)" % (near_b, near_d))
    if dist > FAR_MM:
        notes.append("%.1f mm from the %s surface" % (dist, body))
    pt["flag"] = "; ".join(notes)
    return pt


def tendon(d, fit, ank, spec):
    name, muscle, shared_with, pulley = spec
    rows = [r for r in muscle_rows(d, muscle) if r["body"] != "femur_r"]
    first_foot = next(i for i, r in enumerate(rows) if r["body"] != "tibia_r")
    if first_foot == 0 or any(r["body"] == "tibia_r" for r in rows[first_foot:]):
        raise InputError("muscle_paths.csv: %s does not run shank -> foot" % muscle)
    wrap = first_foot if pulley else None
    for other in shared_with:
        last = muscle_rows(d, other)[-1]
        if (last["body"], last["x_calcn_mm"], last["y_calcn_mm"], last["z_calcn_mm"]) != \
                (rows[-1]["body"], rows[-1]["x_calcn_mm"], rows[-1]["y_calcn_mm"], rows[-1]["z_calcn_mm"]):
            raise InputError("muscle_paths.csv: %s does not insert where %s does" % (other, muscle))
    path = []
    for i, r in enumerate(rows):
        role = "insertion" if i == len(rows) - 1 else "wrap" if i == wrap else ""
        path.append(path_point(d, fit, ank, r, role, name if role == "insertion" else pulley))
    t = {"name": name, "muscle": muscle, "also": shared_with, "path": path, "first_foot": first_foot,
         "pulley": {"region": pulley, "index": wrap} if pulley else None}
    t["insertion_to_region_mm"] = norm(sub(path[-1]["point"], region_centre(d, name)))
    if pulley:
        t["wrap_to_region_mm"] = norm(sub(path[wrap]["point"], region_centre(d, pulley)))
    return t


# ---------------------------------------------------------------------------------------------
# the six subphases

def interpolate(rows, x_key, x, y_key, src):
    """Linear interpolation of y at x in rows sorted by x; held at the first/last sample outside."""
    xs = [number(r, x_key, src) for r in rows]
    ys = [number(r, y_key, src) for r in rows]
    if x <= xs[0]:
        return ys[0]
    for i in range(1, len(xs)):
        if x <= xs[i]:
            f = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + f * (ys[i] - ys[i - 1])
    return ys[-1]


def subphases(d):
    """Table 1's subphases at the middle of their time ranges, as shares of a stance that ends at
    the toe-off time (docs/loads.md: Table 1's ranges scale with it), and the IK angles there."""
    t1 = "stance_kinematics.csv"
    rows = d["table1"]
    mid = lambda r, a, b: 0.5 * (number(r, a, t1) + number(r, b, t1))
    toe_off = next((r for r in rows if r["subphase"] == "toe_off"), None)
    if toe_off is None:
        raise InputError("%s: no toe_off row" % t1)
    stance = mid(toe_off, "timing_s_min", "timing_s_max")
    out = []
    for r in rows:
        t = mid(r, "timing_s_min", "timing_s_max")
        pct = 100.0 * t / stance
        incl = mid(r, "inclination_deg_min", "inclination_deg_max")
        sp = {"name": r["subphase"], "time_s": t, "stance_pct": pct, "inclination_deg": incl,
              "toes": r["toes"], "toe_turn_deg": incl if r["toes"] == "flat_on_ground" else 0.0,
              "pct_fast": 100.0 * number(r, "timing_s_min", t1) / number(toe_off, "timing_s_min", t1),
              "pct_slow": 100.0 * number(r, "timing_s_max", t1) / number(toe_off, "timing_s_max", t1)}
        for key, col in (("ankle_deg", "ankle_angle_r"), ("subtalar_deg", "subtalar_angle_r"),
                         ("mtp_deg", "mtp_angle_r"), ("gait_time_s", "time_s")):
            sp[key] = interpolate(d["angles"], "stance_pct", pct, col, "angles")
        out.append(sp)
    return out, stance


def grf_at(d, pct):
    """The subject's ground reaction at pct of stance in footfe's axes (ground frame), scaled to
    seed 001's body weight; the subject's weight is read from the file's own N/BW columns."""
    src = "grf"
    rows = d["grf"]
    peak = max(rows, key=lambda r: number(r, "fy_vertical_N", src))
    bw = number(peak, "fy_vertical_N", src) / number(peak, "fy_bw", src)
    f = [interpolate(rows, "stance_pct", pct, k, src) for k in ("fx_ap_N", "fy_vertical_N", "fz_ml_N")]
    # file: x forward, y up, z to the right (lateral for the right foot)
    return scale(BODY_WEIGHT / bw, [f[0], -f[2], f[1]]), bw


def load(d, abbrev, sp_name):
    row = d["table2"].get(abbrev)
    if row is None:
        raise InputError("stance_loads.csv: no load '%s'" % abbrev)
    v = (row.get(sp_name) or "").strip()
    return float(v) if v else 0.0


# ---------------------------------------------------------------------------------------------
# lines of action, from the numbers as written (so that a reader of the file gets the same)

def r2(v): return [round(x, 2) for x in v]
def r4(v): return [round(x, 4) for x in v]


def rounded_model(d, ank, tendons, sps):
    mtp = {m["toe"]: (m["point"], unit(m["axis"]))
           for m in (d["foot"].get("positioning") or {}).get("mtp") or []}
    for b in TOES:
        if b not in mtp:
            raise InputError("foot.yaml: positioning.mtp has no axis for %s" % b)
    return {"ankle_point": r2(ank["point"]), "ankle_axis": unit(r4(ank["axis"])),
            "tibial": unit(r4(ank["tibial"])), "mtp": mtp,
            "paths": {t["name"]: [(r2(p["point"]), p["body"]) for p in t["path"]] for t in tendons},
            "angles": {s["name"]: (round(s["ankle_deg"], 2), round(s["toe_turn_deg"], 2)) for s in sps}}


def posed(m, name, sp_name):
    """The path of tendon `name` in subphase sp_name: shank points turned about the ankle axis by
    the ankle angle, toe points about their MTP axis by the toes' turn."""
    ankle, toes = m["angles"][sp_name]
    out = []
    for p, body in m["paths"][name]:
        if body == "shank":
            p = turn_about(m["ankle_point"], m["ankle_axis"], ankle, p)
        elif body in m["mtp"] and toes != 0.0:
            p = turn_about(m["mtp"][body][0], m["mtp"][body][1], toes, p)
        out.append(p)
    return out


def lines_of_action(m, t, sp_name):
    """Unit vectors: the last segment at the insertion (towards the previous point), the leg-side
    segment (first foot point towards the last shank point), and at the wrap point the resultant
    u_in + u_out that a unit tendon tension presses onto the pulley."""
    p = posed(m, t["name"], sp_name)
    j = t["first_foot"]
    out = {"insertion": unit(sub(p[-2], p[-1])), "leg": unit(sub(p[j - 1], p[j]))}
    if t["pulley"]:
        k = t["pulley"]["index"]
        out["wrap"] = add(unit(sub(p[k - 1], p[k])), unit(sub(p[k + 1], p[k])))
    return out


def tibial_at(m, sp_name):
    return matvec(axis_rotation(m["ankle_axis"], m["angles"][sp_name][0]), m["tibial"])


def to_ground(v, incl_deg):
    """A foot-frame vector in the ground frame: Table 1's inclination (+ = toes up) is a turn by
    -incl about the medial axis (footfe's --incline convention, docs/pipeline.md)."""
    return matvec(axis_rotation([0.0, 1.0, 0.0], -incl_deg), v)


def free_body(d, m, tendons, sp):
    """Forces applied to the foot in one subphase (foot frame), in the two readings of Table 2."""
    n = sp["name"]
    res = {"muscles": [], "pulleys": []}
    seed, wrap_all = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    for t in tendons:
        f = load(d, t["name"], n)
        la = lines_of_action(m, t, n)
        res["muscles"].append((t, f, la))
        seed = add(seed, scale(f, la["insertion"]))
        wrap_all = add(wrap_all, scale(f, la["leg"]))
    for region, abbrev in PULLEY_LOAD.items():
        members = [(t, f, la) for t, f, la in res["muscles"] if t["pulley"] and t["pulley"]["region"] == region]
        through = [0.0, 0.0, 0.0]
        for t, f, la in members:
            through = add(through, scale(f, la["wrap"]))
        weighted = norm(through) > 0
        if not weighted:  # no tendon force listed: the unit-tension resultants give the direction
            for t, f, la in members:
                through = add(through, la["wrap"])
        r = load(d, abbrev, n)
        res["pulleys"].append({"region": region, "abbrev": abbrev, "members": members, "through": through,
                               "weighted": weighted, "table2": r, "force": scale(r, unit(through))})
        seed = add(seed, scale(r, unit(through)))
    ajl = load(d, "AJL", n)
    ajl_v = scale(-ajl, tibial_at(m, n))
    res.update(ajl=ajl, ajl_v=ajl_v, seed=add(seed, ajl_v), wrap=add(wrap_all, ajl_v))
    grf, bw = grf_at(d, sp["stance_pct"])
    res.update(grf=grf, subject_bw=bw)
    return res


# ---------------------------------------------------------------------------------------------
# output

def q(s):
    """A YAML double-quoted scalar (JSON's escapes are YAML's)."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def vec(v, nd):
    return "[" + ", ".join("%.*f" % (nd, x + 0.0) for x in v) + "]"


def fnum(x, nd):
    return "%.*f" % (nd, round(x, nd) + 0.0)


def write_header(out, d, fit, ank):
    w = out.append
    w("# footfe tendon data: the lines of action of seed 001's muscle loads (Table 2) at the foot.")
    w("# Generated by tools/derive_tendons.py from the OpenSim gait2392 right leg -- do not edit;")
    w("# re-run the tool (docs/loads.md says how and why; tests/test_foot_tendons*.c check this file).")
    w("format: %s" % FORMAT)
    w("units: {length: mm, angle: deg}")
    w("source: %s" % q(
        "OpenSim models repository, gait2392 (gait2392_thelen2003muscle.osim) right leg, as extracted in "
        "../shared/anatomy/opensim_gait2392_right/{muscle_paths.csv,joint_axes.csv,*_rv(s).obj}; subject01 walk1 "
        "inverse kinematics and ground reaction in ../shared/gait/; seed 001 Tables 1-2 in ../shared/spec/; "
        "footfe's meshes/*.obj and meshes/foot.yaml. Derived by tools/derive_tendons.py (method: docs/loads.md)."))
    w("frame: %s" % q("footfe's foot frame (foot.yaml): right foot, midstance, x heel->toes, y medial, z up, "
                      "ground z = 0; every point and vector below is in it, before the foot's own inclination"))
    w("frame_fit:")
    w("  rotation: [%s]" % ", ".join(vec(row, 6) for row in fit["R"]))
    w("  translation: %s" % vec(fit["t"], 3))
    w("  rms_mm: %s" % fnum(fit["rms"], 2))
    w("  scale_fitted: %s   # least-squares scale if one were allowed; not applied" % fnum(fit["scale"], 4))
    w("  note: %s" % q(
        "x_footfe = R * A * x_OpenSim + t (+ the bone's residual offset for a path point, see path notes), A the "
        "axis change (x, y, z) -> (x, -z, y); R, t: least squares (Horn's quaternion method) on the area-weighted "
        "surface centroids of the 17 bones (gait2392 phalanges unified per toe), no scale"))
    w("  residuals_mm:   # footfe centroid - fitted OpenSim centroid; path points on a bone are moved by its offset")
    for b in OS_BONES:
        o = fit["offset"][b]
        w("    - {bone: %s, offset: %s, mm: %s}" % (b, vec(o, 2), fnum(norm(o), 2)))
    a_os, c_os = joint(d, "ankle_r")
    w("ankle: {point: %s, axis: %s}   # + angle = dorsiflexion: shank points turn by +angle about axis "
      "(right-hand rule) through point" % (vec(ank["point"], 2), vec(ank["axis"], 4)))
    w("ankle_source: %s" % q(
        "joint_axes.csv ankle_r: centre (%.2f, %.2f, %.2f) mm carried with the talus, axis (%.4f, %.4f, %.4f) "
        "(talus frame), turned with the shank by the subtalar posture, sign reversed so that + turns the shank "
        "forward over the foot (gait2392 turns the foot by +q against the tibia)"
        % (c_os[0], c_os[1], c_os[2], a_os[0], a_os[1], a_os[2])))
    w("tibial_axis: %s   # unit, ankle -> knee, at ankle angle 0" % vec(ank["tibial"], 4))
    w("tibial_axis_source: %s" % q(
        "gait2392 tibia frame +y (its knee origin and its ankle centre lie on it; the frame is parallel to the "
        "calcaneus frame at zero angles), through the frame fit and the subtalar posture"))
    w("shank_posture: {subtalar_deg: %s, subtalar_axis: %s, note: %s}" % (
        fnum(ank["st_deg"], 2), vec(ank["st_axis"], 4),
        q("the IK subtalar angle (constant over the stance in this walk) is applied once to every shank point, "
          "the ankle axis and the tibial axis: they are turned by -subtalar_deg about subtalar_axis through the "
          "ankle point (the shank against the foot); 'ankle angle 0' below means this posture")))


def table2(d, sp_name):
    """Table 2's non-empty loads of a subphase, in its order."""
    return ", ".join("%s: %.0f" % (k, load(d, k, sp_name)) for k in d["table2"] if load(d, k, sp_name))


def write_subphases(out, d, sps, stance):
    w = out.append
    w("subphases:   # Table 1 mid-range time, as a share of a %.3f s stance (Table 1's toe-off time); IK angles "
      "there" % stance)
    for s in sps:
        w("  - {name: %s, stance_pct: %s, time_s: %s, ankle_deg: %s, subtalar_deg: %s, mtp_deg: %s, "
          "inclination_deg: %s, toe_turn_deg: %s, gait_time_s: %s, table2_N: {%s}, source: %s}" % (
              s["name"], fnum(s["stance_pct"], 2), fnum(s["time_s"], 3), fnum(s["ankle_deg"], 2),
              fnum(s["subtalar_deg"], 2), fnum(s["mtp_deg"], 2), fnum(s["inclination_deg"], 2),
              fnum(s["toe_turn_deg"], 2), fnum(s["gait_time_s"], 4), table2(d, s["name"]),
              q("stance_kinematics.csv (time, inclination, toes); stance_loads.csv (table2_N, empty cells left "
                "out); opensim_subject01_walk1_angles_right.csv interpolated at stance_pct (held at the nearest sample outside 1.90-98.95 %); toe_turn_deg: "
                "toes turned about foot.yaml's MTP axes when Table 1 has them flat on the ground")))


def write_tendon(out, t, m, sps):
    w = out.append
    w("  - name: %s" % t["name"])
    w("    muscle: %s" % t["muscle"])
    if t["also"]:
        w("    also: [%s]   # same insertion (the Achilles tendon); the line of action is %s's" % (
            ", ".join(t["also"]), t["muscle"]))
    w("    insertion: %s" % t["name"])
    w("    source: %s" % q(
        "muscle_paths.csv %s points %s (x,y,z_calcn_mm, femur points left out), each through frame_fit and the "
        "residual offset of the bone it is carried_with (the talus for shank points, which also take "
        "shank_posture); insertion and wrap bodies from foot.yaml's regions" % (
            t["muscle"], ", ".join(p["source"].split("-")[-1] for p in t["path"]))))
    w("    insertion_to_region_mm: %s   # last path point to the weighted centre of foot.yaml's region" %
      fnum(t["insertion_to_region_mm"], 2))
    w("    path:")
    for (p, body), src in zip(m["paths"][t["name"]], t["path"]):
        extra = ""
        if body != "shank":
            extra = ", surface_mm: %s, carried_with: %s" % (fnum(src["surface_mm"], 2), src["host"])
        if src.get("flag"):
            extra += ", note: %s" % q(src["flag"])
        w("      - {point: %s, body: %s, source: %s%s}" % (vec(p, 2), body, src["source"], extra))
    if t["pulley"]:
        w("    pulley: {region: %s, index: %d, wrap_to_region_mm: %s}" % (
            t["pulley"]["region"], t["pulley"]["index"], fnum(t["wrap_to_region_mm"], 2)))
    else:
        w("    pulley: null")
    w("    direction_at_subphase:   # informative: unit vectors computed from the numbers above")
    for s in sps:
        la = lines_of_action(m, t, s["name"])
        line = "      - {subphase: %s, insertion: %s, leg_side: %s" % (
            s["name"], vec(la["insertion"], 4), vec(la["leg"], 4))
        if t["pulley"]:
            line += ", wrap_per_unit_tension: %s" % vec(la["wrap"], 4)
        w(line + "}")


def tendon_file(d, fit, ank, tendons, sps, stance, m):
    out = []
    write_header(out, d, fit, ank)
    write_subphases(out, d, sps, stance)
    out.append("tendons:   # path: origin side first, insertion last; pulley index: 0-based into path")
    for t in tendons:
        write_tendon(out, t, m, sps)
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------------------------
# the tables of docs/loads.md

DOC_BEGIN = "<!-- derive_tendons: begin -->"
DOC_END = "<!-- derive_tendons: end -->"


def v3(v, nd=3):
    return "(" + ", ".join("%.*f" % (nd, x + 0.0) for x in v) + ")"


def elev(v):
    return "%.0f" % math.degrees(math.asin(max(-1.0, min(1.0, unit(v)[2]))))


def doc_subphase(d, m, tendons, s, fb):
    out = []
    w = out.append
    w("#### %s: %.1f %% of stance, ankle %+.2f deg, inclination %+.1f deg, toes %s%s" % (
        s["name"], s["stance_pct"], s["ankle_deg"], s["inclination_deg"], s["toes"].replace("_", " "),
        " (turned %+.1f deg)" % s["toe_turn_deg"] if s["toe_turn_deg"] else ""))
    w("")
    w("| load | Table 2 [N] | last segment at the insertion (x, y, z) | elev. [deg] | leg-side segment (x, y, z) |"
      " elev. [deg] |")
    w("| --- | ---: | --- | ---: | --- | ---: |")
    for t, f, la in fb["muscles"]:
        w("| %s | %s | %s | %s | %s | %s |" % (t["name"], "%.0f" % f if f else "-", v3(la["insertion"]),
                                             elev(la["insertion"]), v3(la["leg"]), elev(la["leg"])))
    w("| AJL | %.0f | %s down the tibial axis | %s | | |" % (fb["ajl"], v3(unit(fb["ajl_v"])) if fb["ajl"] else "-",
                                                          elev(fb["ajl_v"]) if fb["ajl"] else ""))
    w("")
    w("| pulley | tendons through it [N] | per unit tension: u_in + u_out at the wrap point | "
      "sum T (u_in + u_out) [N] | magnitude [N] | Table 2 [N] |")
    w("| --- | --- | --- | --- | ---: | ---: |")
    for pl in fb["pulleys"]:
        names = ", ".join("%s %s" % (t["name"], "%.0f" % f if f else "-") for t, f, la in pl["members"])
        per = "; ".join("%s %s %.2f" % (t["name"], v3(la["wrap"], 2), norm(la["wrap"])) for t, f, la in pl["members"])
        if pl["weighted"]:
            tot, mag = v3(pl["through"], 0), "%.0f" % norm(pl["through"])
        else:  # Table 2 lists a reaction but none of its tendons: it acts along their unit-tension sum
            tot, mag = "none; direction %s" % v3(unit(pl["through"]), 3), "-"
        w("| %s | %s | %s | %s | %s | %s |" % (pl["region"], names, per, tot, mag,
                                             "%.0f" % pl["table2"] if pl["table2"] else "-"))
    w("")
    return out


def doc_sums(sps, fbs):
    out = []
    w = out.append
    w("| subphase | reading | sum of applied forces, foot frame [N] | in the ground frame [N] | "
      "ground reaction needed, vertical [N] | typical ground reaction at 600 N (x, y, z) [N] | verdict |")
    w("| --- | --- | --- | --- | ---: | --- | --- |")
    for s, fb in zip(sps, fbs):
        for label, key in (("seed: insertion + Table 2 pulleys", "seed"), ("full wrap: leg-side segments", "wrap")):
            g = to_ground(fb[key], s["inclination_deg"])
            need = -g[2]
            verdict = ("lifts the foot: the ground would have to pull %.0f N" % -need if need < 0 else
                       "%.2f BW" % (need / BODY_WEIGHT))
            w("| %s | %s | %s | %s | %.0f | %s | %s |" % (s["name"], label, v3(fb[key], 0), v3(g, 0), need,
                                                        v3(fb["grf"], 0), verdict))
    return out


def doc_fit(fit, ank):
    out = []
    w = out.append
    w("### The frame fit")
    w("")
    w("Rotation %.2f deg in all, least-squares scale %.4f (not applied), rms %.2f mm over the 17 centroids; "
      "tibial axis at ankle angle 0 %s (%.1f deg forward, %.1f deg lateral lean), ankle axis %s." % (
          math.degrees(math.acos(max(-1.0, min(1.0, (fit["R"][0][0] + fit["R"][1][1] + fit["R"][2][2] - 1) / 2)))),
          fit["scale"], fit["rms"], v3(ank["tibial"], 4), math.degrees(math.atan2(ank["tibial"][0], ank["tibial"][2])),
          math.degrees(math.atan2(-ank["tibial"][1], ank["tibial"][2])), v3(ank["axis"], 4)))
    w("")
    w("| bone | footfe centroid [mm] | fitted OpenSim centroid [mm] | residual (footfe - OpenSim) [mm] | length [mm] |")
    w("| --- | --- | --- | --- | ---: |")
    for b in OS_BONES:
        c = add(matvec(fit["R"], fit["c_os"][b]), fit["t"])
        w("| %s | %s | %s | %s | %.1f |" % (b, v3(fit["c_ff"][b], 1), v3(c, 1), v3(fit["offset"][b], 1),
                                           norm(fit["offset"][b])))
    w("")
    return out


def doc_points(d, tendons):
    out = []
    w = out.append
    w("### The path points on footfe's bones")
    w("")
    w("| tendon | point | role | body | carried with | to the body's surface [mm] | to the region's centre [mm] | note |")
    w("| --- | --- | --- | --- | --- | ---: | ---: | --- |")
    for t in tendons:
        for p in t["path"]:
            if p["body"] == "shank":
                continue
            reg = ""
            if p["role"] == "insertion":
                reg = "%.1f" % t["insertion_to_region_mm"]
            elif p["role"] == "wrap":
                reg = "%.1f" % t["wrap_to_region_mm"]
            w("| %s | %s | %s | %s | %s | %.1f | %s | %s |" % (t["name"], p["source"], p["role"] or "via", p["body"],
                                                        p["host"], p["surface_mm"], reg, p.get("flag", "")))
    w("")
    return out


def doc_tables(d, fit, ank, tendons, sps, stance, m):
    fbs = [free_body(d, m, tendons, s) for s in sps]
    w = [DOC_BEGIN, "<!-- generated by tools/derive_tendons.py --doc docs/loads.md; do not edit by hand -->", ""]
    w += doc_fit(fit, ank)
    w += doc_points(d, tendons)
    w.append("### The subphases")
    w.append("")
    w.append("| subphase | Table 1 time [s] | stance [%%] of %.3f s | at 0.40 s / 0.75 s stance [%%] | ankle [deg] | "
             "subtalar [deg] | mtp [deg] | inclination [deg] | toes turned [deg] |" % stance)
    w.append("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for s in sps:
        w.append("| %s | %.3f | %.1f | %.1f / %.1f | %+.2f | %.2f | %.2f | %+.1f | %+.1f |" % (
            s["name"], s["time_s"], s["stance_pct"], s["pct_fast"], s["pct_slow"], s["ankle_deg"], s["subtalar_deg"],
            s["mtp_deg"], s["inclination_deg"], s["toe_turn_deg"]))
    w.append("")
    w.append("### Lines of action per subphase")
    w.append("")
    w.append("Unit vectors in the foot frame (x heel->toes, y medial, z up) before the foot's own inclination; "
             "elev. = angle above the foot's horizontal plane. Table 2's empty cells are '-'.")
    w.append("")
    for s, fb in zip(sps, fbs):
        w += doc_subphase(d, m, tendons, s, fb)
    w.append("### Free-body sums")
    w.append("")
    w.append("The ground frame turns the foot frame by Table 1's inclination; the ground reaction needed is "
             "minus the sum (quasi-static, inertia in the loads); the typical ground reaction is subject01's at the "
             "same share of stance scaled to 600 N (%.0f N body weight in the file)." % fbs[0]["subject_bw"])
    w.append("")
    w += doc_sums(sps, fbs)
    w += ["", DOC_END]
    return "\n".join(w) + "\n"


def update_doc(path, block):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise InputError("%s: cannot read (%s)" % (path, e.strerror))
    a, b = text.find(DOC_BEGIN), text.find(DOC_END)
    if a < 0 or b < a:
        raise InputError("%s: no '%s' ... '%s' section" % (path, DOC_BEGIN, DOC_END))
    write_atomic(path, text[:a] + block + text[b + len(DOC_END) + 1:])


def derive(shared, meshes_dir):
    d = read_inputs(shared, meshes_dir)
    fit = frame_fit(d)
    ank = ankle_frame(d, fit)
    tendons = [tendon(d, fit, ank, spec) for spec in MUSCLES]
    sps, stance = subphases(d)
    m = rounded_model(d, ank, tendons, sps)
    return d, fit, ank, tendons, sps, stance, m


def default_shared(repo):
    """../shared beside the repository, or two levels up for a git worktree under wt/."""
    for rel in ("../shared", "../../shared"):
        d = os.path.normpath(os.path.join(repo, rel))
        if os.path.isdir(os.path.join(d, OS_DIR)):
            return d
    return os.path.normpath(os.path.join(repo, "../shared"))


def main(argv):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--shared", default=default_shared(here))
    ap.add_argument("--meshes", default=os.path.join(here, "meshes"))
    ap.add_argument("-o", dest="out", default=None)
    ap.add_argument("--doc", default=None)
    a = ap.parse_args(argv)
    try:
        d, fit, ank, tendons, sps, stance, m = derive(a.shared, a.meshes)
        text = tendon_file(d, fit, ank, tendons, sps, stance, m)
        out = a.out or os.path.join(a.meshes, "tendons.yaml")
        write_atomic(out, text)
        if a.doc:
            update_doc(a.doc, doc_tables(d, fit, ank, tendons, sps, stance, m))
    except InputError as e:
        print("derive_tendons: %s" % e, file=sys.stderr)
        return 1
    return 0


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
