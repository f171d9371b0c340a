/* Reader of the tendon lines of action (meshes/tendons.yaml, format footfe-tendons-1,
 * docs/loads.md; written by tools/derive_tendons.py). Only what the loads need is kept: the
 * ankle axis, the tibial axis and each tendon's path with the bodies its points move with; the
 * informative blocks (frame fit, subphases, precomputed directions) are accepted and skipped. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/case.h"
#include "io/yaml_read.h"

void ff_tendons_init(ff_tendons *t) { memset(t, 0, sizeof(*t)); }

void ff_tendons_free(ff_tendons *t) {
  if (!t) return;
  free(t->path);
  for (int i = 0; i < t->ntendon; i++) {
    free(t->tendon[i].name);
    free(t->tendon[i].muscle);
    free(t->tendon[i].insertion);
    free(t->tendon[i].point);
    free(t->tendon[i].pulley);
  }
  free(t->tendon);
  memset(t, 0, sizeof(*t));
}

int ff_tendons_find(const ff_tendons *t, const char *name) {
  for (int i = 0; i < t->ntendon; i++)
    if (t->tendon[i].name && !strcmp(t->tendon[i].name, name)) return i;
  return -1;
}

/* A unit vector from a list of three numbers (zero is an error). */
static int unit_vec(ff_yaml *y, const yaml_node_t *n, const char *what, double *v) {
  int err = ff_yaml_vec(y, n, what, 3, v);
  if (err) return err;
  double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(l > 0)) return ff_yaml_error(y, n, "%s is the zero vector", what);
  for (int i = 0; i < 3; i++) v[i] /= l;
  return FF_OK;
}

static int read_point(ff_yaml *y, const ff_foot *f, const yaml_node_t *n, ff_tendon_point *p) {
  static const char *const keys[] = {"point", "body", "source", "surface_mm", "carried_with", "note", NULL};
  yaml_node_t *v[6];
  const char *body = NULL;
  int err;
  if ((err = ff_yaml_map(y, n, "a tendon path point", keys, v))) return err;
  if ((err = ff_yaml_required(y, n, v[0], "point", "a tendon path point")) ||
      (err = ff_yaml_required(y, n, v[1], "body", "a tendon path point")))
    return err;
  if ((err = ff_yaml_vec(y, v[0], "the point (mm)", 3, p->p))) return err;
  if ((err = ff_yaml_string(y, v[1], "the body (shank or a bone name)", &body))) return err;
  if (!strcmp(body, "shank")) {
    p->body = FF_BODY_SHANK;
  } else {
    p->body = ff_foot_find_bone(f, body);
    if (p->body < 0) return ff_yaml_error(y, v[1], "unknown body '%s' (expected shank or a bone of %s)", body, f->path);
  }
  return FF_OK;
}

static int read_tendon(ff_yaml *y, const ff_foot *f, const yaml_node_t *n, ff_tendons *T, ff_tendon *t) {
  static const char *const keys[] = {"name",   "muscle", "insertion", "source", "insertion_to_region_mm",
                                     "path",   "pulley", "direction_at_subphase", "also", NULL};
  yaml_node_t *v[9];
  const char *s = NULL;
  int err;
  t->pulley_index = -1;
  t->line = (int)n->start_mark.line + 1;
  if ((err = ff_yaml_map(y, n, "a tendon", keys, v))) return err;
  const char *req[] = {"name", "insertion", "path"};
  const int ri[] = {0, 2, 5};
  for (int k = 0; k < 3; k++)
    if ((err = ff_yaml_required(y, n, v[ri[k]], req[k], "a tendon"))) return err;
  if ((err = ff_yaml_string(y, v[0], "the tendon's name", &s))) return err;
  if (ff_tendons_find(T, s) >= 0) return ff_yaml_error(y, v[0], "duplicate tendon '%s'", s);
  if ((err = ff_strdup(s, &t->name, y->ctx))) return err;
  if (v[1]) {
    if ((err = ff_yaml_string(y, v[1], "the muscle", &s)) || (err = ff_strdup(s, &t->muscle, y->ctx))) return err;
  }
  if ((err = ff_yaml_string(y, v[2], "the insertion region", &s))) return err;
  if (ff_foot_find_region(f, s) < 0)
    return ff_yaml_error(y, v[2], "unknown region '%s' (expected a region of %s)", s, f->path);
  if ((err = ff_strdup(s, &t->insertion, y->ctx))) return err;
  if ((err = ff_yaml_want(y, v[5], YAML_SEQUENCE_NODE, "the path as a list of points"))) return err;
  int np = ff_yaml_len(v[5]);
  if (np < 2) return ff_yaml_error(y, v[5], "a tendon path needs at least 2 points, found %d", np);
  t->point = calloc((size_t)np, sizeof(*t->point));
  if (!t->point) return ff_error(y->ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory");
  for (int i = 0; i < np; i++) {
    if ((err = read_point(y, f, ff_yaml_at(y, v[5], i), &t->point[i]))) return err;
    t->npoint++;
  }
  if (t->point[np - 1].body == FF_BODY_SHANK)
    return ff_yaml_error(y, ff_yaml_at(y, v[5], np - 1), "the insertion (the path's last point) must be on a bone");
  if (v[6] && !ff_yaml_is(v[6], "null") && !ff_yaml_is(v[6], "~") && !ff_yaml_is(v[6], "")) {
    static const char *const pk[] = {"region", "index", "wrap_to_region_mm", NULL};
    yaml_node_t *pv[3];
    if ((err = ff_yaml_map(y, v[6], "the pulley", pk, pv))) return err;
    if ((err = ff_yaml_required(y, v[6], pv[0], "region", "the pulley")) ||
        (err = ff_yaml_required(y, v[6], pv[1], "index", "the pulley")))
      return err;
    if ((err = ff_yaml_string(y, pv[0], "the pulley's region", &s))) return err;
    if (ff_foot_find_region(f, s) < 0)
      return ff_yaml_error(y, pv[0], "unknown region '%s' (expected a region of %s)", s, f->path);
    if ((err = ff_strdup(s, &t->pulley, y->ctx))) return err;
    if ((err = ff_yaml_int(y, pv[1], "the wrap point's index", 1, &t->pulley_index))) return err;
    if (t->pulley_index >= np - 1)
      return ff_yaml_error(y, pv[1], "the wrap point's index %d must lie inside the path (0-based, %d points)",
                           t->pulley_index, np);
  }
  return FF_OK;
}

int ff_tendons_read(const char *path, const ff_foot *f, ff_tendons *T, ff_ctx *ctx) {
  int err = FF_OK;
  ff_yaml y;
  yaml_node_t *root = NULL, *v[12];
  const char *s = NULL;
  static const char *const keys[] = {"format",       "units",         "source",     "frame",
                                     "frame_fit",    "ankle",         "ankle_source", "tibial_axis",
                                     "tibial_axis_source", "shank_posture", "subphases", "tendons", NULL};
  ff_tendons_init(T);
  FF_TRY(ff_yaml_open(&y, path, &root, ctx));
  FF_TRY(ff_strdup(path, &T->path, ctx));
  FF_TRY(ff_yaml_map(&y, root, "the tendon file", keys, v));
  FF_TRY(ff_yaml_required(&y, root, v[0], "format", "the tendon file"));
  FF_TRY(ff_yaml_string(&y, v[0], "the format", &s));
  if (strcmp(s, "footfe-tendons-1")) FF_TRY(ff_yaml_error(&y, v[0], "unknown format '%s' (expected footfe-tendons-1)", s));
  if (v[1]) {
    static const char *const uk[] = {"length", "angle", NULL};
    yaml_node_t *uv[2];
    FF_TRY(ff_yaml_map(&y, v[1], "the units", uk, uv));
    if ((uv[0] && !ff_yaml_is(uv[0], "mm")) || (uv[1] && !ff_yaml_is(uv[1], "deg")))
      FF_TRY(ff_yaml_error(&y, v[1], "footfe reads tendon files in mm and deg only"));
  }
  const char *req[] = {"ankle", "tibial_axis", "tendons"};
  const int ri[] = {5, 7, 11};
  for (int k = 0; k < 3; k++) FF_TRY(ff_yaml_required(&y, root, v[ri[k]], req[k], "the tendon file"));
  {
    static const char *const ak[] = {"point", "axis", NULL};
    yaml_node_t *av[2];
    FF_TRY(ff_yaml_map(&y, v[5], "the ankle", ak, av));
    FF_TRY(ff_yaml_required(&y, v[5], av[0], "point", "the ankle"));
    FF_TRY(ff_yaml_required(&y, v[5], av[1], "axis", "the ankle"));
    FF_TRY(ff_yaml_vec(&y, av[0], "the ankle's point (mm)", 3, T->ankle_point));
    FF_TRY(unit_vec(&y, av[1], "the ankle's axis", T->ankle_axis));
  }
  FF_TRY(unit_vec(&y, v[7], "the tibial axis", T->tibial_axis));
  FF_TRY(ff_yaml_want(&y, v[11], YAML_SEQUENCE_NODE, "'tendons' as a list"));
  {
    int n = ff_yaml_len(v[11]);
    FF_CALLOC(ctx, T->tendon, n);
    for (int i = 0; i < n; i++) {
      T->ntendon++; /* counted before it is read, so that a half-read entry is freed */
      FF_TRY(read_tendon(&y, f, ff_yaml_at(&y, v[11], i), T, &T->tendon[i]));
    }
  }
cleanup:
  ff_yaml_close(&y);
  if (err) ff_tendons_free(T);
  return err;
}
