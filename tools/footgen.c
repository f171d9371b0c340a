/* footgen: writes footfe's default foot geometry — 17 closed triangle surfaces of an adult male
 * RIGHT foot in midstance (meshes/<bone>.obj) and the model file that references them
 * (meshes/foot.yaml, with ligament, muscle-insertion, plantar and positioning data computed from
 * the same surfaces so that the two never disagree).
 *
 * Usage: footgen OUTDIR
 *
 * Method. Each bone is a smooth implicit solid f(x) < 0 built from ellipsoids, tapered capsules
 * and rounded (optionally wedge-shaped) boxes joined by the polynomial smooth minimum
 * (Quilez, "smooth minimum", 2013) and carved by smooth subtractions. The fields are scaled to
 * approximate signed distances in mm. Joint spaces come from a pairwise partition: bone i keeps
 * only the points where f_i - f_j < -g for every other bone j, so wherever two raw solids touch or
 * overlap their surfaces end up about g apart (|grad(f_i - f_j)| ~ 2 across a joint, so the band
 * |f_i - f_j| < g is ~g wide) and the articular surfaces are congruent (convex head against a
 * concave socket). Each field is sampled on a regular grid, contoured by marching tetrahedra on
 * the Kuhn (Freudenthal) six-tetrahedron split of every cube (no ambiguous cases, so the surface
 * is a closed 2-manifold), vertices are welded by grid edge, and the surface is coarsened by
 * edge collapses (link condition, normal and quality checks, new vertex projected back onto
 * f = 0) and improved by edge flips, to a few thousand triangles per bone.
 *
 * Dimensions follow standard adult anatomy, with lengths and placements taken from the OpenSim
 * gait2392 right-foot bones (see docs/foot_model.md for the comparison); this program reads no
 * data file. Output is reproducible byte for byte (fixed formats, deterministic order).
 *
 * Axes: x heel -> toes, y medial, z up, ground z = 0 in midstance; mm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NBONE 17
#define MAXPRIM 24

/* ---------------------------------------------------------------- small vector helpers */
typedef struct { double x, y, z; } vec3;
static vec3 v3(double x, double y, double z) { vec3 r = {x, y, z}; return r; }
static vec3 vadd(vec3 a, vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static vec3 vsub(vec3 a, vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static vec3 vscl(vec3 a, double s) { return v3(a.x * s, a.y * s, a.z * s); }
static double vdot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static vec3 vcross(vec3 a, vec3 b) { return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }
static double vlen(vec3 a) { return sqrt(vdot(a, a)); }
static vec3 vnorm(vec3 a) { double l = vlen(a); return l > 0 ? vscl(a, 1.0 / l) : a; }
static vec3 vlerp(vec3 a, vec3 b, double t) { return vadd(a, vscl(vsub(b, a), t)); }
static double clampd(double x, double a, double b) { return x < a ? a : (x > b ? b : x); }
static double deg(double d) { return d * M_PI / 180.0; }

/* ---------------------------------------------------------------- primitives */
typedef enum { P_ELL, P_CAP, P_BOX } prim_kind;
typedef enum { OP_UNION, OP_SUB } prim_op;

typedef struct {
  prim_kind kind;
  prim_op op;
  double k;     /* smooth-blend radius of the operation (mm); 0 = sharp */
  vec3 c;       /* centre (ellipsoid, box) */
  vec3 e[3];    /* local axes (orthonormal), columns of the rotation */
  vec3 r;       /* radii (ellipsoid) or half sizes (box) */
  double round; /* box corner rounding (mm) */
  double taper; /* box: half-width along e[1] scales by (1 + taper * local z / r.z) — a wedge */
  double taper_x; /* box: half-length along e[0] scales by (1 + taper_x * local y / r.y) */
  vec3 a, b;    /* capsule end points */
  double ra, rb;/* capsule radii at a and b */
} prim;

typedef struct {
  const char *name;
  int nprim;
  prim p[MAXPRIM];
  double h;       /* contouring grid step (mm) */
  double edge;    /* target edge length after coarsening (mm) */
  vec3 lo, hi;    /* bounding box of the raw solid (padded) */
} bone;

/* Rotation whose first axis points along yaw (about z, towards medial) and pitch (nose up),
 * then rolled about that axis: columns e[0..2]. */
static void frame_ypr(vec3 e[3], double yaw, double pitch, double roll)
{
  double cy = cos(deg(yaw)), sy = sin(deg(yaw)), cp = cos(deg(pitch)), sp = sin(deg(pitch));
  double cr = cos(deg(roll)), sr = sin(deg(roll));
  vec3 ex = v3(cp * cy, cp * sy, sp);
  vec3 ey0 = v3(-sy, cy, 0.0);
  vec3 ez0 = vcross(ex, ey0);
  e[0] = ex;
  e[1] = vadd(vscl(ey0, cr), vscl(ez0, sr));
  e[2] = vadd(vscl(ez0, cr), vscl(ey0, -sr));
}

/* Frame whose first axis is along dir and whose second axis is horizontal (medial side). */
static void frame_dir(vec3 e[3], vec3 dir)
{
  e[0] = vnorm(dir);
  e[1] = vnorm(vcross(v3(0, 0, 1), e[0]));
  e[2] = vcross(e[0], e[1]);
}

static prim *add_prim(bone *b, prim_kind kind, prim_op op, double k)
{
  if (b->nprim >= MAXPRIM) {
    fprintf(stderr, "footgen: too many primitives in %s\n", b->name);
    exit(2);
  }
  prim *p = &b->p[b->nprim++];
  memset(p, 0, sizeof(*p));
  p->kind = kind;
  p->op = op;
  p->k = k;
  frame_ypr(p->e, 0, 0, 0);
  return p;
}

static prim *ell(bone *b, prim_op op, double k, vec3 c, vec3 r, double yaw, double pitch, double roll)
{
  prim *p = add_prim(b, P_ELL, op, k);
  p->c = c;
  p->r = r;
  frame_ypr(p->e, yaw, pitch, roll);
  return p;
}

static prim *ell_dir(bone *b, prim_op op, double k, vec3 c, vec3 r, vec3 dir)
{
  prim *p = add_prim(b, P_ELL, op, k);
  p->c = c;
  p->r = r;
  frame_dir(p->e, dir);
  return p;
}

static prim *cap(bone *b, prim_op op, double k, vec3 a, double ra, vec3 bb, double rb)
{
  prim *p = add_prim(b, P_CAP, op, k);
  p->a = a;
  p->b = bb;
  p->ra = ra;
  p->rb = rb;
  return p;
}

static prim *box(bone *b, prim_op op, double k, vec3 c, vec3 half, double round, double taper,
                 double yaw, double pitch, double roll)
{
  prim *p = add_prim(b, P_BOX, op, k);
  p->c = c;
  p->r = half;
  p->round = round;
  p->taper = taper;
  frame_ypr(p->e, yaw, pitch, roll);
  return p;
}

/* Approximate signed distance of an ellipsoid: k0 (k0 - 1) / k1 with k0 = |p/r|, k1 = |p/r^2|
 * (Quilez, "ellipsoid SDF"); exact on the surface to first order. */
static double sd_ell(const prim *p, vec3 x)
{
  vec3 d = vsub(x, p->c);
  vec3 q = v3(vdot(d, p->e[0]), vdot(d, p->e[1]), vdot(d, p->e[2]));
  vec3 q1 = v3(q.x / p->r.x, q.y / p->r.y, q.z / p->r.z);
  vec3 q2 = v3(q1.x / p->r.x, q1.y / p->r.y, q1.z / p->r.z);
  double k0 = vlen(q1), k1 = vlen(q2);
  if (k1 < 1e-12) return -fmin(p->r.x, fmin(p->r.y, p->r.z));
  return k0 * (k0 - 1.0) / k1;
}

/* Tapered capsule: distance to the segment minus the linearly interpolated radius. */
static double sd_cap(const prim *p, vec3 x)
{
  vec3 ba = vsub(p->b, p->a), pa = vsub(x, p->a);
  double t = clampd(vdot(pa, ba) / vdot(ba, ba), 0.0, 1.0);
  return vlen(vsub(pa, vscl(ba, t))) - (p->ra + t * (p->rb - p->ra));
}

/* Rounded box (exact SDF of a box with rounded edges), with an optional wedge taper of its
 * second half-size along its third axis. */
static double sd_box(const prim *p, vec3 x)
{
  vec3 d = vsub(x, p->c);
  vec3 q = v3(vdot(d, p->e[0]), vdot(d, p->e[1]), vdot(d, p->e[2]));
  double wy = p->r.y * (1.0 + p->taper * clampd(q.z / p->r.z, -1.0, 1.0));
  double wx = p->r.x * (1.0 + p->taper_x * clampd(q.y / p->r.y, -1.0, 1.0));
  vec3 h = v3(wx - p->round, wy - p->round, p->r.z - p->round);
  vec3 a = v3(fabs(q.x) - h.x, fabs(q.y) - h.y, fabs(q.z) - h.z);
  vec3 o = v3(fmax(a.x, 0), fmax(a.y, 0), fmax(a.z, 0));
  return vlen(o) + fmin(fmax(a.x, fmax(a.y, a.z)), 0.0) - p->round;
}

static double sd_prim(const prim *p, vec3 x)
{
  switch (p->kind) {
  case P_ELL: return sd_ell(p, x);
  case P_CAP: return sd_cap(p, x);
  default: return sd_box(p, x);
  }
}

/* Polynomial smooth minimum / maximum with blend radius k. */
static double smin(double a, double b, double k)
{
  if (k <= 0) return fmin(a, b);
  double h = clampd(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}
static double smax(double a, double b, double k) { return -smin(-a, -b, k); }

static double raw_field(const bone *b, vec3 x)
{
  double d = sd_prim(&b->p[0], x);
  for (int i = 1; i < b->nprim; i++) {
    double e = sd_prim(&b->p[i], x);
    d = b->p[i].op == OP_UNION ? smin(d, e, b->p[i].k) : smax(d, -e, b->p[i].k);
  }
  return d;
}

/* ---------------------------------------------------------------- the foot */
enum {
  CALCANEUS, TALUS, NAVICULAR, CUBOID, CUN_MED, CUN_INT, CUN_LAT,
  MT1, MT2, MT3, MT4, MT5, TOE1, TOE2, TOE3, TOE4, TOE5
};
static const char *bone_names[NBONE] = {
  "calcaneus", "talus", "navicular", "cuboid", "cuneiform_medial", "cuneiform_intermediate",
  "cuneiform_lateral", "metatarsal_1", "metatarsal_2", "metatarsal_3", "metatarsal_4",
  "metatarsal_5", "toe_1", "toe_2", "toe_3", "toe_4", "toe_5"};

/* Joint space (mm) left between two bones wherever their raw solids touch or overlap. */
#define JOINT_GAP 2.2

/* Articulations (cartilage layers); every other pair is merely kept apart by the same gap. */
static const int artic[][2] = {
  {TALUS, CALCANEUS}, {TALUS, NAVICULAR}, {CALCANEUS, CUBOID},
  {NAVICULAR, CUN_MED}, {NAVICULAR, CUN_INT}, {NAVICULAR, CUN_LAT},
  {CUN_MED, CUN_INT}, {CUN_INT, CUN_LAT}, {CUN_LAT, CUBOID},
  {CUN_MED, MT1}, {CUN_INT, MT2}, {CUN_LAT, MT3}, {CUBOID, MT4}, {CUBOID, MT5},
  {MT2, MT3}, {MT3, MT4}, {MT4, MT5},
  {MT1, TOE1}, {MT2, TOE2}, {MT3, TOE3}, {MT4, TOE4}, {MT5, TOE5}};
#define NARTIC ((int)(sizeof(artic) / sizeof(artic[0])))

/* Metatarsal design: proximal end point P of the base, head centre H, head radii (along the
 * shaft, medio-lateral, dorso-plantar), base half sizes, shaft radii. */
typedef struct {
  vec3 P, H;
  vec3 head_r;
  vec3 base_r;
  double shaft_r0, shaft_r1;
} mt_design;

static const mt_design mt_des[5] = {
  /* 1: short and stout, declination ~21 deg, large head on the sesamoid level */
  {{126.0, 24.0, 41.5}, {182.0, 24.0, 20.5}, {9.0, 10.0, 10.5}, {8.0, 8.5, 13.0}, 6.6, 6.0},
  /* 2: the longest, its base recessed between the medial and lateral cuneiforms */
  {{119.0, 9.0, 45.0}, {183.5, 5.0, 17.5}, {7.5, 6.0, 7.5}, {8.0, 7.0, 10.0}, 4.6, 4.2},
  /* 3 */
  {{117.0, -5.0, 41.0}, {175.5, -9.5, 17.0}, {7.0, 6.0, 7.0}, {7.5, 7.2, 9.5}, 4.4, 4.0},
  /* 4: articulates with the cuboid */
  {{102.0, -13.8, 36.0}, {161.0, -23.5, 16.5}, {6.8, 6.0, 6.5}, {7.5, 6.8, 8.5}, 4.3, 3.9},
  /* 5: lowest, with the styloid tuberosity at its lateral base */
  {{99.5, -28.5, 30.0}, {151.5, -37.5, 16.0}, {6.5, 6.0, 6.0}, {7.5, 7.0, 7.5}, 4.3, 4.0},
};

/* Toe design: chain of 4 points (proximal phalanx base, PIP/IP, DIP, tip centre) with radii. */
typedef struct {
  vec3 q[4];
  double r[4];
} toe_design;

static const toe_design toe_des[5] = {
  {{{192.5, 24.0, 19.5}, {220.5, 21.7, 14.5}, {239.5, 20.3, 12.5}, {250.0, 19.2, 12.0}}, {8.3, 7.0, 6.6, 5.6}},
  {{{192.5, 5.0, 17.0}, {219.9, 0.7, 15.4}, {233.4, -1.7, 11.2}, {241.8, -3.4, 9.1}}, {5.4, 4.6, 4.2, 3.7}},
  {{{185.0, -10.0, 16.5}, {210.2, -15.3, 14.9}, {222.5, -18.1, 10.7}, {230.4, -19.8, 8.9}}, {5.2, 4.4, 4.0, 3.6}},
  {{{169.5, -24.5, 16.0}, {192.5, -30.2, 13.9}, {203.7, -33.0, 10.2}, {210.9, -34.6, 8.6}}, {5.0, 4.3, 3.9, 3.5}},
  {{{160.5, -38.5, 15.5}, {180.7, -44.9, 13.4}, {189.6, -47.4, 10.2}, {196.3, -49.1, 8.9}}, {4.8, 4.1, 3.8, 3.4}},
};

static void build_metatarsal(bone *b, int k)
{
  const mt_design *d = &mt_des[k];
  vec3 u = vnorm(vsub(d->H, d->P));
  vec3 bc = vadd(d->P, vscl(u, d->base_r.x));      /* base centre */
  vec3 hc = d->H;
  ell_dir(b, OP_UNION, 0, bc, d->base_r, u);          /* base */
  cap(b, OP_UNION, 4.0, vadd(bc, vscl(u, 0.3 * d->base_r.x)), d->shaft_r0,
      vsub(hc, vscl(u, 0.4 * d->head_r.x)), d->shaft_r1); /* shaft */
  ell_dir(b, OP_UNION, 3.5, hc, d->head_r, u);        /* head */
  /* plantar condyles of the head (wider plantarly, the sesamoid groove on the first) */
  vec3 e[3];
  frame_dir(e, u);
  vec3 pc = vadd(hc, vadd(vscl(e[2], -0.35 * d->head_r.z), vscl(u, -0.15 * d->head_r.x)));
  ell_dir(b, OP_UNION, 2.5, pc, v3(0.8 * d->head_r.x, 1.05 * d->head_r.y, 0.7 * d->head_r.z), u);
  if (k == 0) /* shallow sesamoid groove under the first metatarsal head */
    cap(b, OP_SUB, 1.5, vadd(pc, vadd(vscl(e[2], -d->head_r.z * 0.95), vscl(u, -8))), 2.0,
        vadd(pc, vadd(vscl(e[2], -d->head_r.z * 0.95), vscl(u, 6))), 2.0);
  /* dorsal ridge of the base (bases are taller dorsally: the transverse arch) */
  ell_dir(b, OP_UNION, 3.0, vadd(bc, vscl(e[2], 0.35 * d->base_r.z)),
          v3(0.8 * d->base_r.x, 0.9 * d->base_r.y, 0.6 * d->base_r.z), u);
  if (k == 4) /* styloid tuberosity, projecting postero-laterally (peroneus brevis insertion) */
    ell(b, OP_UNION, 3.0, v3(d->P.x - 1.0, d->P.y - 6.5, d->P.z - 3.5), v3(7.0, 5.0, 5.0), -35, 0, 0);
}

static void build_toe(bone *b, int k)
{
  const toe_design *d = &toe_des[k];
  /* phalanges as tapered capsules; the bases are flared (proximal phalanx base cups the head) */
  cap(b, OP_UNION, 0, d->q[0], d->r[0], d->q[1], d->r[1] * 0.85);
  cap(b, OP_UNION, 1.5, d->q[1], d->r[1], d->q[2], d->r[2] * 0.9);
  cap(b, OP_UNION, 1.5, d->q[2], d->r[2], d->q[3], d->r[3]);
  vec3 u = vnorm(vsub(d->q[1], d->q[0]));
  ell_dir(b, OP_UNION, 2.0, vadd(d->q[0], vscl(u, 1.0)), v3(0.65 * d->r[0], 1.1 * d->r[0], 1.05 * d->r[0]), u);
  /* interphalangeal joints: heads of the proximal (and middle) phalanges, slightly wider */
  for (int j = 1; j <= 2; j++) {
    vec3 wj = vnorm(vsub(d->q[j + 1], d->q[j - 1]));
    ell_dir(b, OP_UNION, 1.5, vsub(d->q[j], vscl(wj, 0.6 * d->r[j])), v3(0.7 * d->r[j], 1.12 * d->r[j], 0.95 * d->r[j]), wj);
  }
  /* distal tuft, flattened dorso-plantarly */
  vec3 w = vnorm(vsub(d->q[3], d->q[2]));
  ell_dir(b, OP_UNION, 1.5, d->q[3], v3(1.0 * d->r[3], 1.15 * d->r[3], 0.8 * d->r[3]), w);
}

/* The hindfoot (calcaneus, talus) is designed about y = 0 and then moved medially by HF_DY so
 * that the forefoot rays line up with the heel as in the OpenSim gait2392 foot; the talar head
 * and the anterior process of the calcaneus are written in final coordinates (they are
 * pre-shifted by -HF_DY) because they must meet the navicular and the cuboid. */
#define HF_DY 4.0
#define HF(x, y, z) v3((x), (y) + HF_DY, (z))

static void translate_bone(bone *b, vec3 d)
{
  for (int i = 0; i < b->nprim; i++) {
    prim *p = &b->p[i];
    p->c = vadd(p->c, d);
    p->a = vadd(p->a, d);
    p->b = vadd(p->b, d);
  }
}

static void build_foot(bone *bones)
{
  memset(bones, 0, sizeof(bone) * NBONE);
  for (int i = 0; i < NBONE; i++) {
    bones[i].name = bone_names[i];
    bones[i].h = 0.8;
    bones[i].edge = 2.0;
  }
  bone *b;

  /* Calcaneus: posterior tuberosity (Achilles insertion) with medial and lateral plantar
   * processes (lowest point 17 mm above ground, the heel pad), body rising anteriorly at the
   * calcaneal pitch (~20 deg) to the anterior process that carries the cuboid facet, the
   * sustentaculum tali as a medial shelf under the talar neck (medial pulley of TP, FDL, FHL)
   * and the peroneal tubercle on the lateral wall (lateral pulley of PL, PB). */
  b = &bones[CALCANEUS];
  b->edge = 2.5;
  ell(b, OP_UNION, 0, v3(16.0, 0.0, 38.0), v3(16.0, 21.5, 19.0), 0, 12, 0);      /* tuberosity */
  ell(b, OP_UNION, 4.0, v3(16.0, 8.0, 24.5), v3(12.0, 9.0, 7.5), 0, 0, 0);       /* medial process */
  ell(b, OP_UNION, 4.0, v3(17.0, -8.5, 25.8), v3(10.0, 7.5, 7.0), 0, 0, 0);      /* lateral process */
  ell(b, OP_UNION, 6.0, v3(45.0, -2.0, 40.0), v3(29.0, 14.5, 13.5), -5, 20, 0);  /* body */
  ell(b, OP_UNION, 5.0, v3(68.0, -10.5 - HF_DY, 46.0), v3(13.0, 11.5, 10.0), -12, 12, 0); /* anterior process */
  ell(b, OP_UNION, 6.0, v3(50.0, 13.0, 45.5), v3(12.5, 11.0, 6.0), 10, 5, 0);    /* sustentaculum tali */
  ell(b, OP_UNION, 2.0, v3(52.0, -16.5, 34.0), v3(6.5, 4.0, 4.0), 0, 10, 0);     /* peroneal tubercle */
  ell(b, OP_UNION, 4.0, v3(30.0, 0.0, 53.0), v3(14.0, 12.0, 6.0), 0, -15, 0);    /* posterior-superior body */

  /* Talus: trochlea (dome, wider anteriorly, top 82 mm above ground), body on the posterior
   * calcaneal facet, neck turning antero-medially to the head that articulates with the
   * navicular, lateral and posterior processes. */
  b = &bones[TALUS];
  b->edge = 2.2;
  ell(b, OP_UNION, 0, v3(52.0, 4.0, 67.0), v3(15.5, 12.5, 15.0), 0, 0, 0);         /* trochlea, posterior */
  ell(b, OP_UNION, 4.0, v3(58.0, 4.5, 66.0), v3(11.0, 15.0, 13.5), 0, 0, 0);       /* trochlea, anterior (wider) */
  cap(b, OP_SUB, 3.0, v3(30.0, 4.0, 85.5), 3.5, v3(75.0, 4.5, 84.5), 3.5);         /* trochlear groove */
  ell(b, OP_UNION, 4.0, v3(49.0, 3.0, 57.0), v3(15.0, 14.0, 8.5), 0, 0, 0);        /* body */
  cap(b, OP_UNION, 4.0, v3(62.0, 7.0, 63.0), 9.0, v3(73.5, 11.5 - HF_DY, 57.5), 9.5); /* neck */
  ell(b, OP_UNION, 3.0, v3(77.5, 13.0 - HF_DY, 55.0), v3(8.0, 13.0, 11.0), 20, -10, 0); /* head */
  ell(b, OP_UNION, 3.0, v3(49.0, -9.5, 56.0), v3(7.0, 5.0, 6.5), 0, 0, 0);         /* lateral process */
  ell(b, OP_UNION, 3.0, v3(38.0, 3.0, 59.0), v3(4.5, 6.0, 5.0), 0, 0, 0);          /* posterior process */

  translate_bone(&bones[CALCANEUS], v3(0, HF_DY, 0));
  translate_bone(&bones[TALUS], v3(0, HF_DY, 0));

  /* Navicular: boat-shaped, concave posteriorly (talar head), convex anteriorly (three
   * cuneiform facets), medial-plantar tuberosity (tibialis posterior insertion). */
  b = &bones[NAVICULAR];
  ell(b, OP_UNION, 0, v3(93.5, 15.5, 52.0), v3(9.0, 16.5, 11.0), 0, 0, -18);
  ell(b, OP_UNION, 3.0, v3(92.0, 30.0, 44.5), v3(7.0, 6.5, 6.0), 0, 0, 0);          /* tuberosity */

  /* Cuboid: lateral column between the calcaneus and metatarsals 4-5; plantar tuberosity
   * (ridge) with the peroneal groove anterior to it for the peroneus longus tendon. */
  b = &bones[CUBOID];
  box(b, OP_UNION, 0, v3(92.0, -17.0, 42.5), v3(12.5, 10.0, 10.0), 5.0, 0.0, -10, 8, 0)->taper_x = 0.15;
  ell(b, OP_UNION, 3.0, v3(88.5, -19.0, 34.0), v3(5.5, 10.0, 4.5), -30, 0, 0);     /* tuberosity */
  cap(b, OP_SUB, 1.5, v3(97.0, -31.0, 30.5), 3.0, v3(100.5, -7.0, 33.5), 3.0);     /* peroneal groove */

  /* Cuneiforms: medial (tall, wide plantarly), intermediate (short, wedge with the wide side
   * dorsal) and lateral (wedge) — the keystones of the transverse arch. */
  b = &bones[CUN_MED];
  box(b, OP_UNION, 0, v3(113.5, 25.0, 46.5), v3(13.0, 7.5, 15.0), 7.0, -0.18, 0, 3, 8);
  b = &bones[CUN_INT];
  box(b, OP_UNION, 0, v3(109.5, 12.0, 52.5), v3(8.5, 5.8, 9.5), 3.5, 0.25, 0, 3, 0);
  b = &bones[CUN_LAT];
  box(b, OP_UNION, 0, v3(106.0, 0.5, 49.0), v3(10.0, 6.6, 10.5), 3.5, 0.22, 0, 4, -8);

  for (int k = 0; k < 5; k++) {
    build_metatarsal(&bones[MT1 + k], k);
    bones[MT1 + k].edge = k == 0 ? 2.0 : 1.8;
  }
  for (int k = 0; k < 5; k++) {
    build_toe(&bones[TOE1 + k], k);
    bones[TOE1 + k].edge = k == 0 ? 1.8 : 1.5;
    bones[TOE1 + k].h = 0.7;
  }
}

/* Bounding box of a raw solid: sample a coarse grid over a generous box around its primitives. */
static void bone_bounds(bone *b)
{
  vec3 lo = v3(1e9, 1e9, 1e9), hi = v3(-1e9, -1e9, -1e9);
  for (int i = 0; i < b->nprim; i++) {
    const prim *p = &b->p[i];
    if (p->op != OP_UNION) continue;
    vec3 c, r;
    if (p->kind == P_CAP) {
      double rr = fmax(p->ra, p->rb);
      vec3 l = v3(fmin(p->a.x, p->b.x) - rr, fmin(p->a.y, p->b.y) - rr, fmin(p->a.z, p->b.z) - rr);
      vec3 u = v3(fmax(p->a.x, p->b.x) + rr, fmax(p->a.y, p->b.y) + rr, fmax(p->a.z, p->b.z) + rr);
      c = vscl(vadd(l, u), 0.5);
      r = vscl(vsub(u, l), 0.5);
    } else {
      double m = fmax(p->r.x, fmax(p->r.y, p->r.z)) * (1.0 + fabs(p->taper) + fabs(p->taper_x));
      c = p->c;
      r = v3(m, m, m);
    }
    lo = v3(fmin(lo.x, c.x - r.x), fmin(lo.y, c.y - r.y), fmin(lo.z, c.z - r.z));
    hi = v3(fmax(hi.x, c.x + r.x), fmax(hi.y, c.y + r.y), fmax(hi.z, c.z + r.z));
  }
  b->lo = vsub(lo, v3(3, 3, 3));
  b->hi = vadd(hi, v3(3, 3, 3));
}

static int boxes_near(const bone *a, const bone *b, double m)
{
  return a->lo.x - m < b->hi.x && b->lo.x - m < a->hi.x && a->lo.y - m < b->hi.y &&
         b->lo.y - m < a->hi.y && a->lo.z - m < b->hi.z && b->lo.z - m < a->hi.z;
}

/* The final field of bone i: its raw solid minus the band within the joint gap of every
 * neighbouring bone (pairwise partition, see the file comment). */
typedef struct {
  const bone *bones;
  int self;
  int nnb;
  int nb[NBONE];
} field_ctx;

static double final_field(const field_ctx *fc, vec3 x)
{
  double fi = raw_field(&fc->bones[fc->self], x);
  double f = fi;
  if (fi > 3.0) return f;
  for (int n = 0; n < fc->nnb; n++) {
    /* a neighbour matters only within JOINT_GAP (+ blend) of its surface; its box is padded by 3 */
    const bone *o = &fc->bones[fc->nb[n]];
    if (x.x < o->lo.x || x.x > o->hi.x || x.y < o->lo.y || x.y > o->hi.y || x.z < o->lo.z || x.z > o->hi.z)
      continue;
    double fj = raw_field(o, x);
    if (fj > JOINT_GAP + 3.0) continue;
    f = smax(f, 0.5 * (fi - fj + JOINT_GAP), 0.6);
  }
  return f;
}

static vec3 field_grad(const field_ctx *fc, vec3 x)
{
  const double e = 0.02;
  return v3((final_field(fc, v3(x.x + e, x.y, x.z)) - final_field(fc, v3(x.x - e, x.y, x.z))) / (2 * e),
            (final_field(fc, v3(x.x, x.y + e, x.z)) - final_field(fc, v3(x.x, x.y - e, x.z))) / (2 * e),
            (final_field(fc, v3(x.x, x.y, x.z + e)) - final_field(fc, v3(x.x, x.y, x.z - e))) / (2 * e));
}

/* Newton steps along the gradient onto f = 0, each step limited to maxstep. */
static vec3 project(const field_ctx *fc, vec3 x, double maxstep)
{
  for (int it = 0; it < 6; it++) {
    double f = final_field(fc, x);
    if (fabs(f) < 1e-4) break;
    vec3 g = field_grad(fc, x);
    double gg = vdot(g, g);
    if (gg < 1e-12) break;
    vec3 s = vscl(g, -f / gg);
    double l = vlen(s);
    if (l > maxstep) s = vscl(s, maxstep / l);
    x = vadd(x, s);
  }
  return x;
}

/* ---------------------------------------------------------------- triangle mesh */
typedef struct {
  int nv, nt, cv, ct;
  vec3 *v;
  int *t; /* 3 per triangle, -1 first index = dead */
} mesh;

static void *xrealloc(void *p, size_t n)
{
  void *q = realloc(p, n ? n : 1);
  if (!q) {
    fprintf(stderr, "footgen: out of memory\n");
    exit(2);
  }
  return q;
}

static int mesh_addv(mesh *m, vec3 p)
{
  if (m->nv == m->cv) {
    m->cv = m->cv ? 2 * m->cv : 4096;
    m->v = xrealloc(m->v, sizeof(vec3) * (size_t)m->cv);
  }
  m->v[m->nv] = p;
  return m->nv++;
}

static void mesh_addt(mesh *m, int a, int b, int c)
{
  if (m->nt == m->ct) {
    m->ct = m->ct ? 2 * m->ct : 8192;
    m->t = xrealloc(m->t, sizeof(int) * 3 * (size_t)m->ct);
  }
  m->t[3 * m->nt] = a;
  m->t[3 * m->nt + 1] = b;
  m->t[3 * m->nt + 2] = c;
  m->nt++;
}

static vec3 tri_normal(vec3 a, vec3 b, vec3 c) { return vcross(vsub(b, a), vsub(c, a)); }

/* Marching tetrahedra over the Kuhn split of each grid cube. Grid point values f (>= 0 outside).
 * Edge vertices are shared through a table indexed by (lower grid point, edge direction): in
 * the Kuhn split every edge joins a corner to one whose offset bits are a superset. */
static void contour(const field_ctx *fc, const bone *b, mesh *m)
{
  double h = b->h;
  int nx = (int)ceil((b->hi.x - b->lo.x) / h) + 1;
  int ny = (int)ceil((b->hi.y - b->lo.y) / h) + 1;
  int nz = (int)ceil((b->hi.z - b->lo.z) / h) + 1;
  size_t np = (size_t)nx * ny * nz;
  double *f = xrealloc(NULL, sizeof(double) * np);
  int *ev = xrealloc(NULL, sizeof(int) * 7 * np);
  for (size_t i = 0; i < 7 * np; i++) ev[i] = -1;
#define GID(i, j, k) (((size_t)(k) * ny + (j)) * nx + (i))
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        double val = 1.0;
        if (i > 0 && j > 0 && k > 0 && i < nx - 1 && j < ny - 1 && k < nz - 1) {
          val = final_field(fc, v3(b->lo.x + i * h, b->lo.y + j * h, b->lo.z + k * h));
          /* keep the level set away from grid points: no zero-area triangles */
          if (fabs(val) < 0.02 * h) val = val < 0 ? -0.02 * h : 0.02 * h;
        }
        f[GID(i, j, k)] = val;
      }
  static const int perm[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (int k = 0; k < nz - 1; k++)
    for (int j = 0; j < ny - 1; j++)
      for (int i = 0; i < nx - 1; i++) {
        size_t g[8];
        double cf[8];
        int anyin = 0, anyout = 0;
        for (int c = 0; c < 8; c++) {
          g[c] = GID(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          cf[c] = f[g[c]];
          if (cf[c] < 0) anyin = 1; else anyout = 1;
        }
        if (!anyin || !anyout) continue;
        for (int t = 0; t < 6; t++) {
          int tc[4] = {0, perm[t][0], perm[t][0] + perm[t][1], 7};
          int in[4], out[4], nin = 0, nout = 0;
          for (int q = 0; q < 4; q++) {
            if (cf[tc[q]] < 0) in[nin++] = tc[q]; else out[nout++] = tc[q];
          }
          if (nin == 0 || nout == 0) continue;
          /* vertex on edge (c1, c2) */
#define EDGEV(ca, cb, res)                                                                     \
  do {                                                                                         \
    int lo_ = (ca) < (cb) ? (ca) : (cb), hi_ = (ca) < (cb) ? (cb) : (ca);                      \
    size_t key_ = 7 * g[lo_] + (size_t)(hi_ - lo_ - 1);                                        \
    if (ev[key_] < 0) {                                                                        \
      double t_ = cf[lo_] / (cf[lo_] - cf[hi_]);                                               \
      vec3 pa_ = v3(b->lo.x + (i + (lo_ & 1)) * h, b->lo.y + (j + ((lo_ >> 1) & 1)) * h,        \
                    b->lo.z + (k + ((lo_ >> 2) & 1)) * h);                                     \
      vec3 pb_ = v3(b->lo.x + (i + (hi_ & 1)) * h, b->lo.y + (j + ((hi_ >> 1) & 1)) * h,        \
                    b->lo.z + (k + ((hi_ >> 2) & 1)) * h);                                     \
      ev[key_] = mesh_addv(m, vlerp(pa_, pb_, t_));                                            \
    }                                                                                          \
    (res) = ev[key_];                                                                          \
  } while (0)
          int tv[4] = {0, 0, 0, 0}, ntv = 0;
          if (nin == 1 || nout == 1) {
            int apex = nin == 1 ? in[0] : out[0];
            int *others = nin == 1 ? out : in;
            for (int q = 0; q < 3; q++) EDGEV(apex, others[q], tv[ntv++]);
          } else {
            EDGEV(in[0], out[0], tv[0]);
            EDGEV(in[0], out[1], tv[1]);
            EDGEV(in[1], out[1], tv[2]);
            EDGEV(in[1], out[0], tv[3]);
            ntv = 4;
          }
          vec3 pin = v3(b->lo.x + (i + (in[0] & 1)) * h, b->lo.y + (j + ((in[0] >> 1) & 1)) * h,
                        b->lo.z + (k + ((in[0] >> 2) & 1)) * h);
          int tris[2][3] = {{tv[0], tv[1], tv[2]}, {tv[0], tv[2], tv[3]}};
          for (int s = 0; s < (ntv == 4 ? 2 : 1); s++) {
            int *tr = tris[s];
            vec3 n = tri_normal(m->v[tr[0]], m->v[tr[1]], m->v[tr[2]]);
            vec3 cen = vscl(vadd(vadd(m->v[tr[0]], m->v[tr[1]]), m->v[tr[2]]), 1.0 / 3.0);
            if (vdot(n, vsub(cen, pin)) < 0) mesh_addt(m, tr[0], tr[2], tr[1]);
            else mesh_addt(m, tr[0], tr[1], tr[2]);
          }
#undef EDGEV
        }
      }
#undef GID
  free(f);
  free(ev);
}

/* Triangle quality: 4 sqrt(3) area / sum of squared edges (1 equilateral, 0 degenerate). */
static double tri_quality(vec3 a, vec3 b, vec3 c)
{
  double s = vdot(vsub(b, a), vsub(b, a)) + vdot(vsub(c, b), vsub(c, b)) + vdot(vsub(a, c), vsub(a, c));
  if (s <= 0) return 0;
  return 2.0 * sqrt(3.0) * vlen(tri_normal(a, b, c)) / s;
}

typedef struct {
  double len;
  int a, b;
} edge_rec;

static int cmp_edge(const void *pa, const void *pb)
{
  const edge_rec *a = pa, *b = pb;
  if (a->len < b->len) return -1;
  if (a->len > b->len) return 1;
  if (a->a != b->a) return a->a - b->a;
  return a->b - b->b;
}

/* Vertex -> triangle lists, one growable array per vertex. When v collapses into u, v's
 * triangles are re-labelled and appended to u's list; stale entries (dead triangles, or ones
 * that no longer contain the vertex) are dropped lazily by vtl_live. */
typedef struct {
  int **l;
  int *n, *c;
} vtl;

static void vtl_build(const mesh *m, vtl *V)
{
  V->l = xrealloc(NULL, sizeof(int *) * (size_t)m->nv);
  V->n = xrealloc(NULL, sizeof(int) * (size_t)m->nv);
  V->c = xrealloc(NULL, sizeof(int) * (size_t)m->nv);
  for (int v = 0; v < m->nv; v++) {
    V->l[v] = NULL;
    V->n[v] = V->c[v] = 0;
  }
  for (int t = 0; t < m->nt; t++) {
    if (m->t[3 * t] < 0) continue;
    for (int q = 0; q < 3; q++) {
      int v = m->t[3 * t + q];
      if (V->n[v] == V->c[v]) {
        V->c[v] = V->c[v] ? 2 * V->c[v] : 8;
        V->l[v] = xrealloc(V->l[v], sizeof(int) * (size_t)V->c[v]);
      }
      V->l[v][V->n[v]++] = t;
    }
  }
}

static void vtl_push(vtl *V, int v, int t)
{
  if (V->n[v] == V->c[v]) {
    V->c[v] = V->c[v] ? 2 * V->c[v] : 8;
    V->l[v] = xrealloc(V->l[v], sizeof(int) * (size_t)V->c[v]);
  }
  V->l[v][V->n[v]++] = t;
}

static void vtl_free(const mesh *m, vtl *V)
{
  for (int v = 0; v < m->nv; v++) free(V->l[v]);
  free(V->l);
  free(V->n);
  free(V->c);
}

/* live triangles of v (drops dead and stale entries in place) */
static int vtl_live(const mesh *m, vtl *V, int v)
{
  int w = 0;
  for (int q = 0; q < V->n[v]; q++) {
    int t = V->l[v][q];
    const int *T = &m->t[3 * t];
    if (T[0] < 0 || (T[0] != v && T[1] != v && T[2] != v)) continue;
    int dup = 0;
    for (int r = 0; r < w; r++) if (V->l[v][r] == t) dup = 1;
    if (!dup) V->l[v][w++] = t;
  }
  V->n[v] = w;
  return w;
}

static int has_vertex(const int *T, int v) { return T[0] == v || T[1] == v || T[2] == v; }

/* One pass of edge collapses: edges shorter than lmin, or (sliver_q > 0) the edges of every
 * triangle whose quality is below sliver_q (or that is tiny), shortest first. */
static int collapse_pass(mesh *m, const field_ctx *fc, double lmin, double lmax, double qmin, double sliver_q)
{
  vtl V;
  vtl_build(m, &V);
  /* candidate edges */
  int ne = 0, ce = 0;
  edge_rec *E = NULL;
  for (int t = 0; t < m->nt; t++) {
    if (m->t[3 * t] < 0) continue;
    const int *T = &m->t[3 * t];
    if (sliver_q > 0 && tri_quality(m->v[T[0]], m->v[T[1]], m->v[T[2]]) >= sliver_q &&
        vlen(tri_normal(m->v[T[0]], m->v[T[1]], m->v[T[2]])) > 0.02)
      continue;
    for (int q = 0; q < 3; q++) {
      int a = T[q], b = T[(q + 1) % 3];
      if (sliver_q > 0) {
        /* all three edges are candidates, the shortest first (sorted below) */
        if (a > b) { int tmp = a; a = b; b = tmp; }
      } else if (a > b) continue; /* each interior edge once */
      double l = vlen(vsub(m->v[a], m->v[b]));
      if (sliver_q <= 0 && l >= lmin) continue;
      if (ne == ce) {
        ce = ce ? 2 * ce : 4096;
        E = xrealloc(E, sizeof(edge_rec) * (size_t)ce);
      }
      E[ne].len = l;
      E[ne].a = a;
      E[ne].b = b;
      ne++;
    }
  }
  if (ne > 1) qsort(E, (size_t)ne, sizeof(edge_rec), cmp_edge);
  char *dead = xrealloc(NULL, (size_t)m->nv);
  memset(dead, 0, (size_t)m->nv);
  int ncol = 0;
  int ring[256], nbu[128], nbv[128];
  for (int e = 0; e < ne; e++) {
    int u = E[e].a, v = E[e].b;
    if (dead[u] || dead[v]) continue;
    if (sliver_q <= 0 && vlen(vsub(m->v[u], m->v[v])) >= lmin) continue;
    int nu = vtl_live(m, &V, u), nv = vtl_live(m, &V, v);
    if (nu + nv > 250 || nu > 120 || nv > 120) continue;
    /* neighbour sets */
    int cu = 0, cv = 0;
    for (int q = 0; q < nu; q++) {
      const int *T = &m->t[3 * V.l[u][q]];
      for (int r = 0; r < 3; r++) {
        int w = T[r];
        if (w == u) continue;
        int f = 0;
        for (int s = 0; s < cu; s++) if (nbu[s] == w) f = 1;
        if (!f && cu < 128) nbu[cu++] = w;
      }
    }
    for (int q = 0; q < nv; q++) {
      const int *T = &m->t[3 * V.l[v][q]];
      for (int r = 0; r < 3; r++) {
        int w = T[r];
        if (w == v) continue;
        int f = 0;
        for (int s = 0; s < cv; s++) if (nbv[s] == w) f = 1;
        if (!f && cv < 128) nbv[cv++] = w;
      }
    }
    int shared = 0, edge_tris = 0;
    for (int q = 0; q < nu; q++) if (has_vertex(&m->t[3 * V.l[u][q]], v)) edge_tris++;
    if (edge_tris != 2) continue;
    for (int s = 0; s < cu; s++)
      for (int r = 0; r < cv; r++) if (nbu[s] == nbv[r]) shared++;
    if (shared != 2) continue; /* link condition */
    /* the two opposite vertices must keep valence >= 3 after the collapse */
    int okval = 1;
    for (int q = 0; q < nu && okval; q++) {
      const int *T = &m->t[3 * V.l[u][q]];
      if (!has_vertex(T, v)) continue;
      for (int r = 0; r < 3; r++) {
        int w = T[r];
        if (w == u || w == v) continue;
        if (vtl_live(m, &V, w) <= 3) okval = 0;
      }
    }
    if (!okval || cu + cv - 4 < 3) continue;
    vec3 p = project(fc, vscl(vadd(m->v[u], m->v[v]), 0.5), 0.5 * lmin);
    /* check the triangles that survive */
    int nr = 0;
    for (int q = 0; q < nu; q++) ring[nr++] = V.l[u][q];
    for (int q = 0; q < nv; q++) ring[nr++] = V.l[v][q];
    int ok = 1;
    for (int q = 0; q < nr && ok; q++) {
      const int *T = &m->t[3 * ring[q]];
      if (has_vertex(T, u) && has_vertex(T, v)) continue;
      vec3 P[3], Pn[3];
      for (int r = 0; r < 3; r++) {
        P[r] = m->v[T[r]];
        Pn[r] = (T[r] == u || T[r] == v) ? p : P[r];
      }
      vec3 n0 = tri_normal(P[0], P[1], P[2]), n1 = tri_normal(Pn[0], Pn[1], Pn[2]);
      double l0 = vlen(n0), l1 = vlen(n1);
      /* flip or > 60 deg turn (a tiny triangle's normal is noise: then only a flip against
       * its neighbours' average would matter, and the quality test below guards it) */
      if (l1 < 1e-4 || (l0 > 2e-3 && vdot(n0, n1) < 0.5 * l0 * l1)) ok = 0;
      double q1 = tri_quality(Pn[0], Pn[1], Pn[2]);
      if (q1 < qmin && q1 < 0.8 * tri_quality(P[0], P[1], P[2])) ok = 0;
      for (int r = 0; r < 3; r++)
        if (vlen(vsub(Pn[r], Pn[(r + 1) % 3])) > lmax) ok = 0;
    }
    if (!ok) continue;
    /* collapse v into u */
    for (int q = 0; q < nv; q++) {
      int t = V.l[v][q];
      int *T = &m->t[3 * t];
      if (has_vertex(T, u)) {
        T[0] = T[1] = T[2] = -1;
        continue;
      }
      for (int r = 0; r < 3; r++) if (T[r] == v) T[r] = u;
      vtl_push(&V, u, t);
    }
    m->v[u] = p;
    dead[v] = 1;
    ncol++;
  }
  free(E);
  free(dead);
  vtl_free(m, &V);
  return ncol;
}

/* Edge flips that raise the worse of the two triangle qualities, when the two triangles are
 * nearly coplanar (dihedral < 20 deg) and the flipped edge does not exist yet. */
static int flip_pass(mesh *m)
{
  vtl V;
  vtl_build(m, &V);
  int nflip = 0;
  for (int t = 0; t < m->nt; t++) {
    if (m->t[3 * t] < 0) continue;
    for (int q = 0; q < 3; q++) {
      int *T = &m->t[3 * t];
      int a = T[q], b = T[(q + 1) % 3], c = T[(q + 2) % 3];
      /* find the other triangle on edge (a, b): it has (b, a) */
      int s = -1, d = -1;
      int na = vtl_live(m, &V, a);
      for (int r = 0; r < na; r++) {
        int t2 = V.l[a][r];
        if (t2 == t) continue;
        const int *S = &m->t[3 * t2];
        for (int z = 0; z < 3; z++)
          if (S[z] == b && S[(z + 1) % 3] == a) {
            s = t2;
            d = S[(z + 2) % 3];
          }
      }
      if (s < 0 || c == d) continue;
      /* does edge (c, d) already exist? */
      int nc = vtl_live(m, &V, c), exists = 0;
      for (int r = 0; r < nc; r++) if (has_vertex(&m->t[3 * V.l[c][r]], d)) exists = 1;
      if (exists) continue;
      vec3 A = m->v[a], B = m->v[b], C = m->v[c], D = m->v[d];
      vec3 n1 = tri_normal(A, B, C), n2 = tri_normal(B, A, D);
      double q0 = fmin(tri_quality(A, B, C), tri_quality(B, A, D));
      /* a cap's normal is noise: then judge by its neighbour's normal alone */
      if (tri_quality(A, B, C) < 0.1) n1 = n2;
      else if (tri_quality(B, A, D) < 0.1) n2 = n1;
      if (vdot(n1, n2) < cos(deg(20)) * vlen(n1) * vlen(n2)) continue;
      vec3 m1 = tri_normal(C, A, D), m2 = tri_normal(D, B, C);
      if (vdot(m1, n1) <= 0.5 * vlen(m1) * vlen(n1) || vdot(m2, n1) <= 0.5 * vlen(m2) * vlen(n1)) continue;
      double q1 = fmin(tri_quality(C, A, D), tri_quality(D, B, C));
      if (q1 <= q0 * 1.05) continue;
      /* triangles (a,b,c),(b,a,d) -> (c,a,d),(d,b,c) */
      T[0] = c; T[1] = a; T[2] = d;
      int *S = &m->t[3 * s];
      S[0] = d; S[1] = b; S[2] = c;
      vtl_push(&V, c, s);
      vtl_push(&V, d, t);
      nflip++;
      break;
    }
  }
  vtl_free(m, &V);
  return nflip;
}

/* Tangential smoothing: move each vertex towards the centroid of its neighbours within the
 * tangent plane, then back onto the surface. */
static void smooth_pass(mesh *m, const field_ctx *fc)
{
  vec3 *acc = xrealloc(NULL, sizeof(vec3) * (size_t)m->nv);
  int *cnt = xrealloc(NULL, sizeof(int) * (size_t)m->nv);
  vec3 *nrm = xrealloc(NULL, sizeof(vec3) * (size_t)m->nv);
  for (int v = 0; v < m->nv; v++) {
    acc[v] = v3(0, 0, 0);
    nrm[v] = v3(0, 0, 0);
    cnt[v] = 0;
  }
  for (int t = 0; t < m->nt; t++) {
    const int *T = &m->t[3 * t];
    if (T[0] < 0) continue;
    vec3 n = tri_normal(m->v[T[0]], m->v[T[1]], m->v[T[2]]);
    for (int q = 0; q < 3; q++) {
      int a = T[q], b = T[(q + 1) % 3];
      acc[a] = vadd(acc[a], m->v[b]);
      cnt[a]++;
      nrm[a] = vadd(nrm[a], n);
    }
  }
  vec3 *nv = xrealloc(NULL, sizeof(vec3) * (size_t)m->nv);
  for (int v = 0; v < m->nv; v++) {
    nv[v] = m->v[v];
    if (!cnt[v]) continue;
    vec3 n = vnorm(nrm[v]);
    vec3 d = vsub(vscl(acc[v], 1.0 / cnt[v]), m->v[v]);
    d = vsub(d, vscl(n, vdot(d, n)));
    nv[v] = project(fc, vadd(m->v[v], vscl(d, 0.5)), 0.3);
  }
  /* accept a move only if no incident triangle flips or degrades badly */
  for (int t = 0; t < m->nt; t++) {
    const int *T = &m->t[3 * t];
    if (T[0] < 0) continue;
    vec3 n0 = tri_normal(m->v[T[0]], m->v[T[1]], m->v[T[2]]);
    vec3 n1 = tri_normal(nv[T[0]], nv[T[1]], nv[T[2]]);
    if (vdot(n0, n1) < 0.7 * vlen(n0) * vlen(n1) || vlen(n1) < 1e-4)
      for (int q = 0; q < 3; q++) cnt[T[q]] = 0;
  }
  for (int v = 0; v < m->nv; v++) if (cnt[v]) m->v[v] = nv[v];
  free(acc);
  free(cnt);
  free(nrm);
  free(nv);
}

static int uf_find(int *par, int x)
{
  while (par[x] != x) x = par[x] = par[par[x]];
  return x;
}

/* Keep the largest connected component, drop unused vertices, renumber. */
static void compact_largest(mesh *m)
{
  int *par = xrealloc(NULL, sizeof(int) * (size_t)m->nv);
  for (int v = 0; v < m->nv; v++) par[v] = v;
#define FIND(x) uf_find(par, (x))
  for (int t = 0; t < m->nt; t++) {
    const int *T = &m->t[3 * t];
    if (T[0] < 0) continue;
    for (int q = 1; q < 3; q++) {
      int a = FIND(T[0]), b = FIND(T[q]);
      if (a != b) par[a < b ? b : a] = a < b ? a : b;
    }
  }
  int *cnt = xrealloc(NULL, sizeof(int) * (size_t)m->nv);
  memset(cnt, 0, sizeof(int) * (size_t)m->nv);
  for (int t = 0; t < m->nt; t++) if (m->t[3 * t] >= 0) cnt[FIND(m->t[3 * t])]++;
  int best = 0;
  for (int v = 0; v < m->nv; v++) if (cnt[v] > cnt[best]) best = v;
  int *newid = xrealloc(NULL, sizeof(int) * (size_t)m->nv);
  for (int v = 0; v < m->nv; v++) newid[v] = -1;
  int nv = 0, nt = 0;
  for (int t = 0; t < m->nt; t++) {
    int *T = &m->t[3 * t];
    if (T[0] < 0 || FIND(T[0]) != best) continue;
    for (int q = 0; q < 3; q++) {
      if (newid[T[q]] < 0) newid[T[q]] = nv++;
    }
  }
#undef FIND
  vec3 *V = xrealloc(NULL, sizeof(vec3) * (size_t)(nv ? nv : 1));
  for (int v = 0; v < m->nv; v++) if (newid[v] >= 0) V[newid[v]] = m->v[v];
  for (int t = 0; t < m->nt; t++) {
    int *T = &m->t[3 * t];
    if (T[0] < 0 || newid[T[0]] < 0) continue;
    m->t[3 * nt] = newid[T[0]];
    m->t[3 * nt + 1] = newid[T[1]];
    m->t[3 * nt + 2] = newid[T[2]];
    nt++;
  }
  free(m->v);
  m->v = V;
  m->nv = m->cv = nv;
  m->nt = nt;
  free(par);
  free(cnt);
  free(newid);
}

/* Sanity: every edge used exactly twice, once in each direction. Returns the count of bad edges. */
static int cmp_i2(const void *a, const void *b)
{
  const long long *x = a, *y = b;
  return (*x > *y) - (*x < *y);
}

static int check_closed(const mesh *m)
{
  long long *k = xrealloc(NULL, sizeof(long long) * 3 * (size_t)m->nt);
  for (int t = 0; t < m->nt; t++)
    for (int q = 0; q < 3; q++) {
      long long a = m->t[3 * t + q], b = m->t[3 * t + (q + 1) % 3];
      k[3 * t + q] = a * (long long)m->nv + b;
    }
  qsort(k, 3 * (size_t)m->nt, sizeof(long long), cmp_i2);
  int bad = 0;
  for (size_t i = 0; i < 3 * (size_t)m->nt; i++) {
    if (i > 0 && k[i] == k[i - 1]) bad++;
    long long a = k[i] / m->nv, b = k[i] % m->nv;
    long long rev = b * (long long)m->nv + a;
    if (!bsearch(&rev, k, 3 * (size_t)m->nt, sizeof(long long), cmp_i2)) bad++;
  }
  free(k);
  return bad;
}

static void mesh_bone(const bone *bones, int i, mesh *m)
{
  field_ctx fc;
  fc.bones = bones;
  fc.self = i;
  fc.nnb = 0;
  for (int j = 0; j < NBONE; j++)
    if (j != i && boxes_near(&bones[i], &bones[j], JOINT_GAP + 1.0)) fc.nb[fc.nnb++] = j;
  memset(m, 0, sizeof(*m));
  contour(&fc, &bones[i], m);
  double L = bones[i].edge;
  for (int round = 0; round < 3; round++) {
    for (int pass = 0; pass < 12; pass++) {
      double lmin = L * (0.5 + 0.5 * fmin(1.0, (pass + 1) / 4.0));
      int n = collapse_pass(m, &fc, lmin, 1.7 * L, 0.25, 0.0);
      if (n == 0 && pass >= 4) break;
    }
    for (int pass = 0; pass < 4; pass++) if (!flip_pass(m)) break;
    smooth_pass(m, &fc);
  }
  /* remove remaining slivers and caps */
  for (int pass = 0; pass < 12; pass++) {
    int n = flip_pass(m);
    n += collapse_pass(m, &fc, 0.0, (pass < 6 ? 2.2 : 3.0) * L, pass < 6 ? 0.05 : 0.02, 0.12);
    if (!n) break;
  }
  compact_largest(m);
}

/* ---------------------------------------------------------------- output */
static int write_obj(const char *dir, const char *name, const mesh *m)
{
  char path[4096];
  snprintf(path, sizeof(path), "%s/%s.obj", dir, name);
  FILE *fp = fopen(path, "w");
  if (!fp) {
    fprintf(stderr, "footgen: cannot write %s\n", path);
    return 1;
  }
  fprintf(fp, "# footfe default foot geometry: %s (right foot, adult male)\n", name);
  fprintf(fp, "# generated by tools/footgen -- do not edit; re-run footgen to regenerate\n");
  fprintf(fp, "# units: mm; frame: x heel->toes (anterior), y medial, z up, ground z = 0 (midstance)\n");
  fprintf(fp, "# closed outward-oriented triangle surface: %d vertices, %d triangles\n", m->nv, m->nt);
  fprintf(fp, "o %s\n", name);
  for (int v = 0; v < m->nv; v++) fprintf(fp, "v %.4f %.4f %.4f\n", m->v[v].x, m->v[v].y, m->v[v].z);
  for (int t = 0; t < m->nt; t++)
    fprintf(fp, "f %d %d %d\n", m->t[3 * t] + 1, m->t[3 * t + 1] + 1, m->t[3 * t + 2] + 1);
  if (fclose(fp) != 0) {
    fprintf(stderr, "footgen: error writing %s\n", path);
    return 1;
  }
  return 0;
}

/* ---------------------------------------------------------------- landmarks and foot.yaml */

/* The vertex of m furthest in direction dir among those within radius of centre (radius <= 0:
 * all vertices). Attachment points are surface points of the generated meshes, so foot.yaml
 * always agrees with the OBJ files written in the same run. */
static vec3 pick(const mesh *m, vec3 dir, vec3 centre, double radius)
{
  double best = -1e30, nearest = 1e30;
  vec3 r = centre, rn = centre;
  int found = 0;
  dir = vnorm(dir);
  for (int v = 0; v < m->nv; v++) {
    double dist = vlen(vsub(m->v[v], centre));
    if (dist < nearest) {
      nearest = dist;
      rn = m->v[v];
    }
    if (radius > 0 && dist > radius) continue;
    double s = vdot(m->v[v], dir);
    if (s > best) {
      best = s;
      r = m->v[v];
      found = 1;
    }
  }
  if (!found) {
    fprintf(stderr, "footgen: warning: no vertex within %.1f mm of (%.1f, %.1f, %.1f); using the nearest\n", radius,
            centre.x, centre.y, centre.z);
    return rn;
  }
  return r;
}

/* Centre of the joint between two bones: midpoint of their closest pair of vertices. */
static vec3 joint_centre(const mesh *a, const mesh *b)
{
  double best = 1e30;
  vec3 r = v3(0, 0, 0);
  for (int i = 0; i < a->nv; i++)
    for (int j = 0; j < b->nv; j++) {
      vec3 d = vsub(a->v[i], b->v[j]);
      double l = vdot(d, d);
      if (l < best) {
        best = l;
        r = vscl(vadd(a->v[i], b->v[j]), 0.5);
      }
    }
  return r;
}

static double mesh_min(const mesh *m, int axis)
{
  double r = 1e30;
  for (int v = 0; v < m->nv; v++) r = fmin(r, axis == 0 ? m->v[v].x : axis == 1 ? m->v[v].y : m->v[v].z);
  return r;
}

static double mesh_max(const mesh *m, int axis)
{
  double r = -1e30;
  for (int v = 0; v < m->nv; v++) r = fmax(r, axis == 0 ? m->v[v].x : axis == 1 ? m->v[v].y : m->v[v].z);
  return r;
}

static void put_region(FILE *fp, int bone_id, vec3 at, double radius)
{
  fprintf(fp, "{bone: %s, at: [%.2f, %.2f, %.2f], radius: %.1f}", bone_names[bone_id], at.x, at.y, at.z, radius);
}

static void put_ligament(FILE *fp, const char *name, int ba, vec3 a, double ra, int bb, vec3 b, double rb,
                         int rods, const char *law)
{
  fprintf(fp, "  - name: %s\n    from: ", name);
  put_region(fp, ba, a, ra);
  fprintf(fp, "\n    to: ");
  put_region(fp, bb, b, rb);
  fprintf(fp, "\n    rods: %d\n    law: %s\n", rods, law);
}

static void put_part(FILE *fp, int bone_id, vec3 at, double radius, double weight)
{
  fprintf(fp, "    - {bone: %s, at: [%.2f, %.2f, %.2f], radius: %.1f, weight: %.3f}\n", bone_names[bone_id],
          at.x, at.y, at.z, radius, weight);
}

#define SIDE_MARGIN 10.0 /* soft tissue beyond the bony outline (mm), see docs/foot_model.md */
/* plantar soft tissue under the hallux and the lesser toes (mm), docs/mesher.md 3.4 */
static const double TOE_PAD[5] = {7.0, 6.5, 6.5, 6.5, 6.5};

static int write_yaml(const char *dir, const mesh *m)
{
  char path[4096];
  snprintf(path, sizeof(path), "%s/foot.yaml", dir);
  FILE *fp = fopen(path, "w");
  if (!fp) {
    fprintf(stderr, "footgen: cannot write %s\n", path);
    return 1;
  }
  const vec3 up = v3(0, 0, 1), down = v3(0, 0, -1), med = v3(0, 1, 0), lat = v3(0, -1, 0);
  const vec3 post = v3(-1, 0, 0);
  fprintf(fp, "# footfe foot model: default adult male right foot (seed 001, 17 bony elements).\n");
  fprintf(fp, "# Generated by tools/footgen together with the OBJ surfaces next to it; the attachment\n");
  fprintf(fp, "# points below are vertices of those surfaces. Schema: docs/foot_model.md.\n");
  fprintf(fp, "# To use a segmented scan for one bone, change that bone's 'file' (and 'scale' if the scan\n");
  fprintf(fp, "# is not in mm; add 'transform' if it is not in this frame).\n");
  fprintf(fp, "format: footfe-foot-1\n");
  fprintf(fp, "units: {length: mm, force: N, stress: MPa, time: s}\n");
  fprintf(fp, "frame: \"right foot, midstance; x heel->toes (anterior), y medial, z up; ground z = 0\"\n");
  fprintf(fp, "\nbones:\n");
  for (int i = 0; i < NBONE; i++)
    fprintf(fp, "  - {name: %s, file: %s.obj, scale: 1.0}\n", bone_names[i], bone_names[i]);

  fprintf(fp, "\n# cartilage layers fill the joint space between these surfaces\narticulations:\n");
  for (int a = 0; a < NARTIC; a++)
    fprintf(fp, "  - [%s, %s]\n", bone_names[artic[a][0]], bone_names[artic[a][1]]);

  /* fat pad */
  fprintf(fp, "\nfat_pad:\n");
  fprintf(fp, "  # the plantar soft tissue fills from the ground up to the plantar aspects of these bones,\n");
  fprintf(fp, "  # and lies as a layer of the given thickness (mm) under the toes (docs/mesher.md 3.4)\n");
  fprintf(fp, "  covers:\n");
  fprintf(fp, "    - {bone: calcaneus, aspect: plantar}\n");
  fprintf(fp, "    - {bone: metatarsal_4, aspect: plantar}\n");
  fprintf(fp, "    - {bone: metatarsal_5, aspect: plantar}\n");
  for (int k = 0; k < 5; k++) fprintf(fp, "    - {bone: metatarsal_%d, aspect: plantar_head}\n", k + 1);
  for (int k = 0; k < 5; k++) fprintf(fp, "    - {bone: toe_%d, aspect: plantar_layer, thickness: %.1f}\n", k + 1, TOE_PAD[k]);
  double xlo = mesh_min(&m[CALCANEUS], 0) - SIDE_MARGIN, xhi = -1e30;
  for (int k = 0; k < 5; k++) xhi = fmax(xhi, mesh_max(&m[MT1 + k], 0));
  fprintf(fp, "  ground_z: 0.0\n");
  fprintf(fp, "  x_range: [%.2f, %.2f]   # posterior skin to just past the metatarsal heads\n", xlo, xhi + 5.0);
  fprintf(fp, "  side_margin: %.1f        # soft tissue beyond the bony outline medially, laterally, posteriorly\n", SIDE_MARGIN);
  fprintf(fp, "  thickness_heel: %.2f     # lowest calcaneus point above the ground\n", mesh_min(&m[CALCANEUS], 2));
  fprintf(fp, "  thickness_metatarsal_heads: [");
  for (int k = 0; k < 5; k++) {
    vec3 hp = pick(&m[MT1 + k], down, mt_des[k].H, mt_des[k].head_r.z + 4.0);
    fprintf(fp, "%s%.2f", k ? ", " : "", hp.z);
  }
  fprintf(fp, "]\n");

  /* ligaments */
  fprintf(fp, "\n# tension-only rod bundles; rods join surface nodes within 'radius' of 'at' on each bone\n");
  fprintf(fp, "ligaments:\n");
  static const struct { const char *joint; int a, b; double r; } longit[15] = {
    {"talonavicular", TALUS, NAVICULAR, 12}, {"calcaneocuboid", CALCANEUS, CUBOID, 12},
    {"naviculocuneiform_1", NAVICULAR, CUN_MED, 10}, {"naviculocuneiform_2", NAVICULAR, CUN_INT, 8},
    {"naviculocuneiform_3", NAVICULAR, CUN_LAT, 9}, {"tarsometatarsal_1", CUN_MED, MT1, 10},
    {"tarsometatarsal_2", CUN_INT, MT2, 9}, {"tarsometatarsal_3", CUN_LAT, MT3, 9},
    {"tarsometatarsal_4", CUBOID, MT4, 9}, {"tarsometatarsal_5", CUBOID, MT5, 9},
    {"metatarsophalangeal_1", MT1, TOE1, 9}, {"metatarsophalangeal_2", MT2, TOE2, 7},
    {"metatarsophalangeal_3", MT3, TOE3, 7}, {"metatarsophalangeal_4", MT4, TOE4, 7},
    {"metatarsophalangeal_5", MT5, TOE5, 7}};
  for (int side = 0; side < 2; side++)
    for (int j = 0; j < 15; j++) {
      char name[96];
      const mesh *A = &m[longit[j].a], *B = &m[longit[j].b];
      vec3 c = joint_centre(A, B);
      vec3 d = side ? down : up;
      vec3 pa = pick(A, d, c, longit[j].r), pb = pick(B, d, c, longit[j].r);
      snprintf(name, sizeof(name), "%s_%s", side ? "plantar" : "dorsal", longit[j].joint);
      put_ligament(fp, name, longit[j].a, pa, 3.0, longit[j].b, pb, 3.0, 5, "ligament");
    }
  for (int k = 0; k < 4; k++) {
    char name[96];
    snprintf(name, sizeof(name), "transverse_metatarsal_%d_%d", k + 1, k + 2);
    vec3 pa = pick(&m[MT1 + k], v3(0, -1, -0.6), mt_des[k].H, 10.0);
    vec3 pb = pick(&m[MT1 + k + 1], v3(0, 1, -0.6), mt_des[k + 1].H, 10.0);
    put_ligament(fp, name, MT1 + k, pa, 3.0, MT1 + k + 1, pb, 3.0, 5, "ligament");
  }
  /* talocalcaneal: interosseous in the tarsal canal, cervical at the sinus tarsi (lateral) */
  {
    vec3 s1 = HF(58.0, 2.0, 50.5), s2 = HF(64.0, -4.0, 53.0);
    put_ligament(fp, "talocalcaneal_interosseous", TALUS, pick(&m[TALUS], down, s1, 9.0), 4.0, CALCANEUS,
                 pick(&m[CALCANEUS], up, s1, 9.0), 4.0, 8, "ligament");
    put_ligament(fp, "talocalcaneal_cervical", TALUS, pick(&m[TALUS], down, s2, 8.0), 3.5, CALCANEUS,
                 pick(&m[CALCANEUS], up, s2, 8.0), 3.5, 8, "ligament");
  }
  /* long plantar ligament: deep (plantar calcaneocuboid) and superficial (to bases of MT 2-4) */
  {
    vec3 cal_ant = pick(&m[CALCANEUS], down, HF(66.0, -6.0, 38.0), 10.0);
    vec3 cal_mid = pick(&m[CALCANEUS], down, HF(38.0, -3.0, 26.0), 12.0);
    vec3 cub = pick(&m[CUBOID], down, v3(88.5, -19.0, 31.0), 8.0);
    put_ligament(fp, "long_plantar_deep", CALCANEUS, cal_ant, 5.0, CUBOID, cub, 5.0, 12, "ligament");
    fprintf(fp, "  - name: long_plantar_superficial\n    from: ");
    put_region(fp, CALCANEUS, cal_mid, 6.0);
    fprintf(fp, "\n    to:   # rods are spread evenly over the listed regions\n");
    for (int k = 1; k <= 3; k++) {
      vec3 base = vadd(mt_des[k].P, vscl(vnorm(vsub(mt_des[k].H, mt_des[k].P)), 8.0));
      fprintf(fp, "      - ");
      put_region(fp, MT1 + k, pick(&m[MT1 + k], down, base, 9.0), 3.5);
      fprintf(fp, "\n");
    }
    fprintf(fp, "    rods: 12\n    law: ligament\n");
  }
  /* plantar aponeurosis: medial process of the calcaneal tuberosity -> plantar base of each toe */
  {
    vec3 tub = pick(&m[CALCANEUS], down, HF(16.0, 6.0, 18.0), 10.0);
    for (int k = 0; k < 5; k++) {
      char name[64];
      snprintf(name, sizeof(name), "plantar_aponeurosis_%d", k + 1);
      vec3 tb = pick(&m[TOE1 + k], down, toe_des[k].q[0], toe_des[k].r[0] + 5.0);
      vec3 from = vadd(tub, v3(0.0, 4.0 - 3.0 * k, 0.0));
      from = pick(&m[CALCANEUS], down, from, 5.0);
      fprintf(fp, "  - name: %s\n    from: ", name);
      put_region(fp, CALCANEUS, from, 4.0);
      fprintf(fp, "\n    to: ");
      put_region(fp, TOE1 + k, tb, 3.0);
      fprintf(fp, "\n    rods: 6\n    law: plantar_fascia\n    fascia: true\n");
    }
  }

  /* load regions */
  fprintf(fp, "\n# where loads act: each region is a list of parts {bone, at, radius, weight}; weights of a\n");
  fprintf(fp, "# region sum to 1 and split its force over the parts\nregions:\n");
  {
    const mt_design *d1 = &mt_des[0], *d5 = &mt_des[4];
    vec3 u1 = vnorm(vsub(d1->H, d1->P));
    vec3 b1 = vadd(d1->P, vscl(u1, 7.0));
    fprintf(fp, "  TA:\n");
    put_part(fp, CUN_MED, pick(&m[CUN_MED], v3(0, 1, -0.6), v3(118.0, 28.0, 40.0), 12.0), 5.0, 0.6);
    put_part(fp, MT1, pick(&m[MT1], v3(0, 1, -0.6), b1, 10.0), 4.0, 0.4);
    fprintf(fp, "  EHL:\n");
    put_part(fp, TOE1, pick(&m[TOE1], up, toe_des[0].q[3], 8.0), 4.0, 1.0);
    fprintf(fp, "  EDL:\n");
    for (int k = 1; k < 5; k++) put_part(fp, TOE1 + k, pick(&m[TOE1 + k], up, toe_des[k].q[3], 5.0), 2.5, 0.25);
    fprintf(fp, "  PT:\n");
    put_part(fp, MT5, pick(&m[MT5], up, vadd(d5->P, v3(10.0, -2.0, 0.0)), 8.0), 4.0, 1.0);
    fprintf(fp, "  TS:\n");
    put_part(fp, CALCANEUS, pick(&m[CALCANEUS], post, HF(2.0, 0.0, 34.0), 12.0), 9.0, 1.0);
    fprintf(fp, "  TP:\n");
    put_part(fp, NAVICULAR, pick(&m[NAVICULAR], v3(0, 1, -0.5), v3(92.0, 30.0, 44.5), 9.0), 5.0, 0.55);
    put_part(fp, CUN_MED, pick(&m[CUN_MED], down, v3(112.0, 24.0, 34.0), 10.0), 3.5, 0.10);
    put_part(fp, CUN_INT, pick(&m[CUN_INT], down, v3(110.0, 12.0, 44.0), 8.0), 3.0, 0.05);
    put_part(fp, CUN_LAT, pick(&m[CUN_LAT], down, v3(106.0, 0.5, 40.0), 8.0), 3.0, 0.05);
    for (int k = 1; k <= 3; k++) {
      vec3 base = vadd(mt_des[k].P, vscl(vnorm(vsub(mt_des[k].H, mt_des[k].P)), 6.0));
      put_part(fp, MT1 + k, pick(&m[MT1 + k], down, base, 9.0), 3.0, k == 3 ? 0.09 : 0.08); /* sum 1 */
    }
    fprintf(fp, "  FHL:\n");
    put_part(fp, TOE1, pick(&m[TOE1], down, toe_des[0].q[3], 8.0), 4.0, 1.0);
    fprintf(fp, "  FDL:\n");
    for (int k = 1; k < 5; k++) put_part(fp, TOE1 + k, pick(&m[TOE1 + k], down, toe_des[k].q[3], 5.0), 2.5, 0.25);
    fprintf(fp, "  PL:\n");
    put_part(fp, CUN_MED, pick(&m[CUN_MED], v3(0, -0.5, -1), v3(120.0, 22.0, 34.0), 10.0), 4.0, 0.5);
    put_part(fp, MT1, pick(&m[MT1], v3(0, -0.5, -1), b1, 10.0), 4.0, 0.5);
    fprintf(fp, "  PB:\n");
    put_part(fp, MT5, pick(&m[MT5], lat, v3(d5->P.x, d5->P.y - 6.5, d5->P.z - 3.5), 10.0), 4.0, 1.0);
    fprintf(fp, "  AH_origin:\n");
    put_part(fp, CALCANEUS, pick(&m[CALCANEUS], v3(0, 1, -0.7), HF(16.0, 10.0, 22.0), 10.0), 5.0, 1.0);
    fprintf(fp, "  AH_insertion:\n");
    put_part(fp, TOE1, pick(&m[TOE1], v3(0, 1, -0.3), toe_des[0].q[0], 10.0), 4.0, 1.0);
    /* the ankle joint load acts on the dome: top point of the talus, radius covering the trochlea */
    fprintf(fp, "  AJL:\n");
    put_part(fp, TALUS, pick(&m[TALUS], up, HF(52.0, 4.0, 80.0), 0.0), 14.0, 1.0);
    fprintf(fp, "  medial_pulley:\n");
    put_part(fp, CALCANEUS, pick(&m[CALCANEUS], med, HF(50.0, 20.0, 45.0), 10.0), 6.0, 1.0);
    fprintf(fp, "  lateral_pulley:\n");
    put_part(fp, CALCANEUS, pick(&m[CALCANEUS], lat, HF(52.0, -19.0, 34.0), 7.0), 4.0, 1.0);
  }

  /* plantar regions: footprint boxes in the ground plane */
  fprintf(fp, "\n# footprint boxes (ground plane) for plantar pressure output: x and y ranges in mm\nplantar_regions:\n");
  {
    double cx0 = mesh_min(&m[CALCANEUS], 0), cx1 = mesh_max(&m[CALCANEUS], 0);
    double heel_end = cx0 + 0.5 * (cx1 - cx0);
    double head_lo = 1e30;
    for (int k = 0; k < 5; k++) head_lo = fmin(head_lo, mt_des[k].H.x - 12.0);
    double ymid[6];
    ymid[0] = mt_des[0].H.y + mt_des[0].head_r.y + SIDE_MARGIN;
    for (int k = 1; k < 5; k++) ymid[k] = 0.5 * (mt_des[k - 1].H.y + mt_des[k].H.y);
    ymid[5] = mt_des[4].H.y - mt_des[4].head_r.y - SIDE_MARGIN;
    fprintf(fp, "  - {name: heel, x: [%.2f, %.2f], y: [%.2f, %.2f]}\n", cx0 - SIDE_MARGIN, heel_end,
            mesh_min(&m[CALCANEUS], 1) - SIDE_MARGIN, mesh_max(&m[CALCANEUS], 1) + SIDE_MARGIN);
    fprintf(fp, "  - {name: midfoot, x: [%.2f, %.2f], y: [%.2f, %.2f]}\n", heel_end, head_lo, ymid[5], ymid[0]);
    for (int k = 0; k < 5; k++) {
      double tip = mesh_max(&m[MT1 + k], 0);
      fprintf(fp, "  - {name: metatarsal_head_%d, x: [%.2f, %.2f], y: [%.2f, %.2f]}\n", k + 1,
              mt_des[k].H.x - 12.0, tip + 2.0, ymid[k + 1], ymid[k]);
    }
    /* the toes deviate laterally: their boxes split halfway between neighbouring toe tips */
    double ytip[5], ytoe[6] = {ymid[0], 0, 0, 0, 0, ymid[5]};
    for (int k = 0; k < 5; k++) {
      const mesh *t = &m[TOE1 + k];
      int vmax = 0;
      for (int v = 1; v < t->nv; v++)
        if (t->v[v].x > t->v[vmax].x) vmax = v;
      ytip[k] = t->v[vmax].y;
    }
    for (int k = 1; k < 5; k++) ytoe[k] = 0.5 * (ytip[k - 1] + ytip[k]);
    for (int k = 0; k < 5; k++) {
      double tip = mesh_max(&m[MT1 + k], 0);
      fprintf(fp, "  - {name: toe_%d, x: [%.2f, %.2f], y: [%.2f, %.2f]}\n", k + 1, tip + 2.0,
              mesh_max(&m[TOE1 + k], 0) + 8.0, ytoe[k + 1], ytoe[k]);
    }
  }

  /* positioning */
  fprintf(fp, "\n# pivots for the stance subphases: rotate a toe about its MTP axis (right-hand rule; a\n");
  fprintf(fp, "# positive angle about a medially pointing axis lowers the toe tip) and the whole foot about\n");
  fprintf(fp, "# the heel or forefoot pivot for the sagittal inclination of spec/stance_kinematics.csv\npositioning:\n");
  fprintf(fp, "  mtp:\n");
  for (int k = 0; k < 5; k++) {
    vec3 u = vsub(mt_des[k].H, mt_des[k].P);
    vec3 ax = vnorm(vcross(v3(0, 0, 1), v3(u.x, u.y, 0)));
    ax.z = 0.0; /* exactly horizontal (and no "-0.0000" in the file) */
    fprintf(fp, "    - {toe: toe_%d, point: [%.2f, %.2f, %.2f], axis: [%.4f, %.4f, %.4f]}\n", k + 1,
            mt_des[k].H.x, mt_des[k].H.y, mt_des[k].H.z, ax.x, ax.y, ax.z);
  }
  {
    vec3 hp = pick(&m[CALCANEUS], down, HF(0, 0, 0), 0.0);
    double fx = 0, fy = 0;
    for (int k = 0; k < 5; k++) {
      fx += mt_des[k].H.x / 5.0;
      fy += mt_des[k].H.y / 5.0;
    }
    fprintf(fp, "  ankle: {point: [52.00, %.2f, 67.00], axis: [0.0000, 1.0000, 0.0000]}   # trochlear centre\n", 4.0 + HF_DY);
    fprintf(fp, "  heel_pivot: {point: [%.2f, %.2f, 0.00], axis: [0.0000, 1.0000, 0.0000]}   # ground under the heel\n", hp.x, hp.y);
    fprintf(fp, "  forefoot_pivot: {point: [%.2f, %.2f, 0.00], axis: [0.0000, 1.0000, 0.0000]}   # ground under the heads\n", fx, fy);
  }
  fprintf(fp, "\n# the entry of the tissue set (materials/tissues.yaml) each tissue takes: bone, cartilage and\n");
  fprintf(fp, "# fat pad elements, and the ligaments of each law\n");
  fprintf(fp, "materials: {bone: bone, cartilage: cartilage, fat_pad: fat_pad, ligament: ligament, plantar_fascia: plantar_fascia}\n");
  fprintf(fp, "\n# the bones the foot's dimensions are measured on (footfe mesh's report, docs/foot_model.md)\n");
  fprintf(fp, "landmarks:\n");
  fprintf(fp, "  heel: %s          # the heel pad under it\n", bone_names[CALCANEUS]);
  fprintf(fp, "  talus: %s             # the talar dome\n", bone_names[TALUS]);
  fprintf(fp, "  navicular: %s     # the navicular height\n", bone_names[NAVICULAR]);
  fprintf(fp, "  hallux: %s            # the foot's length, heel to hallux tip\n", bone_names[TOE1]);
  fprintf(fp, "  metatarsals: [%s, %s, %s, %s, %s]   # the forefoot pads and width\n", bone_names[MT1],
          bone_names[MT1 + 1], bone_names[MT1 + 2], bone_names[MT1 + 3], bone_names[MT1 + 4]);
  if (fclose(fp) != 0) {
    fprintf(stderr, "footgen: error writing %s\n", path);
    return 1;
  }
  return 0;
}

int main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: footgen OUTDIR\n  writes OUTDIR/<bone>.obj for the 17 bones and OUTDIR/foot.yaml\n");
    return 2;
  }
  static bone bones[NBONE];
  build_foot(bones);
  for (int i = 0; i < NBONE; i++) bone_bounds(&bones[i]);
  static mesh meshes[NBONE];
  int rc = 0;
  for (int i = 0; i < NBONE; i++) {
    mesh_bone(bones, i, &meshes[i]);
    int bad = check_closed(&meshes[i]);
    double qmin = 1.0;
    for (int t = 0; t < meshes[i].nt; t++) {
      const int *T = &meshes[i].t[3 * t];
      qmin = fmin(qmin, tri_quality(meshes[i].v[T[0]], meshes[i].v[T[1]], meshes[i].v[T[2]]));
    }
    int ntiny = 0;
    for (int t = 0; t < meshes[i].nt; t++) {
      const int *T = &meshes[i].t[3 * t];
      if (vlen(tri_normal(meshes[i].v[T[0]], meshes[i].v[T[1]], meshes[i].v[T[2]])) < 0.02) ntiny++;
    }
    printf("%-24s %6d vertices %6d triangles  min quality %.3f  tiny %d\n", bone_names[i], meshes[i].nv,
           meshes[i].nt, qmin, ntiny);
    if (bad) {
      fprintf(stderr, "footgen: %s: %d non-manifold or open edges\n", bone_names[i], bad);
      rc = 1;
    }
    if (write_obj(argv[1], bone_names[i], &meshes[i])) rc = 1;
  }
  if (write_yaml(argv[1], meshes)) rc = 1;
  for (int i = 0; i < NBONE; i++) {
    free(meshes[i].v);
    free(meshes[i].t);
  }
  return rc;
}
