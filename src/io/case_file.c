/* Reader of case files (cases/<name>.yaml, format footfe-case-1, docs/cases.md) and their check
 * against the model file and the tendon file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/case.h"
#include "footfe/solver.h"
#include "io/yaml_read.h"

void ff_case_init(ff_case *c) {
  memset(c, 0, sizeof(*c));
  c->h = FF_MESH_DEFAULT_H;
  c->rod_patch = FF_CASE_ROD_PATCH;
  c->body_weight = 600.0;
  c->pivot = FF_PIVOT_HEEL;
  c->hold_ankle = FF_HOLD_ROTATION | FF_HOLD_HORIZONTAL;
  c->method = FF_METHOD_BFGS;
  c->path_rounds = FF_CASE_PATH_ROUNDS;
  c->elastic_slip = FF_CASE_ELASTIC_SLIP;
  c->touch_within = FF_CASE_TOUCH_WITHIN;
  c->tol_force_path = FF_CASE_TOL_FORCE_PATH;
  c->max_distortion = FF_CASE_MAX_DISTORTION;
}

void ff_case_free(ff_case *c) {
  if (!c) return;
  char *s[] = {c->path, c->name, c->description, c->model, c->tissues, c->tendons, c->position_source, c->shank_source};
  for (size_t i = 0; i < sizeof(s) / sizeof(s[0]); i++) free(s[i]);
  for (int i = 0; i < c->nload; i++) {
    ff_case_load *l = &c->load[i];
    free(l->name);
    free(l->region);
    free(l->region_to);
    free(l->tendon);
    free(l->source);
  }
  free(c->load);
  free(c->subphase);
  ff_surgery_free(&c->surgery);
  memset(c, 0, sizeof(*c));
}

static int copy_string(ff_yaml *y, const yaml_node_t *n, const char *what, char **out) {
  const char *s = NULL;
  int err = ff_yaml_string(y, n, what, &s);
  return err ? err : ff_strdup(s, out, y->ctx);
}

/* A number in [lo, hi] (what names it in the message). */
static int number_in(ff_yaml *y, const yaml_node_t *n, const char *what, double lo, double hi, int open_lo,
                     double *out) {
  int err = ff_yaml_double(y, n, what, out);
  if (err) return err;
  if (*out < lo || *out > hi || (open_lo && *out == lo)) {
    char range[96];
    if (isinf(hi)) snprintf(range, sizeof(range), "%s %g", open_lo ? ">" : ">=", lo);
    else snprintf(range, sizeof(range), "in %s%g, %g]", open_lo ? "(" : "[", lo, hi);
    return ff_yaml_error(y, n, "%s must be %s, found %g", what, range, *out);
  }
  return FF_OK;
}

static int read_units(ff_yaml *y, const yaml_node_t *n) {
  static const char *const keys[] = {"length", "force", "stress", "time", "angle", NULL};
  static const char *const want[] = {"mm", "N", "MPa", "s", "deg"};
  yaml_node_t *v[5];
  int err = ff_yaml_map(y, n, "the units", keys, v);
  if (err) return err;
  for (int k = 0; k < 5; k++)
    if (v[k] && !ff_yaml_is(v[k], want[k]))
      return ff_yaml_error(y, v[k], "footfe reads cases in mm, N, MPa, s and deg only: %s must be %s", keys[k],
                           want[k]);
  return FF_OK;
}

static int read_position(ff_yaml *y, const yaml_node_t *n, ff_case *c) {
  static const char *const keys[] = {"inclination_deg", "pivot", "toes", "source", NULL};
  yaml_node_t *v[4];
  int err;
  if ((err = ff_yaml_map(y, n, "the position", keys, v))) return err;
  if ((err = ff_yaml_required(y, n, v[0], "inclination_deg", "the position"))) return err;
  if ((err = number_in(y, v[0], "the inclination (deg, + heel down)", -45, 45, 0, &c->inclination_deg))) return err;
  c->pivot = c->inclination_deg >= 0 ? FF_PIVOT_HEEL : FF_PIVOT_FOREFOOT; /* unless given */
  if (v[1]) {
    if (ff_yaml_is(v[1], "heel")) c->pivot = FF_PIVOT_HEEL;
    else if (ff_yaml_is(v[1], "forefoot")) c->pivot = FF_PIVOT_FOREFOOT;
    else if (ff_yaml_is(v[1], "ankle")) c->pivot = FF_PIVOT_ANKLE;
    else return ff_yaml_error(y, v[1], "expected the pivot: heel, forefoot or ankle");
  }
  if (v[2]) {
    if (ff_yaml_is(v[2], "aligned_with_metatarsals")) c->toes_flat = 0;
    else if (ff_yaml_is(v[2], "flat_on_ground")) c->toes_flat = 1;
    else return ff_yaml_error(y, v[2], "expected the toes: aligned_with_metatarsals or flat_on_ground");
  }
  if (v[3] && (err = copy_string(y, v[3], "the position's source", &c->position_source))) return err;
  return FF_OK;
}

static int read_shank(ff_yaml *y, const yaml_node_t *n, ff_case *c) {
  static const char *const keys[] = {"ankle_deg", "source", NULL};
  yaml_node_t *v[2];
  int err;
  if ((err = ff_yaml_map(y, n, "the shank", keys, v))) return err;
  if ((err = ff_yaml_required(y, n, v[0], "ankle_deg", "the shank"))) return err;
  if ((err = number_in(y, v[0], "the ankle angle (deg, + dorsiflexion)", -60, 60, 0, &c->ankle_deg))) return err;
  if (v[1] && (err = copy_string(y, v[1], "the shank's source", &c->shank_source))) return err;
  return FF_OK;
}

static int read_ground(ff_yaml *y, const yaml_node_t *n, ff_case *c) {
  static const char *const keys[] = {"friction", "kappa", "gap_tol", "source", "friction_path", "friction_start",
                                     "elastic_slip", "touch_within", "friction_tol", NULL};
  yaml_node_t *v[9];
  int err;
  if ((err = ff_yaml_map(y, n, "the ground", keys, v))) return err;
  if ((err = ff_yaml_required(y, n, v[0], "friction", "the ground"))) return err;
  if ((err = number_in(y, v[0], "the friction coefficient", 0, 10, 0, &c->mu))) return err;
  if (v[1] && (err = number_in(y, v[1], "the penalty factor kappa", 0, INFINITY, 1, &c->kappa))) return err;
  if (v[2] && (err = number_in(y, v[2], "the gap tolerance (mm)", 0, INFINITY, 1, &c->gap_tol))) return err;
  if (v[8] && (err = number_in(y, v[8], "the friction tolerance (share of the normal force)", 0, 0.5, 1,
                               &c->friction_tol)))
    return err;
  if (v[6] && (err = number_in(y, v[6], "the elastic slip (mm)", 0, 5, 1, &c->elastic_slip))) return err;
  if (v[7] && (err = number_in(y, v[7], "the first contact's reach touch_within (mm)", 0, 5, 0, &c->touch_within)))
    return err;
  if (v[4]) {
    if (ff_yaml_is(v[4], "ramp")) c->friction_release = 0;
    else if (ff_yaml_is(v[4], "release")) c->friction_release = 1;
    else return ff_yaml_error(y, v[4], "expected the friction path: ramp (friction along the load ramp) or release (the skin sticking through the ramp, friction released at the full load)");
  }
  if (v[5]) {
    if (ff_yaml_is(v[5], "coulomb")) c->friction_start_stick = 0;
    else if (ff_yaml_is(v[5], "stick")) c->friction_start_stick = 1;
    else return ff_yaml_error(y, v[5], "expected how each increment's friction starts: coulomb (Coulomb's bounds from its first round) or stick (its first round sticking, the bounds from the second)");
  }
  return FF_OK;
}

static int read_ankle(ff_yaml *y, const yaml_node_t *n, ff_case *c) {
  static const char *const keys[] = {"hold", "stiffness", NULL};
  yaml_node_t *v[2];
  int err;
  if ((err = ff_yaml_map(y, n, "the ankle", keys, v))) return err;
  if (v[0]) {
    c->hold_ankle = 0;
    if (ff_yaml_is(v[0], "none")) {
    } else if (v[0]->type == YAML_SEQUENCE_NODE || v[0]->type == YAML_SCALAR_NODE) {
      int k = v[0]->type == YAML_SEQUENCE_NODE ? ff_yaml_len(v[0]) : 1;
      for (int i = 0; i < k; i++) {
        yaml_node_t *e = v[0]->type == YAML_SEQUENCE_NODE ? ff_yaml_at(y, v[0], i) : v[0];
        if (ff_yaml_is(e, "rotation")) c->hold_ankle |= FF_HOLD_ROTATION;
        else if (ff_yaml_is(e, "horizontal")) c->hold_ankle |= FF_HOLD_HORIZONTAL;
        else if (ff_yaml_is(e, "vertical")) c->hold_ankle |= FF_HOLD_VERTICAL;
        else return ff_yaml_error(y, e, "expected what the ankle holds: rotation, horizontal, vertical, a list of them or none");
      }
    } else {
      return ff_yaml_error(y, v[0], "expected what the ankle holds: rotation, horizontal, vertical, a list of them or none");
    }
  }
  if (v[1] && (err = number_in(y, v[1], "the ankle's rotational stiffness (N mm/rad)", 0, INFINITY, 1, &c->ankle_stiffness)))
    return err;
  return FF_OK;
}

static int read_solver(ff_yaml *y, const yaml_node_t *n, ff_case *c) {
  static const char *const keys[] = {"method",         "tol_force",      "tol_energy",  "dt0",
                                     "dtmin",          "dtmax",          "max_increments", "max_iterations",
                                     "path_rounds",    "tol_force_path", "max_distortion", NULL};
  yaml_node_t *v[11];
  int err;
  if ((err = ff_yaml_map(y, n, "the solver controls", keys, v))) return err;
  if (v[0]) {
    if (ff_yaml_is(v[0], "bfgs")) c->method = FF_METHOD_BFGS;
    else if (ff_yaml_is(v[0], "newton")) c->method = FF_METHOD_NEWTON;
    else return ff_yaml_error(y, v[0], "expected the method: bfgs or newton");
  }
  if (v[1] && (err = number_in(y, v[1], "tol_force", 0, 1, 1, &c->tol_force))) return err;
  if (v[2] && (err = number_in(y, v[2], "tol_energy", 0, 1, 1, &c->tol_energy))) return err;
  if (v[3] && (err = number_in(y, v[3], "dt0", 0, 1, 1, &c->dt0))) return err;
  if (v[4] && (err = number_in(y, v[4], "dtmin", 0, 1, 1, &c->dtmin))) return err;
  if (v[5] && (err = number_in(y, v[5], "dtmax", 0, 1, 1, &c->dtmax))) return err;
  if (v[6] && (err = ff_yaml_int(y, v[6], "max_increments", 1, &c->max_increments))) return err;
  if (v[7] && (err = ff_yaml_int(y, v[7], "max_iterations", 1, &c->max_iterations))) return err;
  if (v[8] && (err = ff_yaml_int(y, v[8], "path_rounds (0: every round the contact asks for)", 0, &c->path_rounds)))
    return err;
  if (v[9] && (err = number_in(y, v[9], "tol_force_path", 0, 1, 1, &c->tol_force_path))) return err;
  if (v[10] && (err = number_in(y, v[10], "max_distortion (0: off)", 0, 1, 0, &c->max_distortion))) return err;
  if (c->dtmin > 0 && c->dt0 > 0 && c->dtmin > c->dt0)
    return ff_yaml_error(y, v[4], "dtmin %g is larger than dt0 %g", c->dtmin, c->dt0);
  return FF_OK;
}

static int read_direction(ff_yaml *y, const yaml_node_t *n, ff_case_load *l) {
  if (n->type == YAML_SEQUENCE_NODE) {
    int err = ff_yaml_vec(y, n, "the direction", 3, l->vector);
    if (err) return err;
    double len = sqrt(l->vector[0] * l->vector[0] + l->vector[1] * l->vector[1] + l->vector[2] * l->vector[2]);
    if (!(len > 1e-12)) return ff_yaml_error(y, n, "the direction [%g, %g, %g] is the zero vector", l->vector[0], l->vector[1], l->vector[2]);
    for (int i = 0; i < 3; i++) l->vector[i] /= len;
    l->direction = FF_DIRECTION_VECTOR;
    return FF_OK;
  }
  if (ff_yaml_is(n, "tendon")) l->direction = FF_DIRECTION_TENDON;
  else if (ff_yaml_is(n, "tibial_axis")) l->direction = FF_DIRECTION_TIBIAL_AXIS;
  else if (ff_yaml_is(n, "pulley")) l->direction = FF_DIRECTION_PULLEY;
  else if (ff_yaml_is(n, "pair")) l->direction = FF_DIRECTION_PAIR;
  else return ff_yaml_error(y, n, "expected the direction: tendon, tibial_axis, pulley, pair or a vector [x, y, z]");
  return FF_OK;
}

static int read_split(ff_yaml *y, const yaml_node_t *n, ff_case_load *l) {
  if (ff_yaml_is(n, "area")) l->split = FF_SPLIT_AREA;
  else if (ff_yaml_is(n, "nodes")) l->split = FF_SPLIT_NODES;
  else if (n->type == YAML_MAPPING_NODE) {
    static const char *const keys[] = {"parts", NULL};
    yaml_node_t *v[1];
    int err = ff_yaml_map(y, n, "the split", keys, v);
    if (err) return err;
    if ((err = ff_yaml_required(y, n, v[0], "parts", "the split"))) return err;
    if ((err = ff_yaml_int(y, v[0], "the number of parts", 1, &l->parts))) return err;
    l->split = FF_SPLIT_PARTS;
  } else {
    return ff_yaml_error(y, n, "expected the split: area, nodes or {parts: N}");
  }
  return FF_OK;
}

static int read_load(ff_yaml *y, const yaml_node_t *n, ff_case *c, ff_case_load *l) {
  static const char *const keys[] = {"load", "force", "region", "to", "direction", "tendon", "split", "source", NULL};
  yaml_node_t *v[8];
  int err;
  l->line = (int)n->start_mark.line + 1;
  l->col = (int)n->start_mark.column + 1;
  if ((err = ff_yaml_map(y, n, "a load", keys, v))) return err;
  const char *req[] = {"load", "force", "region", "direction"};
  const int ri[] = {0, 1, 2, 4};
  for (int k = 0; k < 4; k++)
    if ((err = ff_yaml_required(y, n, v[ri[k]], req[k], "a load"))) return err;
  if ((err = copy_string(y, v[0], "the load's name", &l->name))) return err;
  for (int i = 0; i < c->nload - 1; i++)
    if (!strcmp(c->load[i].name, l->name)) return ff_yaml_error(y, v[0], "duplicate load '%s'", l->name);
  if ((err = number_in(y, v[1], "the force (N)", 0, INFINITY, 1, &l->force))) return err;
  if ((err = copy_string(y, v[2], "the region", &l->region))) return err;
  l->region_line = (int)v[2]->start_mark.line + 1;
  l->region_col = (int)v[2]->start_mark.column + 1;
  if ((err = read_direction(y, v[4], l))) return err;
  if (v[3] && (err = copy_string(y, v[3], "the second region of the pair", &l->region_to))) return err;
  if (l->direction == FF_DIRECTION_PAIR && !l->region_to)
    return ff_yaml_error(y, n, "a pair load needs 'to': the region its equal and opposite force acts on");
  if (l->direction != FF_DIRECTION_PAIR && l->region_to)
    return ff_yaml_error(y, v[3], "'to' is for pair loads only (direction: pair)");
  if (v[5]) {
    if (l->direction != FF_DIRECTION_TENDON) return ff_yaml_error(y, v[5], "'tendon' is for direction: tendon only");
    if ((err = copy_string(y, v[5], "the tendon", &l->tendon))) return err;
  } else if (l->direction == FF_DIRECTION_TENDON && (err = ff_strdup(l->name, &l->tendon, y->ctx))) {
    return err;
  }
  l->split = l->direction == FF_DIRECTION_TIBIAL_AXIS ? FF_SPLIT_AREA : FF_SPLIT_NODES;
  if (v[6] && (err = read_split(y, v[6], l))) return err;
  if (v[7] && (err = copy_string(y, v[7], "the load's source", &l->source))) return err;
  return FF_OK;
}

/* One entry of `surgery:` (docs/surgery.md): a map whose kind key names the operation. */
static int read_surgery_op(ff_yaml *y, const yaml_node_t *n, ff_case *c) {
  enum { K_REMOVE_BONE, K_REMOVE_LIGAMENT, K_CUT, K_FUSE, K_SCALE, K_REATTACH, K_DROP_LOAD, K_RODS, K_FACTOR, K_BONE,
         K_BUNDLE, K_BOX, K_BALL, K_REGION, K_NOTE, NK };
  static const char *const keys[] = {"remove_bone", "remove_ligament", "cut",  "fuse", "scale",  "reattach",
                                     "drop_load",   "rods",            "factor", "bone", "bundle", "box",
                                     "ball",        "region",          "note", NULL};
  /* the keys each kind takes besides its own (and note) */
  static const unsigned extra[FF_SURGERY_NKIND] = {
      0, 1u << K_RODS, 0, 0, (1u << K_FACTOR) | (1u << K_BONE) | (1u << K_BUNDLE) | (1u << K_BOX) | (1u << K_BALL),
      1u << K_REGION, 0};
  int err = FF_OK, kind = -1;
  yaml_node_t *v[NK];
  char origin[4200];
  FF_TRY(ff_yaml_map(y, n, "a surgery operation", keys, v));
  for (int k = 0; k < FF_SURGERY_NKIND; k++)
    if (v[k]) {
      if (kind >= 0) FF_YAML_FAIL(y, v[k], "one operation per entry: '%s' and '%s' are both here", keys[kind], keys[k]);
      kind = k;
    }
  if (kind < 0)
    FF_YAML_FAIL(y, n, "a surgery operation needs one of remove_bone, remove_ligament, cut, fuse, scale, reattach, drop_load");
  for (int k = FF_SURGERY_NKIND; k < K_NOTE; k++)
    if (v[k] && !(extra[kind] & (1u << k))) FF_YAML_FAIL(y, v[k], "'%s' does not go with %s", keys[k], keys[kind]);
  ff_surgery_op *op = ff_surgery_add(&c->surgery, (ff_surgery_kind)kind, y->ctx);
  if (!op) return FF_ERR_MEMORY;
  snprintf(origin, sizeof(origin), "%s:%d:%d", y->path, (int)n->start_mark.line + 1, (int)n->start_mark.column + 1);
  FF_TRY(ff_strdup(origin, &op->origin, y->ctx));
  if (v[K_NOTE]) FF_TRY(copy_string(y, v[K_NOTE], "the note", &op->note));
  switch ((ff_surgery_kind)kind) {
    case FF_SURGERY_REMOVE_BONE:
    case FF_SURGERY_DROP_LOAD: FF_TRY(copy_string(y, v[kind], kind == K_DROP_LOAD ? "the load" : "the bone", &op->name)); break;
    case FF_SURGERY_REMOVE_LIGAMENT:
      FF_TRY(copy_string(y, v[kind], "the bundle", &op->name));
      if (v[K_RODS]) {
        FF_TRY(ff_yaml_want(y, v[K_RODS], YAML_SEQUENCE_NODE, "'rods' as a list of rod numbers"));
        int m = ff_yaml_len(v[K_RODS]);
        if (m == 0) FF_YAML_FAIL(y, v[K_RODS], "'rods' lists no rod (leave it out to remove the whole bundle)");
        FF_CALLOC(y->ctx, op->rods, m);
        for (int i = 0; i < m; i++) {
          FF_TRY(ff_yaml_int(y, ff_yaml_at(y, v[K_RODS], i), "a rod number", 1, &op->rods[i]));
          op->nrods++;
        }
      }
      break;
    case FF_SURGERY_CUT: {
      static const char *const ck[] = {"point", "normal", "bones", NULL};
      yaml_node_t *cv[3];
      FF_TRY(ff_yaml_map(y, v[K_CUT], "the cut", ck, cv));
      FF_TRY(ff_yaml_required(y, v[K_CUT], cv[0], "point", "the cut"));
      FF_TRY(ff_yaml_required(y, v[K_CUT], cv[1], "normal", "the cut"));
      FF_TRY(ff_yaml_vec(y, cv[0], "the cut's point (mm)", 3, op->point));
      FF_TRY(ff_yaml_vec(y, cv[1], "the cut's normal (towards the part removed)", 3, op->normal));
      if (op->normal[0] == 0 && op->normal[1] == 0 && op->normal[2] == 0)
        FF_YAML_FAIL(y, cv[1], "the cut's normal is zero");
      if (cv[2]) {
        FF_TRY(ff_yaml_want(y, cv[2], YAML_SEQUENCE_NODE, "'bones' as a list of the bones the plane cuts"));
        int m = ff_yaml_len(cv[2]);
        if (m == 0) FF_YAML_FAIL(y, cv[2], "'bones' lists no bone (leave it out to cut every bone)");
        FF_CALLOC(y->ctx, op->bones, m);
        for (int i = 0; i < m; i++) {
          FF_TRY(copy_string(y, ff_yaml_at(y, cv[2], i), "a bone", &op->bones[i]));
          op->nbones++;
        }
      }
      break;
    }
    case FF_SURGERY_FUSE:
      FF_TRY(ff_yaml_want(y, v[K_FUSE], YAML_SEQUENCE_NODE, "'fuse' as a list of two bones"));
      if (ff_yaml_len(v[K_FUSE]) != 2)
        FF_YAML_FAIL(y, v[K_FUSE], "'fuse' takes two bones, found %d", ff_yaml_len(v[K_FUSE]));
      FF_TRY(copy_string(y, ff_yaml_at(y, v[K_FUSE], 0), "a bone", &op->name));
      FF_TRY(copy_string(y, ff_yaml_at(y, v[K_FUSE], 1), "a bone", &op->name2));
      if (!strcmp(op->name, op->name2)) FF_YAML_FAIL(y, v[K_FUSE], "'fuse' takes two different bones");
      break;
    case FF_SURGERY_SCALE: {
      FF_TRY(copy_string(y, v[K_SCALE], "the tissue", &op->name));
      FF_TRY(ff_yaml_required(y, n, v[K_FACTOR], "factor", "a scale"));
      FF_TRY(number_in(y, v[K_FACTOR], "the factor", 0, INFINITY, 1, &op->factor));
      int nw = !!v[K_BONE] + !!v[K_BUNDLE] + !!v[K_BOX] + !!v[K_BALL];
      if (nw > 1) FF_YAML_FAIL(y, n, "a scale acts at one of bone, bundle, box or ball (or, with none, everywhere)");
      if (v[K_BONE]) op->where = FF_WHERE_BONE, err = copy_string(y, v[K_BONE], "the bone", &op->where_name);
      if (v[K_BUNDLE]) op->where = FF_WHERE_BUNDLE, err = copy_string(y, v[K_BUNDLE], "the bundle", &op->where_name);
      FF_TRY(err);
      if (v[K_BOX]) {
        op->where = FF_WHERE_BOX;
        FF_TRY(ff_yaml_want(y, v[K_BOX], YAML_SEQUENCE_NODE, "'box' as two corners [[x, y, z], [x, y, z]]"));
        if (ff_yaml_len(v[K_BOX]) != 2) FF_YAML_FAIL(y, v[K_BOX], "'box' takes two corners, found %d", ff_yaml_len(v[K_BOX]));
        FF_TRY(ff_yaml_vec(y, ff_yaml_at(y, v[K_BOX], 0), "a corner (mm)", 3, op->box));
        FF_TRY(ff_yaml_vec(y, ff_yaml_at(y, v[K_BOX], 1), "a corner (mm)", 3, op->box + 3));
        for (int d = 0; d < 3; d++)
          if (!(op->box[d] < op->box[3 + d])) FF_YAML_FAIL(y, v[K_BOX], "the box's first corner must be below its second in x, y and z");
      }
      if (v[K_BALL]) {
        static const char *const bk[] = {"at", "radius", NULL};
        yaml_node_t *bv[2];
        op->where = FF_WHERE_BALL;
        FF_TRY(ff_yaml_map(y, v[K_BALL], "the ball", bk, bv));
        FF_TRY(ff_yaml_required(y, v[K_BALL], bv[0], "at", "the ball"));
        FF_TRY(ff_yaml_required(y, v[K_BALL], bv[1], "radius", "the ball"));
        FF_TRY(ff_yaml_vec(y, bv[0], "the ball's centre (mm)", 3, op->at));
        FF_TRY(number_in(y, bv[1], "the ball's radius (mm)", 0, 1e4, 1, &op->radius));
      }
      break;
    }
    case FF_SURGERY_REATTACH:
      FF_TRY(copy_string(y, v[K_REATTACH], "the load", &op->name));
      FF_TRY(ff_yaml_required(y, n, v[K_REGION], "region", "a reattach"));
      FF_TRY(copy_string(y, v[K_REGION], "the region", &op->name2));
      break;
    case FF_SURGERY_NKIND: break;
  }
cleanup:
  return err;
}

static int read_file_key(ff_yaml *y, const yaml_node_t *n, const char *what, char **out) {
  const char *s = NULL;
  int err = ff_yaml_string(y, n, what, &s);
  return err ? err : ff_yaml_resolve(y, s, out);
}

int ff_case_read(const char *path, ff_case *c, ff_ctx *ctx) {
  int err = FF_OK;
  ff_yaml y;
  yaml_node_t *root = NULL, *v[18];
  const char *s = NULL;
  static const char *const keys[] = {"format", "units",  "name",   "description", "model",  "tissues",
                                     "tendons", "mesh",  "body_weight", "timing", "position", "shank",
                                     "ground",  "ankle", "loads",  "solver",      "subphase", "surgery", NULL};
  ff_case_init(c);
  FF_TRY(ff_yaml_open(&y, path, &root, ctx));
  FF_TRY(ff_strdup(path, &c->path, ctx));
  FF_TRY(ff_yaml_map(&y, root, "the case file", keys, v));
  FF_TRY(ff_yaml_required(&y, root, v[0], "format", "the case file"));
  FF_TRY(ff_yaml_string(&y, v[0], "the format", &s));
  if (strcmp(s, "footfe-case-1")) FF_TRY(ff_yaml_error(&y, v[0], "unknown format '%s' (expected footfe-case-1)", s));
  if (v[1]) FF_TRY(read_units(&y, v[1]));
  const char *req[] = {"name", "model", "position", "ground", "loads"};
  const int ri[] = {2, 4, 10, 12, 14};
  for (int k = 0; k < 5; k++) FF_TRY(ff_yaml_required(&y, root, v[ri[k]], req[k], "the case file"));
  FF_TRY(copy_string(&y, v[2], "the case's name", &c->name));
  if (v[3]) FF_TRY(copy_string(&y, v[3], "the description", &c->description));
  FF_TRY(read_file_key(&y, v[4], "the model file", &c->model));
  if (v[5]) FF_TRY(read_file_key(&y, v[5], "the tissue file", &c->tissues));
  if (v[6]) FF_TRY(read_file_key(&y, v[6], "the tendon file", &c->tendons));
  if (v[7]) {
    static const char *const mk[] = {"h", "rod_patch", NULL};
    yaml_node_t *mv[2];
    FF_TRY(ff_yaml_map(&y, v[7], "the mesh", mk, mv));
    if (mv[0]) FF_TRY(number_in(&y, mv[0], "the mesh size h (mm)", 0.05, 50, 0, &c->h));
    if (mv[1]) FF_TRY(number_in(&y, mv[1], "the rod ends' patch radius (mm, 0: none)", 0, 20, 0, &c->rod_patch));
  }
  if (v[8]) FF_TRY(number_in(&y, v[8], "the body weight (N)", 0, INFINITY, 1, &c->body_weight));
  if (v[9]) {
    static const char *const tk[] = {"stance_s", "stance_pct", "source", NULL};
    yaml_node_t *tv[3];
    FF_TRY(ff_yaml_map(&y, v[9], "the timing", tk, tv));
    if (tv[0]) {
      FF_TRY(ff_yaml_vec(&y, tv[0], "the timing (s from initial contact)", 2, c->stance_s));
      if (c->stance_s[0] < 0 || c->stance_s[1] < c->stance_s[0])
        FF_TRY(ff_yaml_error(&y, tv[0], "the timing must be [t0, t1] with 0 <= t0 <= t1, found [%g, %g]", c->stance_s[0],
                             c->stance_s[1]));
      c->has_timing = 1;
    }
    if (tv[1]) {
      FF_TRY(number_in(&y, tv[1], "the share of stance (%)", 0, 100, 0, &c->stance_pct));
      c->has_stance_pct = 1;
    }
  }
  FF_TRY(read_position(&y, v[10], c));
  if (v[11]) FF_TRY(read_shank(&y, v[11], c));
  FF_TRY(read_ground(&y, v[12], c));
  if (v[13]) FF_TRY(read_ankle(&y, v[13], c));
  FF_TRY(ff_yaml_want(&y, v[14], YAML_SEQUENCE_NODE, "'loads' as a list"));
  {
    int n = ff_yaml_len(v[14]);
    if (n == 0) FF_TRY(ff_yaml_error(&y, v[14], "a case needs at least one load"));
    FF_CALLOC(ctx, c->load, n);
    for (int i = 0; i < n; i++) {
      c->nload++; /* counted before it is read, so that a half-read entry is freed */
      FF_TRY(read_load(&y, ff_yaml_at(&y, v[14], i), c, &c->load[i]));
    }
  }
  if (v[15]) FF_TRY(read_solver(&y, v[15], c));
  if (v[16]) {
    static const char *const sub[] = {"initial_contact", "heel_strike", "midstance", "forefoot_contact", "push_off",
                                      "toe_off"};
    FF_TRY(ff_yaml_string(&y, v[16], "the subphase", &s));
    int ok = 0;
    for (int k = 0; k < 6; k++) ok |= !strcmp(s, sub[k]);
    if (!ok)
      FF_TRY(ff_yaml_error(&y, v[16], "unknown subphase '%s' (expected initial_contact, heel_strike, midstance, "
                                      "forefoot_contact, push_off or toe_off)", s));
    FF_TRY(ff_strdup(s, &c->subphase, ctx));
  }
  if (v[17]) {
    FF_TRY(ff_yaml_want(&y, v[17], YAML_SEQUENCE_NODE, "'surgery' as a list of operations"));
    for (int i = 0; i < ff_yaml_len(v[17]); i++) FF_TRY(read_surgery_op(&y, ff_yaml_at(&y, v[17], i), c));
  }
cleanup:
  ff_yaml_close(&y);
  if (err) ff_case_free(c);
  return err;
}

/* ------------------------------------------------------------------------------------------ */

static int case_error(const ff_case *c, int line, int col, ff_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int case_error(const ff_case *c, int line, int col, ff_ctx *ctx, const char *fmt, ...) {
  char msg[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s:%d:%d: %s", c->path, line, col, msg);
}

static void region_list(const ff_foot *f, char *buf, size_t n) {
  buf[0] = '\0';
  for (int g = 0; g < f->nregion; g++) {
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, "%s%s", g ? ", " : "", f->region[g].name);
  }
}

int ff_case_check(const ff_case *c, const ff_foot *f, const ff_tendons *t, ff_ctx *ctx) {
  char list[1024];
  for (int i = 0; i < c->nload; i++) {
    const ff_case_load *l = &c->load[i];
    const char *regs[2] = {l->region, l->region_to};
    for (int k = 0; k < 2; k++) {
      if (!regs[k] || ff_foot_find_region(f, regs[k]) >= 0) continue;
      region_list(f, list, sizeof(list));
      return case_error(c, l->region_line, l->region_col, ctx, "load '%s': unknown region '%s' (the regions of %s: %s)",
                        l->name, regs[k], f->path, list);
    }
    int needs_tendons = l->direction == FF_DIRECTION_TENDON || l->direction == FF_DIRECTION_PULLEY ||
                        l->direction == FF_DIRECTION_TIBIAL_AXIS;
    if (needs_tendons && !t)
      return case_error(c, l->line, l->col, ctx, "load '%s': its direction needs a tendon file ('tendons:' in the case)",
                        l->name);
    if (l->direction == FF_DIRECTION_TENDON && ff_tendons_find(t, l->tendon) < 0)
      return case_error(c, l->line, l->col, ctx, "load '%s': no tendon '%s' in %s", l->name, l->tendon, t->path);
    if (l->direction == FF_DIRECTION_PULLEY) {
      int any = 0;
      for (int k = 0; k < t->ntendon; k++) any |= t->tendon[k].pulley && !strcmp(t->tendon[k].pulley, l->region);
      if (!any)
        return case_error(c, l->line, l->col, ctx, "load '%s': no tendon of %s wraps around the region '%s'", l->name,
                          t->path, l->region);
    }
  }
  return FF_OK;
}
