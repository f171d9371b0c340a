/* The skin of the plantar soft tissue on the default foot (meshes/foot.yaml, its fat_pad covers
 * mapped onto the mesher's parts as src/foot/foot_build.c maps them), at the default h:
 *  - bones and cartilage are the same elements as without the pad; one body; no inverted
 *    element, min scaled Jacobian at the guard (0.3);
 *  - the flat sole: every FF_NODE_GROUND node exactly on z = 0, no node below, ground nodes
 *    under the heel, the lateral column and the metatarsal heads;
 *  - smooth: over the pad's free skin (faces of fat-pad elements on the outer boundary; pairs
 *    touching a bone's node, where the pad ends on the bone, left out) the normals of adjacent
 *    faces differ by more than 45 deg for at most 2 % of the pairs (the voxel pad before: 27 %, a
 *    voxel step or square edge being 90 deg), never by 80 deg or more within 15 mm of the ground
 *    (the skin that can meet it in the six subphases), by less than 45 deg where both faces face
 *    the ground within 32 deg; no face within 2 mm of the ground stands steeper than 60 deg (no
 *    wall comes down to the ground);
 *  - the heel's posterior-plantar contour (sagittal section through the rearmost skin point) is a
 *    convex arc whose fitted radius is within 30 % of the heel pad thickness (17 mm), in each
 *    third of the quarter turn; turned 15 deg heel down about the file's heel pivot, the lowest
 *    point of the whole mesh is a pad node on that arc (not on the flat sole) and the skin
 *    within 6 mm of it is smooth;
 *  - every toe has soft tissue of its layer's thickness under its plantar surface, measured from
 *    the mesh (bone node to the pad's skin), and still so with the toes realigned by 20 deg
 *    relative to the metatarsals: turned 20 deg up about their MTP axes in the neutral frame (as
 *    the stance subphases realign them before meshing; all the checks above but the heel's), and
 *    placed by ff_foot_build_opts' toes_flat with incline_deg = 20 about the forefoot pivot (the
 *    toes then come 2 mm nearer the ground, so the mesher's ground is put 20 mm lower for this
 *    one; toe layers only): the layer follows the toe, it is not a fill down to the ground.
 * FF_VERBOSE=1 prints the measured figures. Skipped (77) without meshes/foot.yaml.
 * ctest-label: verification */
#include "footfe/foot.h"
#include "footfe/mesh.h"
#include "mesh/mesh_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ff_test_util.h"
#include "test_mesh_foot_input.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Bounds, with where they come from (measured at h = 2, docs/mesher.md 3.4): */
#define SMOOTH_LOW 15.0   /* mm: the skin below this height is the one that can meet the ground */
#define SMOOTH_MAX 80.0   /* deg, adjacent faces below SMOOTH_LOW (measured 75, in the valleys between
                             the toes; 85 higher up, where the pad's cap meets the midfoot bones) */
#define SMOOTH_45 0.02    /* fraction of adjacent pairs above 45 deg (measured 0.006) */
#define SMOOTH_DOWN 45.0  /* deg, both faces facing the ground within 32 deg (measured 39) */
#define SMOOTH_HEEL 35.0  /* deg, within 6 mm of the first contact at 15 deg heel down (measured 28) */
#define STEEP_NZ (-0.5)   /* faces within 2 mm of the ground: normal at least 30 deg below the
                             horizontal (a rounded edge of radius R >= 9 mm has n_z < -0.78 there) */

/* ---- the pad's free skin: exterior faces of fat-pad elements ---- */

typedef struct {
  int n;
  int (*node)[4];
  double (*nrm)[3], (*cen)[3];
} faces;

static const int FACE[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
static const int FDIR[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

static int *voxel_map(const ff_hexmesh *m) {
  size_t nv = (size_t)m->dims[0] * m->dims[1] * m->dims[2];
  int *vox = malloc(nv * sizeof(int));
  for (size_t v = 0; v < nv; v++) vox[v] = -1;
  for (int e = 0; e < m->nhex; e++) vox[((size_t)m->ijk[3 * e + 2] * m->dims[1] + m->ijk[3 * e + 1]) * m->dims[0] + m->ijk[3 * e]] = e;
  return vox;
}

static faces pad_skin(const ff_hexmesh *m) {
  faces F = {0, NULL, NULL, NULL};
  int *vox = voxel_map(m), cap = 1024;
  F.node = malloc(cap * sizeof(*F.node)), F.nrm = malloc(cap * sizeof(*F.nrm)), F.cen = malloc(cap * sizeof(*F.cen));
  for (int e = 0; e < m->nhex; e++) {
    if (m->tissue[e] != FF_TISSUE_FAT_PAD) continue;
    for (int f = 0; f < 6; f++) {
      int x = m->ijk[3 * e] + FDIR[f][0], y = m->ijk[3 * e + 1] + FDIR[f][1], z = m->ijk[3 * e + 2] + FDIR[f][2];
      int in = x >= 0 && y >= 0 && z >= 0 && x < m->dims[0] && y < m->dims[1] && z < m->dims[2];
      if (in && vox[((size_t)z * m->dims[1] + y) * m->dims[0] + x] >= 0) continue;
      if (F.n == cap) {
        cap *= 2;
        F.node = realloc(F.node, cap * sizeof(*F.node)), F.nrm = realloc(F.nrm, cap * sizeof(*F.nrm));
        F.cen = realloc(F.cen, cap * sizeof(*F.cen));
      }
      const double *p[4];
      for (int c = 0; c < 4; c++) F.node[F.n][c] = m->hex[8 * e + FACE[f][c]], p[c] = m->x + 3 * F.node[F.n][c];
      double d1[3], d2[3], n[3], len = 0.0, dir = 0.0;
      for (int d = 0; d < 3; d++) d1[d] = p[2][d] - p[0][d], d2[d] = p[3][d] - p[1][d];
      ffm_cross(d1, d2, n);
      for (int d = 0; d < 3; d++) len += n[d] * n[d], dir += n[d] * FDIR[f][d];
      len = sqrt(len) * (dir < 0 ? -1.0 : 1.0);
      for (int d = 0; d < 3; d++) {
        F.nrm[F.n][d] = n[d] / len;
        F.cen[F.n][d] = 0.25 * (p[0][d] + p[1][d] + p[2][d] + p[3][d]);
      }
      F.n++;
    }
  }
  free(vox);
  return F;
}

static void faces_free(faces *F) {
  free(F->node), free(F->nrm), free(F->cen);
}

typedef struct {
  long key;
  int face;
} edge_rec;

static int cmp_edge(const void *a, const void *b) {
  const edge_rec *u = a, *v = b;
  if (u->key != v->key) return u->key < v->key ? -1 : 1;
  return u->face - v->face;
}

static double angle_deg(const double *a, const double *b) {
  double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return acos(c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c) * 180.0 / M_PI;
}

/* Angles between the normals of skin faces sharing an edge, among the faces with centroid within
 * radius of centre (centre NULL: all) and no node on a bone (where the pad ends on the bone):
 * the largest (where: its place), the largest below SMOOTH_LOW (above the ground, which is z = 0
 * in the default foot), the fraction above 45 deg, and the largest among pairs that both face
 * the ground within 32 deg. */
typedef struct {
  double max, max_low, frac45, max_down, where[3];
  int npairs;
} angle_stats;

static angle_stats adjacent_angles(const ff_hexmesh *m, const faces *F, const double *centre, double radius) {
  edge_rec *E = malloc(4 * (size_t)F->n * sizeof(*E));
  int ne = 0, n45 = 0;
  angle_stats A = {0.0, 0.0, 0.0, 0.0, {0, 0, 0}, 0};
  for (int f = 0; f < F->n; f++) {
    double d2 = 0.0;
    int onbone = 0;
    for (int d = 0; d < 3 && centre; d++) d2 += (F->cen[f][d] - centre[d]) * (F->cen[f][d] - centre[d]);
    for (int c = 0; c < 4; c++) onbone |= m->node_bone[F->node[f][c]] >= 0;
    if (onbone || (centre && d2 > radius * radius)) continue;
    for (int c = 0; c < 4; c++) {
      long a = F->node[f][c], b = F->node[f][(c + 1) % 4];
      E[ne++] = (edge_rec){a < b ? a * m->nnode + b : b * m->nnode + a, f};
    }
  }
  qsort(E, ne, sizeof(*E), cmp_edge);
  for (int i = 0; i < ne;) {
    int j = i;
    while (j < ne && E[j].key == E[i].key) j++;
    for (int a = i; a < j; a++)
      for (int b = a + 1; b < j; b++) {
        const double *na = F->nrm[E[a].face], *nb = F->nrm[E[b].face];
        double t = angle_deg(na, nb);
        A.npairs++;
        n45 += t > 45.0;
        if (na[2] < -0.85 && nb[2] < -0.85 && t > A.max_down) A.max_down = t;
        if (F->cen[E[a].face][2] < SMOOTH_LOW && F->cen[E[b].face][2] < SMOOTH_LOW && t > A.max_low) A.max_low = t;
        if (t > A.max) {
          A.max = t;
          for (int d = 0; d < 3; d++) A.where[d] = 0.5 * (F->cen[E[a].face][d] + F->cen[E[b].face][d]);
        }
      }
    i = j;
  }
  A.frac45 = A.npairs ? (double)n45 / A.npairs : 0.0;
  free(E);
  return A;
}

/* ---- checks ---- */

static void check_quality(const ff_hexmesh *m, const ff_hexmesh *bare, const char *what) {
  const ff_hexmesh_stats *q = &m->stats;
  CHECK(q->nsj_negative == 0 && q->min_scaled_jacobian >= 0.3 - 1e-12, "%s: min scaled Jacobian %.3f, %d inverted",
        what, q->min_scaled_jacobian, q->nsj_negative);
  CHECK(q->nbody_components == 1, "%s: %d bodies", what, q->nbody_components);
  for (int b = 0; b < m->nbone; b++)
    CHECK(q->bone_components[b] == 1 && q->nhex_bone[b] == bare->stats.nhex_bone[b],
          "%s: bone %d: %d hex8 in %d pieces (%d without the pad)", what, b, q->nhex_bone[b], q->bone_components[b],
          bare->stats.nhex_bone[b]);
  for (int a = 0; a < m->nart; a++)
    CHECK(q->nhex_art[a] == bare->stats.nhex_art[a], "%s: articulation %d: %d cartilage hex8 (%d without the pad)",
          what, a, q->nhex_art[a], bare->stats.nhex_art[a]);
}

static void check_ground(const ff_hexmesh *m, double zg) {
  int nground = 0, region[3] = {0, 0, 0};
  double zmin = HUGE_VAL;
  for (int n = 0; n < m->nnode; n++) {
    const double *x = m->x + 3 * n;
    zmin = fmin(zmin, x[2]);
    if (!(m->node_flags[n] & FF_NODE_GROUND)) continue;
    nground++;
    CHECK(x[2] == zg, "ground node %d at z = %.17g", n, x[2]);
    region[0] += x[0] < 50.0;                  /* heel */
    region[1] += x[0] > 85.0 && x[0] < 100.0;  /* lateral column, under the cuboid and MT5 base */
    region[2] += x[0] > 160.0 && x[0] < 185.0; /* metatarsal heads */
  }
  CHECK(zmin >= zg, "a node at z = %.6f, below the ground", zmin);
  CHECK(region[0] > 50 && region[1] > 10 && region[2] > 50, "ground nodes: heel %d, lateral column %d, heads %d",
        region[0], region[1], region[2]);
  if (getenv("FF_VERBOSE"))
    printf("flat sole: %d ground nodes (heel %d, lateral column %d, heads %d)\n", nground, region[0], region[1],
           region[2]);
}

static void check_smooth(const ff_hexmesh *m, const faces *F, double zg) {
  angle_stats A = adjacent_angles(m, F, NULL, 0.0);
  CHECK(A.npairs > 1000 && A.max_low < SMOOTH_MAX && A.frac45 <= SMOOTH_45 && A.max_down < SMOOTH_DOWN,
        "skin: %d adjacent pairs, the largest turn below %.0f mm %.1f deg (bound %.0f), %.2f %% above 45 deg (bound "
        "%.0f %%), facing the ground %.1f deg (bound %.0f)", A.npairs, SMOOTH_LOW, A.max_low, SMOOTH_MAX,
        100.0 * A.frac45, 100.0 * SMOOTH_45, A.max_down, SMOOTH_DOWN);
  int nsteep = 0;
  double steep_at[3] = {0, 0, 0}, nz_max = -1.0;
  for (int f = 0; f < F->n; f++) {
    if (F->cen[f][2] - zg > 2.0) continue;
    if (F->nrm[f][2] > nz_max) nz_max = F->nrm[f][2], memcpy(steep_at, F->cen[f], sizeof(steep_at));
    nsteep += F->nrm[f][2] > STEEP_NZ;
  }
  CHECK(nsteep == 0, "%d skin faces within 2 mm of the ground steeper than 60 deg, the steepest (n_z %.2f) at (%.1f, "
        "%.1f, %.1f)", nsteep, nz_max, steep_at[0], steep_at[1], steep_at[2]);
  if (getenv("FF_VERBOSE"))
    printf("skin: %d free faces of the pad, %d adjacent pairs: at most %.1f deg apart (at %.1f %.1f %.1f), %.1f below "
           "%.0f mm, %.2f %% above 45 deg, facing the ground at most %.1f deg; faces within 2 mm of the ground: n_z <= "
           "%.2f\n", F->n, A.npairs, A.max, A.where[0], A.where[1], A.where[2], A.max_low, SMOOTH_LOW, 100.0 * A.frac45,
           A.max_down, nz_max);
}

/* Least-squares circle (Kasa) through pts (x, z); returns the radius, *res the largest residual. */
static double fit_circle(const double (*p)[2], int n, double *res) {
  double A[3][4] = {{0}};
  for (int i = 0; i < n; i++) {
    double r[3] = {p[i][0], p[i][1], 1.0}, b = p[i][0] * p[i][0] + p[i][1] * p[i][1];
    for (int a = 0; a < 3; a++) {
      for (int c = 0; c < 3; c++) A[a][c] += r[a] * r[c];
      A[a][3] += r[a] * b;
    }
  }
  for (int c = 0; c < 3; c++) /* Gauss-Jordan on the 3x3 normal equations */
    for (int a = 0; a < 3; a++) {
      if (a == c) continue;
      double f = A[a][c] / A[c][c];
      for (int k = c; k < 4; k++) A[a][k] -= f * A[c][k];
    }
  double cx = 0.5 * A[0][3] / A[0][0], cz = 0.5 * A[1][3] / A[1][1], R = sqrt(A[2][3] / A[2][2] + cx * cx + cz * cz);
  *res = 0.0;
  for (int i = 0; i < n; i++) *res = fmax(*res, fabs(hypot(p[i][0] - cx, p[i][1] - cz) - R));
  return R;
}

/* The posterior-plantar contour: for each direction phi (0 = down, 90 = back) in the sagittal
 * slab through the rearmost skin node, the skin node farthest along it (the support point). */
static void check_heel(const ff_hexmesh *m, const faces *F, const ff_foot *f, double R) {
  unsigned char *skin = calloc(m->nnode, 1);
  for (int k = 0; k < F->n; k++)
    for (int c = 0; c < 4; c++) skin[F->node[k][c]] = 1;
  int rear = -1;
  for (int n = 0; n < m->nnode; n++)
    if (skin[n] && (rear < 0 || m->x[3 * n] < m->x[3 * rear])) rear = n;
  double y0 = m->x[3 * rear + 1], pts[91][2];
  int npts = 0;
  for (int deg = 0; deg <= 90; deg++) {
    double u[2] = {-sin(deg * M_PI / 180.0), -cos(deg * M_PI / 180.0)}, best = -HUGE_VAL;
    int bn = -1;
    for (int n = 0; n < m->nnode; n++) {
      if (!skin[n] || fabs(m->x[3 * n + 1] - y0) > 0.5 * m->h || m->x[3 * n] > 60.0) continue;
      double s = m->x[3 * n] * u[0] + m->x[3 * n + 2] * u[1];
      if (s > best) best = s, bn = n;
    }
    pts[npts][0] = m->x[3 * bn], pts[npts][1] = m->x[3 * bn + 2];
    npts++;
  }
  /* the arc from 5 to 85 deg (its ends join the sole and the wall), in thirds and as a whole */
  double res, Rall = fit_circle(pts + 5, 81, &res), Rt[3], rt[3];
  for (int t = 0; t < 3; t++) Rt[t] = fit_circle(pts + 5 + 27 * t, 27, &rt[t]);
  CHECK(fabs(Rall / R - 1.0) < 0.3 && res < 0.2 * R, "heel contour: radius %.1f mm (residual %.2f), expected %.1f +- 30 %%",
        Rall, res, R);
  for (int t = 0; t < 3; t++)
    CHECK(fabs(Rt[t] / R - 1.0) < 0.3, "heel contour %d-%d deg: radius %.1f mm, expected %.1f +- 30 %%", 5 + 27 * t,
          32 + 27 * t, Rt[t], R);
  /* convex: the support points move monotonically up and back as phi grows */
  int convex = 1;
  for (int i = 1; i < npts; i++) convex &= pts[i][0] <= pts[i - 1][0] + 1e-9 && pts[i][1] >= pts[i - 1][1] - 1e-9;
  CHECK(convex, "heel contour not convex");
  /* 15 deg heel down about the heel pivot (-15 deg about its medial axis) */
  const double *c = f->pos.heel_pivot.point;
  double th = -15.0 * M_PI / 180.0, zlow = HUGE_VAL, xg_rear = HUGE_VAL;
  int low = -1;
  for (int n = 0; n < m->nnode; n++) {
    const double *x = m->x + 3 * n;
    double z = -(x[0] - c[0]) * sin(th) + (x[2] - c[2]) * cos(th);
    if (z < zlow) zlow = z, low = n;
    if ((m->node_flags[n] & FF_NODE_GROUND) && fabs(x[1] - y0) < 10.0) xg_rear = fmin(xg_rear, x[0]);
  }
  const double *xl = m->x + 3 * low;
  CHECK(skin[low] && !(m->node_flags[low] & FF_NODE_GROUND) && xl[0] < xg_rear && xl[0] > m->x[3 * rear] &&
            xl[2] < R,
        "15 deg heel down: the lowest node %d at (%.1f, %.1f, %.1f) is not on the rounded contour (flat sole from x = "
        "%.1f, rearmost skin x = %.1f)", low, xl[0], xl[1], xl[2], xg_rear, m->x[3 * rear]);
  double around = adjacent_angles(m, F, xl, 6.0).max;
  CHECK(around < SMOOTH_HEEL, "15 deg heel down: faces within 6 mm of the lowest point turn by %.1f deg (bound %.0f)",
        around, SMOOTH_HEEL);
  if (getenv("FF_VERBOSE")) {
    printf("heel contour at y = %.1f: radius %.1f mm (max residual %.2f), by thirds %.1f / %.1f / %.1f; pad "
           "thickness %.1f\n", y0, Rall, res, Rt[0], Rt[1], Rt[2], R);
    printf("15 deg heel down: lowest point (%.1f, %.1f, %.1f) in the foot's frame (flat sole from x = %.1f), "
           "adjacent faces within 6 mm at most %.1f deg apart\n", xl[0], xl[1], xl[2], xg_rear, around);
  }
  free(skin);
}

static int cmp_dbl(const void *a, const void *b) {
  double u = *(const double *)a, v = *(const double *)b;
  return (u > v) - (u < v);
}

/* Under each LAYER part's bone: for its bone-surface nodes on the plantar side (below its long
 * axis by more than 0.6 of the spread) in the distal 60 % of its length (the proximal part joins
 * the forefoot pad under the MTP joint, thicker by design), the distance to the
 * pad's skin; median and 10 / 90 percentiles within the tolerance of the stated thickness. */
static void check_toes(const ff_hexmesh *m, const faces *F, const tmf_setup *S, const char *what) {
  ff_surface sk;
  ff_surface_init(&sk);
  int *tri = malloc(6 * (size_t)F->n * sizeof(int));
  for (int f = 0; f < F->n; f++) {
    const int *q = F->node[f];
    int t[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
    memcpy(tri + 6 * f, t, sizeof(t));
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_surface_set(&sk, "skin", m->nnode, m->x, 2 * F->n, tri, &ctx);
  ffm_tritree tt;
  ffm_tritree_build(&tt, &sk, &ctx);
  double *d = malloc((size_t)m->nnode * sizeof(double));
  for (int p = 0; p < S->in.nfat; p++) {
    const ff_fatpad_part *fp = &S->in.fat[p];
    if (fp->kind != FF_FATPAD_LAYER) continue;
    int b = fp->bone, nb = 0;
    double c[3] = {0, 0, 0}, C[3][3] = {{0}};
    for (int n = 0; n < m->nnode; n++)
      if (m->node_bone[n] == b) {
        nb++;
        for (int k = 0; k < 3; k++) c[k] += m->x[3 * n + k];
      }
    for (int k = 0; k < 3; k++) c[k] /= nb;
    for (int n = 0; n < m->nnode; n++)
      if (m->node_bone[n] == b)
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) C[i][j] += (m->x[3 * n + i] - c[i]) * (m->x[3 * n + j] - c[j]) / nb;
    double e1[3] = {1, 0, 0}; /* long axis by power iteration */
    for (int it = 0; it < 100; it++) {
      double v[3] = {0, 0, 0}, l = 0.0;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) v[i] += C[i][j] * e1[j];
      for (int i = 0; i < 3; i++) l += v[i] * v[i];
      for (int i = 0; i < 3; i++) e1[i] = v[i] / sqrt(l);
    }
    if (e1[0] < 0) e1[0] = -e1[0], e1[1] = -e1[1], e1[2] = -e1[2];
    double e3[3] = {-e1[2] * e1[0], -e1[2] * e1[1], 1.0 - e1[2] * e1[2]}, l3 = sqrt(e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2]);
    double s3 = 0.0, amin = HUGE_VAL, amax = -HUGE_VAL;
    for (int k = 0; k < 3; k++) e3[k] /= l3;
    for (int n = 0; n < m->nnode; n++)
      if (m->node_bone[n] == b) {
        double a = 0.0, z = 0.0;
        for (int k = 0; k < 3; k++) a += (m->x[3 * n + k] - c[k]) * e1[k], z += (m->x[3 * n + k] - c[k]) * e3[k];
        s3 += z * z / nb, amin = fmin(amin, a), amax = fmax(amax, a);
      }
    s3 = sqrt(s3);
    int nd = 0;
    for (int n = 0; n < m->nnode; n++) {
      if (m->node_bone[n] != b || !(m->node_flags[n] & FF_NODE_BONE_SURFACE)) continue;
      double a = 0.0, z = 0.0, q[3];
      for (int k = 0; k < 3; k++) a += (m->x[3 * n + k] - c[k]) * e1[k], z += (m->x[3 * n + k] - c[k]) * e3[k];
      if (z > -0.6 * s3 || a < amin + 0.4 * (amax - amin)) continue;
      d[nd++] = sqrt(ffm_tritree_closest(&tt, m->x + 3 * n, 1e6, q));
    }
    qsort(d, nd, sizeof(double), cmp_dbl);
    double t = fp->thickness, med = nd ? d[nd / 2] : 0, p10 = nd ? d[nd / 10] : 0, p90 = nd ? d[(9 * nd) / 10] : 0;
    /* the median within h/4 of t (bone nodes lie on the bone, skin nodes on the skin up to the
     * guard's leftovers, stats.skin_max_off = 0.73 mm at h = 2); 80 % of the nodes within 0.6 h
     * (those leftovers, the chords of 2 mm faces under radii of 5-10 mm, 0.05-0.1 mm, and the
     * blur's rounding of the layer's edge, about 0.2 mm) */
    CHECK(nd >= 10 && fabs(med - t) < 0.25 * m->h && p10 > t - 0.6 * m->h && p90 < t + 0.6 * m->h,
          "%s: %s: soft tissue under its plantar surface %.2f mm (10 %% %.2f, 90 %% %.2f, %d nodes), stated %.1f", what,
          S->names[b], med, p10, p90, nd, t);
    if (getenv("FF_VERBOSE"))
      printf("%s: %s: layer %.2f mm (10-90 %%: %.2f-%.2f, %d nodes), stated %.1f\n", what, S->names[b], med, p10, p90,
             nd, t);
  }
  free(d);
  free(tri);
  ffm_tritree_free(&tt);
  ff_surface_free(&sk);
}

static int run(const char *path, double toe_deg, double incline_deg, const char *what, ff_ctx *ctx) {
  tmf_setup S;
  ff_hexmesh m, bare;
  ff_hexmesh_init(&m), ff_hexmesh_init(&bare);
  if (tmf_load(path, toe_deg, incline_deg, &S, ctx)) {
    fprintf(stderr, "%s: %s\n", what, ctx->err_msg);
    tmf_unload(&S);
    return 1;
  }
  if (incline_deg != 0.0) S.o.z_ground -= 20.0;
  int rc = ff_hexmesh_build(&S.in, &S.o, &m, ctx);
  ff_mesh_input in0 = S.in;
  in0.nfat = 0;
  if (!rc && incline_deg == 0.0) rc = ff_hexmesh_build(&in0, &S.o, &bare, ctx);
  if (rc) {
    fprintf(stderr, "%s: %s\n", what, ctx->err_msg);
    tmf_unload(&S);
    return 1;
  }
  faces F = pad_skin(&m);
  check_toes(&m, &F, &S, what);
  if (incline_deg == 0.0) {
    check_quality(&m, &bare, what);
    check_ground(&m, S.o.z_ground);
    check_smooth(&m, &F, S.o.z_ground);
  }
  if (toe_deg == 0.0 && incline_deg == 0.0) check_heel(&m, &F, &S.foot, S.foot.fat.thickness_heel);
  if (getenv("FF_VERBOSE"))
    printf("%s: %d hex8 (fat pad %d), min SJ %.3f; skin nodes %d moved (%d part way), %d left, largest offset %.2f mm; "
           "%.2f s (fat pad %.2f, smoothing %.2f)\n", what, m.nhex, m.stats.nhex_tissue[FF_TISSUE_FAT_PAD],
           m.stats.min_scaled_jacobian, m.stats.skin_moved, m.stats.skin_partial, m.stats.skin_rejected,
           m.stats.skin_max_off, m.stats.time_total, m.stats.time_fatpad, m.stats.time_smooth);
  faces_free(&F);
  ff_hexmesh_free(&m);
  ff_hexmesh_free(&bare);
  tmf_unload(&S);
  return 0;
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[1200];
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", src);
  struct stat st;
  if (stat(path, &st) != 0) {
    printf("test_mesh_skin: skipped: no %s (run tools/footgen)\n", path);
    return 77;
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (run(path, 0.0, 0.0, "neutral", &ctx)) return 1;
  if (run(path, -20.0, 0.0, "toes turned 20 deg up", &ctx)) return 1;
  if (run(path, 0.0, 20.0, "toes_flat, incline 20 deg", &ctx)) return 1;
  return fails ? 1 : 0;
}
