/* ctest-label: unit */
/* Where ff_case_build puts a tendon's force (docs/cases.md, "Directions"), on the shipped
 * midstance case at h = 4 mm (a mesh of a second or less):
 *  - FHL, whose last two path points lie on toe_1, acts where it leaves toe_1, towards path point 5
 *    on metatarsal_1: constant-tension cables from toe_1 surface nodes within the FHL region's
 *    radius (4 mm) of path point 6 (as posed), none in the insertion region REG_FHL at the tip
 *    (41 mm away), to one metatarsal_1 node within 4 mm of point 5, their tensions summing to
 *    923 N, each along the line to that node within 10 deg of the segment from point 6 to 5; from
 *    there on along its path on the foot: one cable of 923 N from that node to the cuneiform_medial
 *    surface node nearest point 4 (the path's last foot point before the medial pulley, point 3,
 *    whose reaction is Table 2's own load); and the 923 N dead load along the segment from point 6
 *    to 5 on that last node (the tendon's net force on the foot, delivered where it leaves it);
 *  - FDL, whose last two path points lie on toe_3 and whose region has a part on each lesser
 *    toe, acts so on each toe: cables from toe_k to a node of metatarsal_k (the same ray: the
 *    path's point 6 on metatarsal_3, shifted by the offset between the region's parts), a
 *    quarter of the 16 N per toe, on from there to the navicular (point 4, the last before the
 *    pulley) with the same quarter, and no load in REG_FDL at the tips;
 *  - TS, whose previous point is on the shank, keeps the last segment's pull at its insertion
 *    region (every loaded node in REG_TS);
 *  - each load's moment about the ankle centre, (at - ref) x F from its resultant and the
 *    centroid of its nodes (plus the pair's second force), sums to the moment of the nodal loads
 *    (1e-9 of it: the nodal forces of one load are parallel, so the two agree to round-off).
 * Tolerances: directions 1e-12 (unit vectors turned by the same rotation), forces 1e-9 relative
 * (sums of a few doubles), distances 1e-9 mm beyond the radius (coordinates moved by one rigid
 * motion). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/case.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const ff_case_applied *applied(const ff_case_model *cm, const char *name) {
  for (int i = 0; i < cm->napplied; i++)
    if (!strcmp(cm->applied[i].load->name, name)) return &cm->applied[i];
  return NULL;
}

/* The loads of step 0 on node v (summed per dof) into F; whether there are any. */
static int node_load(const ff_model *m, int v, double F[3]) {
  int any = 0;
  F[0] = F[1] = F[2] = 0;
  for (int q = 0; q < m->step[0].nload; q++)
    if (m->step[0].load[q].node == v) F[m->step[0].load[q].dof] += m->step[0].load[q].value, any = 1;
  return any;
}

static int in_set(const ff_model *m, const char *name, int v) {
  int k = ff_model_find_nset(m, name);
  if (k < 0) return 0;
  for (int i = 0; i < m->nset[k].n; i++)
    if (m->nset[k].item[i] == v) return 1;
  return 0;
}

/* Loads in direction dir only on nodes the predicate accepts, summing to force * dir. */
static void check_load(const ff_case_model *cm, const ff_case_applied *a, int (*ok)(const ff_case_model *, int, void *),
                       void *data, const char *what) {
  const ff_model *m = &cm->fm.model;
  double sum[3] = {0, 0, 0};
  int n = 0;
  for (int v = 0; v < m->nnode; v++) {
    double F[3];
    if (!node_load(m, v, F) || !ok(cm, v, data)) continue;
    for (int i = 0; i < 3; i++) sum[i] += F[i];
    n++;
  }
  CHECK(n == a->nnodes, "%s: %d nodes where expected, %d loaded", what, n, a->nnodes);
  for (int i = 0; i < 3; i++)
    CHECK(fabs(sum[i] - a->load->force * a->dir[i]) <= 1e-9 * a->load->force, "%s: sum[%d] %.12g, expected %.12g",
          what, i, sum[i], a->load->force * a->dir[i]);
}

typedef struct {
  int bone;
  double p[3], r;
} near_point;

static int near_via(const ff_case_model *cm, int v, void *data) {
  const near_point *q = data;
  const double *x = cm->x_neutral + 3 * v;
  double d = sqrt((x[0] - q->p[0]) * (x[0] - q->p[0]) + (x[1] - q->p[1]) * (x[1] - q->p[1]) +
                  (x[2] - q->p[2]) * (x[2] - q->p[2]));
  return cm->fm.hm.node_bone[v] == q->bone && d <= q->r + 1e-9 && !in_set(&cm->fm.model, "REG_FHL", v);
}

/* A node of the bone within the radius of the point (no exclusion): the node of a cable's far end. */
static int near_p5(const ff_case_model *cm, int v, void *data) {
  const near_point *q = data;
  const double *x = cm->x_neutral + 3 * v;
  double d = sqrt((x[0] - q->p[0]) * (x[0] - q->p[0]) + (x[1] - q->p[1]) * (x[1] - q->p[1]) +
                  (x[2] - q->p[2]) * (x[2] - q->p[2]));
  return cm->fm.hm.node_bone[v] == q->bone && d <= q->r + 1e-9;
}

static int in_ts(const ff_case_model *cm, int v, void *data) {
  (void)data;
  return in_set(&cm->fm.model, "REG_TS", v) && !in_set(&cm->fm.model, "REG_FHL", v);
}


/* The unit vector from a to b turned by the case's positioning R. */
static void posed_dir(const ff_case_model *cm, const double *a, const double *b, double *u) {
  double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int i = 0; i < 3; i++) u[i] = (cm->R[3 * i] * d[0] + cm->R[3 * i + 1] * d[1] + cm->R[3 * i + 2] * d[2]) / l;
}

/* The bone-surface node of bone b nearest to p (reference coordinates before positioning). */
static int nearest_surface_node(const ff_case_model *cm, int b, const double *p) {
  int best = -1;
  double bd = HUGE_VAL;
  for (int v = 0; v < cm->fm.model.nnode; v++) {
    if (cm->fm.hm.node_bone[v] != b || !(cm->fm.hm.node_flags[v] & FF_NODE_BONE_SURFACE)) continue;
    const double *x = cm->x_neutral + 3 * v;
    const double d = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) + (x[2] - p[2]) * (x[2] - p[2]);
    if (d < bd) bd = d, best = v;
  }
  return best;
}

/* A foot-bone path point where the case's mesh has it (the bone's placement). */
static void bone_point(const ff_case_model *cm, const ff_tendon_point *p, double *q) {
  ff_foot_xform_point(cm->fm.bone_xform + 12 * p->body, p->p, q);
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[1024];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_case c;
  ff_foot f;
  ff_tissues t;
  ff_tendons td;
  ff_case_model cm;
  ff_case_init(&c);
  ff_foot_init(&f);
  ff_tissues_init(&t);
  ff_tendons_init(&td);
  ff_case_model_init(&cm);
  snprintf(path, sizeof(path), "%s/cases/midstance.yaml", src);
  int err = ff_case_read(path, &c, &ctx);
  if (!err) err = ff_foot_read(c.model, &f, &ctx);
  snprintf(path, sizeof(path), "%s/materials/tissues.yaml", src);
  if (!err) err = ff_tissues_read(path, &t, &ctx);
  if (!err) err = ff_tendons_read(c.tendons, &f, &td, &ctx);
  if (!err) err = ff_case_check(&c, &f, &td, &ctx);
  ff_case_build_opts o = {.h = 4.0, .nthreads = 1};
  if (!err) err = ff_case_build(&c, &f, &t, &td, &o, &cm, &ctx);
  if (err) {
    fprintf(stderr, "test_foot_case_tendon_via: %s\n", ctx.err_msg);
    return 1;
  }

  const ff_tendon *fhl = &td.tendon[ff_tendons_find(&td, "FHL")];
  const int n = fhl->npoint, toe1 = ff_foot_find_bone(&f, "toe_1");
  CHECK(fhl->point[n - 1].body == toe1 && fhl->point[n - 2].body == toe1 && fhl->point[n - 3].body != toe1,
        "FHL's path no longer ends with two points on toe_1: this test needs another tendon");
  near_point q = {.bone = toe1, .r = f.region[ff_foot_find_region(&f, "FHL")].part[0].radius};
  double p5[3], u[3];
  bone_point(&cm, &fhl->point[n - 2], q.p);
  bone_point(&cm, &fhl->point[n - 3], p5);
  posed_dir(&cm, q.p, p5, u);
  const ff_case_applied *a = applied(&cm, "FHL");
  CHECK(a && a->nnodes >= 1, "FHL not applied");
  if (a) {
    for (int i = 0; i < 3; i++) CHECK(fabs(a->dir[i] - u[i]) <= 1e-12, "FHL dir[%d] %.15g, expected %.15g", i, a->dir[i], u[i]);
    CHECK(strstr(a->note, "leaves it at path point 6"), "FHL note '%s'", a->note);
    const ff_model *m = &cm.fm.model;
    CHECK(a->ncable >= 2 && a->cable0 + a->ncable <= m->ncable, "FHL: %d cables", a->ncable);
    double T = 0;
    int pnode = a->ncable ? m->cable[a->cable0].p : -1, nfrom_toe = 0;
    for (int k = a->cable0; k < a->cable0 + a->ncable && pnode >= 0; k++) {
      const ff_cable *cb = &m->cable[k];
      if (cm.fm.hm.node_bone[cb->a] != toe1) break;
      nfrom_toe++;
      T += cb->tension;
      CHECK(cb->p == pnode, "FHL: cables to nodes %d and %d", pnode, cb->p);
      CHECK(near_via(&cm, cb->a, &q), "FHL: cable from node %d, not a toe_1 node near path point 6", cb->a);
      const double *xa = m->x + 3 * cb->a, *xp = m->x + 3 * cb->p;
      double d[3] = {xp[0] - xa[0], xp[1] - xa[1], xp[2] - xa[2]}, l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double cosang = (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / l;
      CHECK(cosang > cos(10 * M_PI / 180), "FHL: cable %d at %.1f deg to the segment", k, acos(cosang) * 180 / M_PI);
    }
    CHECK(fabs(T - a->load->force) <= 1e-9 * a->load->force, "FHL: cable tensions from toe_1 sum to %.12g N", T);
    if (pnode >= 0) {
      const double *x5 = cm.x_neutral + 3 * pnode;
      const double d5 = sqrt((x5[0] - p5[0]) * (x5[0] - p5[0]) + (x5[1] - p5[1]) * (x5[1] - p5[1]) +
                             (x5[2] - p5[2]) * (x5[2] - p5[2]));
      CHECK(cm.fm.hm.node_bone[pnode] == ff_foot_find_bone(&f, "metatarsal_1") && d5 <= 4.0,
            "FHL: the cables' far node is %.2f mm from path point 5, on bone %d", d5, cm.fm.hm.node_bone[pnode]);
      /* On along the path: one cable from the metatarsal_1 node to the node of point 4, then the pull. */
      CHECK(fhl->pulley_index == n - 5 && fhl->point[n - 4].body == ff_foot_find_bone(&f, "cuneiform_medial"),
            "FHL's path no longer has point 4 on cuneiform_medial after its pulley: this test needs updating");
      CHECK(a->ncable == nfrom_toe + 1, "FHL: %d cables beyond toe_1, expected 1", a->ncable - nfrom_toe);
      if (a->ncable == nfrom_toe + 1) {
        const ff_cable *cb = &m->cable[a->cable0 + nfrom_toe];
        double p4[3];
        bone_point(&cm, &fhl->point[n - 4], p4);
        const int cun = ff_foot_find_bone(&f, "cuneiform_medial"), v4 = nearest_surface_node(&cm, cun, p4);
        near_point q4 = {.bone = cun, .r = 0.0};
        memcpy(q4.p, cm.x_neutral + 3 * v4, sizeof(q4.p));
        CHECK(cb->a == pnode && cb->p == v4 && fabs(cb->tension - a->load->force) <= 1e-9 * a->load->force,
              "FHL: the cable on from metatarsal_1 runs %d -> %d with %.12g N, expected %d -> %d (the cuneiform_medial "
              "surface node nearest point 4) with the whole force", cb->a, cb->p, cb->tension, pnode, v4);
        check_load(&cm, a, near_p5, &q4, "FHL's pull at path point 4");
      }
    }
  }
  const ff_case_applied *ts = applied(&cm, "TS"), *fdl = applied(&cm, "FDL");
  CHECK(ts && strstr(ts->note, "last segment"), "TS: '%s'", ts ? ts->note : "not applied");
  CHECK(fdl && strstr(fdl->note, "leaves it") && strstr(fdl->note, "slips"), "FDL: '%s'", fdl ? fdl->note : "not applied");
  if (ts) check_load(&cm, ts, in_ts, NULL, "TS");
  if (fdl) {
    /* A slip per lesser toe: cables from toe_k to metatarsal_k, a quarter of the force each, and
     * one on from metatarsal_k to the navicular with the same quarter. */
    const ff_model *m = &cm.fm.model;
    double Tk[6] = {0}, Tn[6] = {0};
    for (int k = fdl->cable0; k < fdl->cable0 + fdl->ncable; k++) {
      const ff_cable *cb = &m->cable[k];
      const char *ba = f.bone[cm.fm.hm.node_bone[cb->a]].name, *bp = f.bone[cm.fm.hm.node_bone[cb->p]].name;
      if (!strncmp(ba, "metatarsal_", 11)) {
        const int ray = atoi(ba + 11);
        CHECK(ray >= 2 && ray <= 5 && !strcmp(bp, "navicular"), "FDL: cable %d from %s to %s, not on to the navicular",
              k, ba, bp);
        if (ray >= 2 && ray <= 5) Tn[ray] += cb->tension;
        continue;
      }
      const int ray = !strncmp(ba, "toe_", 4) ? atoi(ba + 4) : 0;
      CHECK(ray >= 2 && ray <= 5 && !strncmp(bp, "metatarsal_", 11) && atoi(bp + 11) == ray,
            "FDL: cable %d from %s to %s, not from a lesser toe to its own metatarsal", k, ba, bp);
      CHECK(!in_set(m, "REG_FDL", cb->a), "FDL: cable %d starts in the insertion region at the tip", k);
      if (ray >= 2 && ray <= 5) Tk[ray] += cb->tension;
    }
    for (int ray = 2; ray <= 5; ray++) {
      CHECK(fabs(Tk[ray] - 0.25 * fdl->load->force) <= 1e-9 * fdl->load->force, "FDL: slip to toe_%d pulls %.12g N",
            ray, Tk[ray]);
      CHECK(fabs(Tn[ray] - 0.25 * fdl->load->force) <= 1e-9 * fdl->load->force,
            "FDL: slip from metatarsal_%d on to the navicular pulls %.12g N", ray, Tn[ray]);
    }
    int tip = 0;
    for (int v = 0; v < m->nnode; v++) {
      double F[3];
      tip += in_set(m, "REG_FDL", v) && node_load(m, v, F);
    }
    CHECK(tip == 0, "FDL: %d loaded nodes in the insertion region at the tips", tip);
    CHECK(fdl->nnodes == 4, "FDL: the dead pull on %d nodes, expected one per slip (each at its navicular node)", fdl->nnodes);
  }

  /* Each load's moment about the ankle (from its resultant and centroid) sums to the loads' own. */
  double Ms[3] = {0, 0, 0};
  for (int i = 0; i < cm.napplied; i++)
    for (int k = 0; k < 3; k++) Ms[k] += cm.applied[i].M[k];
  const double Mn = sqrt(cm.M[0] * cm.M[0] + cm.M[1] * cm.M[1] + cm.M[2] * cm.M[2]);
  for (int k = 0; k < 3; k++)
    CHECK(fabs(Ms[k] - cm.M[k]) <= 1e-9 * Mn, "the loads' moments sum to %.12g N mm about axis %d, the nodal loads "
          "to %.12g", Ms[k], k, cm.M[k]);
  ff_case_model_free(&cm);
  ff_tendons_free(&td);
  ff_tissues_free(&t);
  ff_foot_free(&f);
  ff_case_free(&c);
  return fails ? 1 : 0;
}
