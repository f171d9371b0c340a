/* The committed tendon data, meshes/tendons.yaml (format footfe-tendons-1, docs/loads.md), read
 * with libyaml against meshes/foot.yaml (footfe's own reader) and the bone surfaces: the ten
 * Table 2 muscles each with an insertion region of foot.yaml and its last point on one of that
 * region's bones, the pulley muscles' wrap points on the calcaneus after a shank point, every
 * foot point within TOL_SURFACE of its bone, unit axes and an orthonormal frame fit, the six
 * subphases in order; the informative direction_at_subphase entries recomputed from the path,
 * the ankle axis, the MTP axes and the subphase angles (the file's semantics, as a reader must
 * apply them); and the directions anatomy expects (TA and TS up, FHL back along the hallux, PL
 * lateral across the sole, every leg-side segment up, every pulley pressed up and forward).
 * ctest-label: unit */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "ff_test_util.h"
#include "footfe/foot.h"
#include "test_mesh_geometry_obj.h"

#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)
/* gait2392's own via points sit up to 11.7 mm off its bones (per_brev_r-P4 from the calcaneus);
 * they keep that offset on footfe's bones, plus 3 mm for the shape differences */
#define TOL_SURFACE 15.0
#define TOL_UNIT 2e-4    /* 4 printed decimals: |n| - 1 of a rounded unit vector */
#define TOL_ORTHO 1e-5   /* 6 printed decimals of the rotation */
#define TOL_DIR 1.2e-4   /* a recomputed unit vector against its 4-decimal print */
#define MAXP 16
#define NSUB 6

static int fails;
static yaml_document_t doc;

static yaml_node_t *node(int id) { return yaml_document_get_node(&doc, id); }

static yaml_node_t *get(yaml_node_t *map, const char *key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
    yaml_node_t *k = node(p->key);
    if (k && k->type == YAML_SCALAR_NODE && !strcmp((const char *)k->data.scalar.value, key)) return node(p->value);
  }
  return NULL;
}

static const char *str(yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : "";
}

static int seq_len(yaml_node_t *n) {
  return n && n->type == YAML_SEQUENCE_NODE ? (int)(n->data.sequence.items.top - n->data.sequence.items.start) : 0;
}

static yaml_node_t *item(yaml_node_t *n, int i) { return node(n->data.sequence.items.start[i]); }

static double num(yaml_node_t *n, const char *what) {
  char *end = NULL;
  const char *s = str(n);
  double v = strtod(s, &end);
  CHECK(n && *s && end && !*end, "%s: expected a number, found '%s'", what, s);
  return v;
}

/* a list of three numbers into v */
static void vec3(yaml_node_t *n, double v[3], const char *what) {
  CHECK(seq_len(n) == 3, "%s: expected [x, y, z]", what);
  for (int k = 0; k < 3; k++) v[k] = seq_len(n) == 3 ? num(item(n, k), what) : 0.0;
}

static void normalise(double v[3]) {
  double l = sqrt(geo_dot(v, v));
  for (int k = 0; k < 3; k++) v[k] /= l;
}

/* p turned by deg about the unit axis a through c (Rodrigues) */
static void turn(const double c[3], const double a[3], double deg, double p[3]) {
  double q = deg * M_PI / 180.0, r[3], x[3];
  geo_sub(p, c, r);
  geo_cross(a, r, x);
  double ar = geo_dot(a, r);
  for (int k = 0; k < 3; k++) p[k] = c[k] + r[k] * cos(q) + x[k] * sin(q) + a[k] * ar * (1 - cos(q));
}

static void unit_to(const double *from, const double *to, double u[3]) {
  geo_sub(to, from, u);
  normalise(u);
}

static void near_check(const double got[3], yaml_node_t *want, const char *what) {
  double w[3];
  vec3(want, w, what);
  double d[3];
  geo_sub(got, w, d);
  CHECK(fabs(d[0]) <= TOL_DIR && fabs(d[1]) <= TOL_DIR && fabs(d[2]) <= TOL_DIR,
        "%s: recomputed (%.5f, %.5f, %.5f), file (%.4f, %.4f, %.4f)", what, got[0], got[1], got[2], w[0], w[1], w[2]);
}

typedef struct {
  double ankle_c[3], ankle_a[3], tibial[3];
  const ff_foot *foot;
  geo_mesh mesh[GEO_NBONE];
  geo_grid grid[GEO_NBONE];
  char sub[NSUB][32];
  double ankle_deg[NSUB], toe_deg[NSUB];
} ctx_t;

static int bone_index(const char *name) {
  for (int b = 0; b < GEO_NBONE; b++)
    if (!strcmp(geo_bone_names[b], name)) return b;
  return -1;
}

static void check_header(yaml_node_t *root, ctx_t *c) {
  CHECK(!strcmp(str(get(root, "format")), "footfe-tendons-1"), "format '%s'", str(get(root, "format")));
  yaml_node_t *u = get(root, "units");
  CHECK(!strcmp(str(get(u, "length")), "mm") && !strcmp(str(get(u, "angle")), "deg"), "units must be {mm, deg}");
  CHECK(*str(get(root, "source")), "no source");
  yaml_node_t *fit = get(root, "frame_fit"), *rot = get(fit, "rotation");
  double r[3][3];
  CHECK(seq_len(rot) == 3, "frame_fit.rotation: expected 3 rows");
  for (int i = 0; i < 3 && seq_len(rot) == 3; i++) vec3(item(rot, i), r[i], "frame_fit.rotation row");
  for (int i = 0; i < 3 && seq_len(rot) == 3; i++)
    for (int j = 0; j < 3; j++)
      CHECK(fabs(geo_dot(r[i], r[j]) - (i == j)) <= TOL_ORTHO, "frame_fit.rotation rows %d, %d not orthonormal", i, j);
  double x[3];
  if (seq_len(rot) == 3) {
    geo_cross(r[0], r[1], x);
    CHECK(geo_dot(x, r[2]) > 0, "frame_fit.rotation is a reflection");
  }
  vec3(get(fit, "translation"), x, "frame_fit.translation");
  CHECK(num(get(fit, "rms_mm"), "frame_fit.rms_mm") > 0, "frame_fit.rms_mm must be > 0");
  vec3(get(get(root, "ankle"), "point"), c->ankle_c, "ankle.point");
  vec3(get(get(root, "ankle"), "axis"), c->ankle_a, "ankle.axis");
  vec3(get(root, "tibial_axis"), c->tibial, "tibial_axis");
  CHECK(fabs(sqrt(geo_dot(c->ankle_a, c->ankle_a)) - 1) <= TOL_UNIT, "ankle.axis is not a unit vector");
  CHECK(fabs(sqrt(geo_dot(c->tibial, c->tibial)) - 1) <= TOL_UNIT, "tibial_axis is not a unit vector");
  normalise(c->ankle_a);
  normalise(c->tibial);
  /* the talocrural axis runs medio-laterally, + (dorsiflexion) about the medial direction; the
   * tibia stands up from the trochlea */
  CHECK(c->ankle_a[1] > 0.9, "ankle.axis should point medially (+y): %.3f", c->ankle_a[1]);
  CHECK(c->tibial[2] > 0.95, "tibial_axis should point up: %.3f", c->tibial[2]);
  CHECK(c->ankle_c[2] > 40 && c->ankle_c[2] < 90, "ankle.point height %.1f mm is not at the talus", c->ankle_c[2]);
}

static void check_subphases(yaml_node_t *root, ctx_t *c) {
  static const char *const want[NSUB] = {"initial_contact", "heel_strike", "midstance",
                                         "forefoot_contact", "push_off", "toe_off"};
  yaml_node_t *s = get(root, "subphases");
  CHECK(seq_len(s) == NSUB, "expected %d subphases, found %d", NSUB, seq_len(s));
  double last = -1;
  for (int i = 0; i < NSUB && seq_len(s) == NSUB; i++) {
    yaml_node_t *e = item(s, i);
    snprintf(c->sub[i], sizeof(c->sub[i]), "%s", str(get(e, "name")));
    CHECK(!strcmp(c->sub[i], want[i]), "subphase %d is '%s', expected %s", i, c->sub[i], want[i]);
    double pct = num(get(e, "stance_pct"), "stance_pct");
    CHECK(pct >= 0 && pct <= 100 && pct > last, "%s: stance_pct %.2f out of order or range", c->sub[i], pct);
    last = pct;
    c->ankle_deg[i] = num(get(e, "ankle_deg"), "ankle_deg");
    c->toe_deg[i] = num(get(e, "toe_turn_deg"), "toe_turn_deg");
    /* walking ankle angles stay within +-30 deg; Table 1's inclinations within +-25 deg */
    CHECK(fabs(c->ankle_deg[i]) < 30 && fabs(c->toe_deg[i]) < 25, "%s: angles out of range", c->sub[i]);
    num(get(e, "time_s"), "time_s");
    num(get(e, "subtalar_deg"), "subtalar_deg");
    num(get(e, "mtp_deg"), "mtp_deg");
    CHECK(*str(get(e, "source")), "%s: no source", c->sub[i]);
  }
}

/* the MTP axis of toe `bone` from foot.yaml's positioning (0 if it has none) */
static int mtp_axis(const ctx_t *c, const char *bone, double p[3], double a[3]) {
  const ff_foot *f = c->foot;
  for (int k = 0; k < f->pos.nmtp; k++)
    if (!strcmp(f->bone[f->pos.mtp_toe[k]].name, bone)) {
      memcpy(p, f->pos.mtp[k].point, sizeof(double) * 3);
      memcpy(a, f->pos.mtp[k].axis, sizeof(double) * 3);
      return 1;
    }
  return 0;
}

typedef struct {
  int n, first_foot, wrap;
  double p[MAXP][3];
  char body[MAXP][32];
} path_t;

static void read_path(yaml_node_t *t, const char *name, const ctx_t *c, path_t *P) {
  yaml_node_t *path = get(t, "path");
  P->n = seq_len(path);
  P->first_foot = -1;
  CHECK(P->n >= 2 && P->n <= MAXP, "%s: path of %d points", name, P->n);
  if (P->n < 2 || P->n > MAXP) P->n = 0;
  for (int i = 0; i < P->n; i++) {
    yaml_node_t *e = item(path, i);
    vec3(get(e, "point"), P->p[i], "path point");
    snprintf(P->body[i], sizeof(P->body[i]), "%s", str(get(e, "body")));
    int shank = !strcmp(P->body[i], "shank");
    if (!shank && P->first_foot < 0) P->first_foot = i;
    CHECK(shank == (P->first_foot < 0), "%s: point %d: shank points must come first, foot points after", name, i);
    if (shank) continue;
    int b = bone_index(P->body[i]);
    CHECK(b >= 0 && ff_foot_find_bone(c->foot, P->body[i]) >= 0, "%s: point %d on unknown body '%s'", name, i,
          P->body[i]);
    if (b < 0) continue;
    double d = geo_grid_dist(&c->grid[b], P->p[i], 50.0);
    CHECK(d <= TOL_SURFACE, "%s: point %d is %.1f mm from the %s surface (tolerance %.0f)", name, i, d, P->body[i],
          TOL_SURFACE);
  }
  CHECK(P->first_foot >= 1, "%s: the path must run from the shank onto the foot", name);
}

/* the path in subphase s: shank points about the ankle axis, toe points about their MTP axes */
static void pose(const ctx_t *c, const path_t *P, int s, double q[MAXP][3]) {
  for (int i = 0; i < P->n; i++) {
    memcpy(q[i], P->p[i], sizeof(double) * 3);
    double mp[3], ma[3];
    if (!strcmp(P->body[i], "shank")) turn(c->ankle_c, c->ankle_a, c->ankle_deg[s], q[i]);
    else if (c->toe_deg[s] != 0 && mtp_axis(c, P->body[i], mp, ma)) turn(mp, ma, c->toe_deg[s], q[i]);
  }
}

/* what anatomy expects of the insertion's last segment u (foot frame) */
static void plausible(const char *name, const char *sub, const double u[3]) {
  int ok = 1;
  if (!strcmp(name, "TA")) ok = u[2] > 0.5 && u[0] < 0;            /* up the front of the ankle */
  else if (!strcmp(name, "TS")) ok = u[2] > 0.85;                  /* up the back of the shank */
  else if (!strcmp(name, "PT")) ok = u[2] > 0.5;                   /* up the front, laterally */
  else if (!strcmp(name, "TP")) ok = u[0] < -0.5 && u[2] > 0;      /* back and up to the malleolus */
  else if (!strcmp(name, "PB")) ok = u[0] < -0.5 && u[2] > 0;      /* back and up to the fibula */
  else if (!strcmp(name, "PL")) ok = u[1] < -0.5 && u[0] < 0;      /* across the sole to the cuboid */
  else ok = u[0] < -0.85;                                          /* EHL, EDL, FHL, FDL: back along the toe */
  CHECK(ok, "%s, %s: implausible insertion direction (%.3f, %.3f, %.3f)", name, sub, u[0], u[1], u[2]);
}

static void check_directions(yaml_node_t *t, const char *name, const ctx_t *c, const path_t *P) {
  yaml_node_t *dirs = get(t, "direction_at_subphase");
  CHECK(seq_len(dirs) == NSUB, "%s: expected %d direction_at_subphase entries", name, NSUB);
  if (seq_len(dirs) != NSUB || P->n < 2 || P->first_foot < 1) return;
  for (int s = 0; s < NSUB; s++) {
    yaml_node_t *e = item(dirs, s);
    CHECK(!strcmp(str(get(e, "subphase")), c->sub[s]), "%s: direction %d is for '%s'", name, s, str(get(e, "subphase")));
    double q[MAXP][3], u[3], leg[3];
    pose(c, P, s, q);
    unit_to(q[P->n - 1], q[P->n - 2], u);
    unit_to(q[P->first_foot], q[P->first_foot - 1], leg);
    char what[96];
    snprintf(what, sizeof(what), "%s %s insertion", name, c->sub[s]);
    near_check(u, get(e, "insertion"), what);
    snprintf(what, sizeof(what), "%s %s leg_side", name, c->sub[s]);
    near_check(leg, get(e, "leg_side"), what);
    plausible(name, c->sub[s], u);
    CHECK(leg[2] > 0.5, "%s, %s: the leg-side segment should rise to the shank (z %.3f)", name, c->sub[s], leg[2]);
    if (P->wrap > 0) {
      int k = P->wrap;
      double a[3], b[3], w[3];
      unit_to(q[k], q[k - 1], a);
      unit_to(q[k], q[k + 1], b);
      for (int i = 0; i < 3; i++) w[i] = a[i] + b[i];
      snprintf(what, sizeof(what), "%s %s wrap", name, c->sub[s]);
      near_check(w, get(e, "wrap_per_unit_tension"), what);
      /* the tendon bends round the back of the malleoli onto the foot: it presses its pulley
       * forward and up, into the bend */
      CHECK(w[0] > 0 && w[2] > 0, "%s, %s: wrap resultant (%.3f, %.3f, %.3f) not forward and up", name, c->sub[s],
            w[0], w[1], w[2]);
    }
  }
}

static void check_tendon(yaml_node_t *t, const char *name, const char *pulley, const ctx_t *c) {
  CHECK(!strcmp(str(get(t, "insertion")), name), "%s: insertion region '%s', expected %s", name,
        str(get(t, "insertion")), name);
  CHECK(*str(get(t, "muscle")), "%s: no muscle", name);
  int reg = ff_foot_find_region(c->foot, str(get(t, "insertion")));
  CHECK(reg >= 0, "%s: insertion region '%s' is not in foot.yaml", name, str(get(t, "insertion")));
  path_t P;
  read_path(t, name, c, &P);
  if (reg >= 0 && P.n >= 2) {
    const ff_foot_region *R = &c->foot->region[reg];
    int on = 0;
    for (int k = 0; k < R->npart; k++) on |= !strcmp(c->foot->bone[R->part[k].bone].name, P.body[P.n - 1]);
    CHECK(on, "%s: the insertion lies on %s, not on a bone of region %s", name, P.body[P.n - 1], name);
  }
  yaml_node_t *pl = get(t, "pulley");
  P.wrap = -1;
  if (!pulley) {
    CHECK(pl && pl->type == YAML_SCALAR_NODE && !strcmp(str(pl), "null"), "%s: pulley must be null", name);
  } else {
    CHECK(!strcmp(str(get(pl, "region")), pulley), "%s: pulley '%s', expected %s", name, str(get(pl, "region")),
          pulley);
    CHECK(ff_foot_find_region(c->foot, pulley) >= 0, "%s: region %s not in foot.yaml", name, pulley);
    int k = (int)num(get(pl, "index"), "pulley.index");
    int ok = k >= 1 && k <= P.n - 2;
    CHECK(ok, "%s: pulley index %d outside 1..%d", name, k, P.n - 2);
    if (ok) {
      CHECK(!strcmp(P.body[k], "calcaneus") && !strcmp(P.body[k - 1], "shank"),
            "%s: the wrap point must be on the calcaneus after a shank point (%s, %s)", name, P.body[k - 1], P.body[k]);
      P.wrap = k;
    }
  }
  check_directions(t, name, c, &P);
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[4200];
  ff_ctx fctx;
  ff_ctx_init(&fctx);
  ff_foot foot;
  ctx_t c;
  memset(&c, 0, sizeof(c));
  snprintf(path, sizeof(path), "%.4000s/meshes/foot.yaml", src);
  if (ff_foot_read(path, &foot, &fctx)) {
    fprintf(stderr, "test_foot_tendons: %s\n", fctx.err_msg);
    return 1;
  }
  c.foot = &foot;
  for (int b = 0; b < GEO_NBONE; b++) {
    int fb = ff_foot_find_bone(&foot, geo_bone_names[b]);
    if (fb < 0 || geo_read_obj(foot.bone[fb].file, &c.mesh[b])) {
      fprintf(stderr, "test_foot_tendons: no surface for %s\n", geo_bone_names[b]);
      return 1;
    }
    geo_grid_build(&c.mesh[b], 4.0, &c.grid[b]);
  }
  snprintf(path, sizeof(path), "%.4000s/meshes/tendons.yaml", src);
  FILE *fp = fopen(path, "rb");
  yaml_parser_t parser;
  yaml_parser_initialize(&parser);
  if (fp) yaml_parser_set_input_file(&parser, fp);
  if (!fp || !yaml_parser_load(&parser, &doc) || !yaml_document_get_root_node(&doc)) {
    fprintf(stderr, "test_foot_tendons: cannot read %s (line %zu: %s)\n", path, parser.problem_mark.line + 1,
            parser.problem ? parser.problem : "no document");
    return 1;
  }
  fclose(fp);
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  check_header(root, &c);
  check_subphases(root, &c);
  static const char *const names[10] = {"TA", "EHL", "EDL", "PT", "TS", "TP", "FHL", "FDL", "PL", "PB"};
  static const char *const pulleys[10] = {NULL, NULL, NULL, NULL, NULL, "medial_pulley", "medial_pulley",
                                          "medial_pulley", "lateral_pulley", "lateral_pulley"};
  yaml_node_t *ts = get(root, "tendons");
  CHECK(seq_len(ts) == 10, "expected the 10 tendons of Table 2 that gait2392 has, found %d", seq_len(ts));
  for (int i = 0; i < 10 && seq_len(ts) == 10; i++) {
    yaml_node_t *t = item(ts, i);
    CHECK(!strcmp(str(get(t, "name")), names[i]), "tendon %d is '%s', expected %s", i, str(get(t, "name")), names[i]);
    check_tendon(t, names[i], pulleys[i], &c);
  }
  yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  for (int b = 0; b < GEO_NBONE; b++) {
    geo_grid_free(&c.grid[b]);
    geo_free(&c.mesh[b]);
  }
  ff_foot_free(&foot);
  if (fails) fprintf(stderr, "test_foot_tendons: %d check(s) failed\n", fails);
  return fails != 0;
}
