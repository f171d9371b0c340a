/* Readers of the foot model file (footfe-foot-1, docs/foot_model.md) and of the tissue set
 * (docs/materials.md), with libyaml's document API. Every error names the file, the line and
 * column of the offending node (libyaml's marks, 1-based) and what was expected. */
#include "footfe/foot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

/* The reading state: the document and where it came from. */
typedef struct yrd {
  const char *path;
  char *dir;            /* directory of path, for relative file names */
  yaml_document_t doc;
  ff_ctx *ctx;
} yrd;

static int yerr(yrd *r, const yaml_node_t *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int yerr(yrd *r, const yaml_node_t *n, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  size_t line = n ? n->start_mark.line + 1 : 1, col = n ? n->start_mark.column + 1 : 1;
  return ff_error(r->ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s:%zu:%zu: %s", r->path, line, col, msg);
}
/* Record "<file>:<line>:<col>: message" for node n as FF_ERR_INPUT and go to cleanup. */
#define FF_YAML_FAIL(r, n, ...)       \
  do {                                \
    err = yerr((r), (n), __VA_ARGS__); \
    goto cleanup;                     \
  } while (0)

static yaml_node_t *ynode(yrd *r, int id) { return yaml_document_get_node(&r->doc, id); }

static const char *type_name(const yaml_node_t *n) {
  if (!n) return "nothing";
  switch (n->type) {
    case YAML_SCALAR_NODE: return "a scalar";
    case YAML_SEQUENCE_NODE: return "a list";
    case YAML_MAPPING_NODE: return "a map";
    default: return "nothing";
  }
}

static int want(yrd *r, const yaml_node_t *n, yaml_node_type_t t, const char *what) {
  if (n && n->type == t) return FF_OK;
  return yerr(r, n, "expected %s, found %s", what, type_name(n));
}

static const char *sval(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }

static int get_string(yrd *r, const yaml_node_t *n, const char *what, const char **out) {
  int err = FF_OK;
  FF_TRY(want(r, n, YAML_SCALAR_NODE, what));
  if (!sval(n)[0]) FF_YAML_FAIL(r, n, "expected %s, found an empty value", what);
  *out = sval(n);
cleanup:
  return err;
}

static int get_double(yrd *r, const yaml_node_t *n, const char *what, double *out) {
  int err = FF_OK;
  FF_TRY(want(r, n, YAML_SCALAR_NODE, what));
  const char *s = sval(n);
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) FF_YAML_FAIL(r, n, "expected %s (a number), found '%s'", what, s);
  *out = v;
cleanup:
  return err;
}

/* The largest integer a count in the file may have (rods of a bundle). */
enum { FF_FOOT_INT_MAX = 1000000 };

static int get_int(yrd *r, const yaml_node_t *n, const char *what, int lo, int *out) {
  int err = FF_OK;
  FF_TRY(want(r, n, YAML_SCALAR_NODE, what));
  const char *s = sval(n);
  char *end = NULL;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (end == s || *end != '\0' || (errno == ERANGE && v < 0) || v < lo)
    FF_YAML_FAIL(r, n, "expected %s (an integer >= %d), found '%s'", what, lo, s);
  if (errno == ERANGE || v > FF_FOOT_INT_MAX) FF_YAML_FAIL(r, n, "expected %s of at most %d, found '%s'", what, FF_FOOT_INT_MAX, s);
  *out = (int)v;
cleanup:
  return err;
}

static int get_bool(yrd *r, const yaml_node_t *n, const char *what, int *out) {
  int err = FF_OK;
  FF_TRY(want(r, n, YAML_SCALAR_NODE, what));
  const char *s = sval(n);
  if (!strcmp(s, "true") || !strcmp(s, "True") || !strcmp(s, "yes")) *out = 1;
  else if (!strcmp(s, "false") || !strcmp(s, "False") || !strcmp(s, "no")) *out = 0;
  else FF_YAML_FAIL(r, n, "expected %s (true or false), found '%s'", what, s);
cleanup:
  return err;
}

static int seq_len(const yaml_node_t *n) { return (int)(n->data.sequence.items.top - n->data.sequence.items.start); }
static yaml_node_t *seq_at(yrd *r, const yaml_node_t *n, int i) { return ynode(r, n->data.sequence.items.start[i]); }

/* A list of exactly count numbers. */
static int get_vec(yrd *r, const yaml_node_t *n, const char *what, int count, double *out) {
  int err = FF_OK;
  FF_TRY(want(r, n, YAML_SEQUENCE_NODE, what));
  int k = seq_len(n);
  if (k != count) FF_YAML_FAIL(r, n, "expected %s as a list of %d numbers, found %d items", what, count, k);
  for (int i = 0; i < count; i++) FF_TRY(get_double(r, seq_at(r, n, i), what, &out[i]));
cleanup:
  return err;
}

/* Fetch the values of a map's keys into val[] (NULL where absent), in the order of `keys`
 * (NULL-terminated). Unknown keys, duplicate keys and keys that are not scalars are errors. */
static int map_keys(yrd *r, const yaml_node_t *m, const char *what, const char *const *keys, yaml_node_t **val) {
  int err = FF_OK;
  FF_TRY(want(r, m, YAML_MAPPING_NODE, what));
  int nk = 0;
  while (keys[nk]) val[nk++] = NULL;
  for (yaml_node_pair_t *p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++) {
    yaml_node_t *k = ynode(r, p->key);
    if (!k || k->type != YAML_SCALAR_NODE) FF_YAML_FAIL(r, k, "expected a key name in %s, found %s", what, type_name(k));
    int i = 0;
    while (i < nk && strcmp(keys[i], sval(k))) i++;
    if (i == nk) {
      char list[512] = "";
      for (int j = 0; j < nk; j++) {
        strncat(list, j ? ", " : "", sizeof(list) - strlen(list) - 1);
        strncat(list, keys[j], sizeof(list) - strlen(list) - 1);
      }
      FF_YAML_FAIL(r, k, "unknown key '%s' in %s (expected one of: %s)", sval(k), what, list);
    }
    if (val[i]) FF_YAML_FAIL(r, k, "duplicate key '%s' in %s", sval(k), what);
    val[i] = ynode(r, p->value);
  }
cleanup:
  return err;
}

static int required(yrd *r, const yaml_node_t *m, yaml_node_t *v, const char *key, const char *what) {
  if (v) return FF_OK;
  return yerr(r, m, "missing key '%s' in %s", key, what);
}

/* ------------------------------------------------------------------------------------------ */

void ff_foot_init(ff_foot *f) { memset(f, 0, sizeof(*f)); }

static void region_free(ff_foot_region *g) {
  free(g->name);
  free(g->part);
  memset(g, 0, sizeof(*g));
}

void ff_foot_free(ff_foot *f) {
  if (!f) return;
  free(f->path);
  free(f->format);
  for (int i = 0; i < f->nbone; i++) {
    free(f->bone[i].name);
    free(f->bone[i].file);
  }
  free(f->bone);
  free(f->art);
  free(f->fat.cover);
  for (int i = 0; i < f->nlig; i++) {
    free(f->lig[i].name);
    region_free(&f->lig[i].from);
    region_free(&f->lig[i].to);
  }
  free(f->lig);
  for (int i = 0; i < f->nregion; i++) region_free(&f->region[i]);
  free(f->region);
  for (int i = 0; i < f->nplantar; i++) free(f->plantar[i].name);
  free(f->plantar);
  free(f->pos.mtp_toe);
  free(f->pos.mtp);
  memset(f, 0, sizeof(*f));
}

int ff_foot_find_bone(const ff_foot *f, const char *name) {
  for (int i = 0; i < f->nbone; i++)
    if (!strcmp(f->bone[i].name, name)) return i;
  return -1;
}

int ff_foot_find_region(const ff_foot *f, const char *name) {
  for (int i = 0; i < f->nregion; i++)
    if (!strcmp(f->region[i].name, name)) return i;
  return -1;
}

int ff_foot_nrods(const ff_foot *f) {
  int n = 0;
  for (int i = 0; i < f->nlig; i++) n += f->lig[i].rods;
  return n;
}

static int bone_ref(yrd *r, const ff_foot *f, const yaml_node_t *n, int *out) {
  int err = FF_OK;
  const char *s = NULL;
  FF_TRY(get_string(r, n, "a bone name", &s));
  *out = ff_foot_find_bone(f, s);
  if (*out < 0) FF_YAML_FAIL(r, n, "unknown bone '%s' (expected a name from 'bones:')", s);
cleanup:
  return err;
}

/* Resolve a file name against the yaml's directory. */
static int resolve(yrd *r, const char *file, char **out) {
  int err = FF_OK;
  if (file[0] == '/' || !r->dir[0]) return ff_strdup(file, out, r->ctx);
  size_t n = strlen(r->dir) + strlen(file) + 2;
  FF_CALLOC(r->ctx, *out, n);
  snprintf(*out, n, "%s/%s", r->dir, file);
cleanup:
  return err;
}

static int read_bone(yrd *r, ff_foot *f, const yaml_node_t *e, ff_foot_bone *b) {
  static const char *const keys[] = {"name", "file", "scale", "transform", NULL};
  int err = FF_OK;
  yaml_node_t *v[4];
  const char *name = NULL, *file = NULL;
  FF_TRY(map_keys(r, e, "a bone", keys, v));
  FF_TRY(required(r, e, v[0], "name", "a bone"));
  FF_TRY(required(r, e, v[1], "file", "a bone"));
  FF_TRY(get_string(r, v[0], "the bone name", &name));
  if (ff_foot_find_bone(f, name) >= 0) FF_YAML_FAIL(r, v[0], "duplicate bone name '%s'", name);
  FF_TRY(get_string(r, v[1], "the bone's file name", &file));
  f->nbone++; /* counted from here on, so that ff_foot_free releases what follows on an error */
  FF_TRY(ff_strdup(name, &b->name, r->ctx));
  FF_TRY(resolve(r, file, &b->file));
  b->scale = 1.0;
  if (v[2]) {
    FF_TRY(get_double(r, v[2], "the bone's scale", &b->scale));
    if (!(b->scale > 0)) FF_YAML_FAIL(r, v[2], "expected a positive scale, found %g", b->scale);
  }
  if (v[3]) {
    FF_TRY(want(r, v[3], YAML_SEQUENCE_NODE, "'transform' as 3 rows of 4 numbers"));
    if (seq_len(v[3]) != 3) FF_YAML_FAIL(r, v[3], "expected 'transform' as 3 rows of 4 numbers, found %d rows", seq_len(v[3]));
    for (int k = 0; k < 3; k++) FF_TRY(get_vec(r, seq_at(r, v[3], k), "a transform row", 4, b->transform + 4 * k));
    b->has_transform = 1;
  }
cleanup:
  return err;
}

static int read_bones(yrd *r, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  FF_TRY(want(r, list, YAML_SEQUENCE_NODE, "'bones' as a list of {name, file, scale, transform}"));
  int n = seq_len(list);
  if (n == 0) FF_YAML_FAIL(r, list, "expected at least one bone in 'bones'");
  FF_CALLOC(r->ctx, f->bone, n);
  for (int i = 0; i < n; i++) FF_TRY(read_bone(r, f, seq_at(r, list, i), &f->bone[i]));
cleanup:
  return err;
}

static int read_arts(yrd *r, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  FF_TRY(want(r, list, YAML_SEQUENCE_NODE, "'articulations' as a list of [bone, bone] pairs"));
  int n = seq_len(list);
  FF_CALLOC(r->ctx, f->art, 2 * (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *e = seq_at(r, list, i);
    int a, b;
    FF_TRY(want(r, e, YAML_SEQUENCE_NODE, "an articulation [bone, bone]"));
    if (seq_len(e) != 2) FF_YAML_FAIL(r, e, "expected an articulation as a pair [bone, bone], found %d items", seq_len(e));
    FF_TRY(bone_ref(r, f, seq_at(r, e, 0), &a));
    FF_TRY(bone_ref(r, f, seq_at(r, e, 1), &b));
    if (a == b) FF_YAML_FAIL(r, e, "an articulation joins two different bones ('%s' twice)", f->bone[a].name);
    for (int j = 0; j < i; j++)
      if ((f->art[2 * j] == a && f->art[2 * j + 1] == b) || (f->art[2 * j] == b && f->art[2 * j + 1] == a))
        FF_YAML_FAIL(r, e, "duplicate articulation [%s, %s]", f->bone[a].name, f->bone[b].name);
    f->art[2 * i] = a;
    f->art[2 * i + 1] = b;
    f->nart++;
  }
cleanup:
  return err;
}

static int read_covers(yrd *r, ff_foot *f, const yaml_node_t *list) {
  static const char *const ckeys[] = {"bone", "aspect", "thickness", NULL};
  int err = FF_OK;
  ff_foot_fatpad *fp = &f->fat;
  FF_TRY(want(r, list, YAML_SEQUENCE_NODE, "'covers' as a list of {bone, aspect}"));
  int n = seq_len(list);
  FF_CALLOC(r->ctx, fp->cover, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *e = seq_at(r, list, i), *c[3];
    const char *a = NULL;
    FF_TRY(map_keys(r, e, "a fat-pad cover", ckeys, c));
    FF_TRY(required(r, e, c[0], "bone", "a fat-pad cover"));
    FF_TRY(required(r, e, c[1], "aspect", "a fat-pad cover"));
    FF_TRY(bone_ref(r, f, c[0], &fp->cover[i].bone));
    FF_TRY(get_string(r, c[1], "an aspect", &a));
    if (!strcmp(a, "plantar")) fp->cover[i].aspect = FF_ASPECT_PLANTAR;
    else if (!strcmp(a, "plantar_head")) fp->cover[i].aspect = FF_ASPECT_PLANTAR_HEAD;
    else if (!strcmp(a, "plantar_layer")) fp->cover[i].aspect = FF_ASPECT_PLANTAR_LAYER;
    else FF_YAML_FAIL(r, c[1], "unknown aspect '%s' (expected plantar, plantar_head or plantar_layer)", a);
    if ((fp->cover[i].aspect == FF_ASPECT_PLANTAR_LAYER) != (c[2] != NULL))
      FF_YAML_FAIL(r, c[2] ? c[2] : e, "a 'thickness' goes with aspect plantar_layer, and only there");
    if (c[2]) {
      FF_TRY(get_double(r, c[2], "the layer's 'thickness'", &fp->cover[i].thickness));
      if (!(fp->cover[i].thickness > 0)) FF_YAML_FAIL(r, c[2], "expected a 'thickness' > 0, found %g", fp->cover[i].thickness);
    }
    fp->ncover++;
  }
cleanup:
  return err;
}

static int read_fatpad(yrd *r, ff_foot *f, const yaml_node_t *m) {
  static const char *const keys[] = {"covers", "ground_z", "x_range", "side_margin", "thickness_heel",
                                     "thickness_metatarsal_heads", NULL};
  int err = FF_OK;
  yaml_node_t *v[6];
  ff_foot_fatpad *fp = &f->fat;
  FF_TRY(map_keys(r, m, "'fat_pad'", keys, v));
  FF_TRY(required(r, m, v[0], "covers", "'fat_pad'"));
  FF_TRY(read_covers(r, f, v[0]));
  fp->side_margin = 10.0;
  if (v[1]) FF_TRY(get_double(r, v[1], "'ground_z'", &fp->ground_z));
  if (v[2]) {
    FF_TRY(get_vec(r, v[2], "'x_range'", 2, fp->x_range));
    if (!(fp->x_range[0] < fp->x_range[1])) FF_YAML_FAIL(r, v[2], "expected 'x_range' as [xmin, xmax] with xmin < xmax");
    fp->has_x_range = 1;
  }
  if (v[3]) {
    FF_TRY(get_double(r, v[3], "'side_margin'", &fp->side_margin));
    if (fp->side_margin < 0) FF_YAML_FAIL(r, v[3], "expected a 'side_margin' >= 0, found %g", fp->side_margin);
  }
  if (v[4]) FF_TRY(get_double(r, v[4], "'thickness_heel'", &fp->thickness_heel));
  if (v[5]) {
    FF_TRY(get_vec(r, v[5], "'thickness_metatarsal_heads'", 5, fp->thickness_mth));
    fp->nthickness_mth = 5;
  }
cleanup:
  return err;
}

/* One part {bone, at, radius[, weight]}. */
static int read_part(yrd *r, const ff_foot *f, const yaml_node_t *e, ff_foot_part *p) {
  static const char *const keys[] = {"bone", "at", "radius", "weight", NULL};
  int err = FF_OK;
  yaml_node_t *v[4];
  FF_TRY(map_keys(r, e, "a region {bone, at, radius}", keys, v));
  FF_TRY(required(r, e, v[0], "bone", "a region"));
  FF_TRY(required(r, e, v[1], "at", "a region"));
  FF_TRY(required(r, e, v[2], "radius", "a region"));
  FF_TRY(bone_ref(r, f, v[0], &p->bone));
  FF_TRY(get_vec(r, v[1], "'at' [x, y, z]", 3, p->at));
  FF_TRY(get_double(r, v[2], "'radius'", &p->radius));
  if (!(p->radius > 0)) FF_YAML_FAIL(r, v[2], "expected a positive 'radius', found %g", p->radius);
  p->weight = 1.0;
  if (v[3]) {
    FF_TRY(get_double(r, v[3], "'weight'", &p->weight));
    if (!(p->weight > 0)) FF_YAML_FAIL(r, v[3], "expected a positive 'weight', found %g", p->weight);
  }
  p->line = (int)e->start_mark.line + 1;
cleanup:
  return err;
}

/* A region: one part (a map) or a non-empty list of parts. */
static int read_region(yrd *r, const ff_foot *f, const yaml_node_t *n, ff_foot_region *g) {
  int err = FF_OK;
  if (n && n->type == YAML_MAPPING_NODE) {
    FF_CALLOC(r->ctx, g->part, 1);
    g->npart = 1;
    FF_TRY(read_part(r, f, n, g->part));
    goto cleanup;
  }
  FF_TRY(want(r, n, YAML_SEQUENCE_NODE, "a region {bone, at, radius} or a list of them"));
  int k = seq_len(n);
  if (k == 0) FF_YAML_FAIL(r, n, "expected at least one part in the region");
  FF_CALLOC(r->ctx, g->part, k);
  for (int i = 0; i < k; i++) {
    FF_TRY(read_part(r, f, seq_at(r, n, i), &g->part[i]));
    g->npart++;
  }
cleanup:
  return err;
}

static int read_ligament(yrd *r, ff_foot *f, int i, const yaml_node_t *e) {
  static const char *const keys[] = {"name", "from", "to", "rods", "law", "fascia", NULL};
  int err = FF_OK;
  yaml_node_t *v[6];
  const char *name = NULL, *law = NULL;
  FF_TRY(map_keys(r, e, "a ligament", keys, v));
  for (int k = 0; k < 4; k++) FF_TRY(required(r, e, v[k], keys[k], "a ligament"));
  ff_foot_ligament *L = &f->lig[i];
  f->nlig++;
  FF_TRY(get_string(r, v[0], "the ligament name", &name));
  for (int j = 0; j < i; j++)
    if (!strcmp(f->lig[j].name, name)) FF_YAML_FAIL(r, v[0], "duplicate ligament name '%s'", name);
  FF_TRY(ff_strdup(name, &L->name, r->ctx));
  FF_TRY(read_region(r, f, v[1], &L->from));
  FF_TRY(read_region(r, f, v[2], &L->to));
  FF_TRY(get_int(r, v[3], "'rods'", 1, &L->rods));
  if (L->rods < L->from.npart || L->rods < L->to.npart)
    FF_YAML_FAIL(r, v[3], "expected at least one rod per region part (%d rods, %d and %d parts)", L->rods, L->from.npart,
                 L->to.npart);
  L->law = FF_LAW_LIGAMENT;
  if (v[4]) {
    FF_TRY(get_string(r, v[4], "a ligament law", &law));
    if (!strcmp(law, "ligament")) L->law = FF_LAW_LIGAMENT;
    else if (!strcmp(law, "plantar_fascia")) L->law = FF_LAW_PLANTAR_FASCIA;
    else FF_YAML_FAIL(r, v[4], "unknown law '%s' (expected ligament or plantar_fascia)", law);
  }
  if (v[5]) FF_TRY(get_bool(r, v[5], "'fascia'", &L->fascia));
cleanup:
  return err;
}

static int read_ligaments(yrd *r, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  FF_TRY(want(r, list, YAML_SEQUENCE_NODE, "'ligaments' as a list of bundles"));
  int n = seq_len(list);
  FF_CALLOC(r->ctx, f->lig, (size_t)n + 1);
  for (int i = 0; i < n; i++) FF_TRY(read_ligament(r, f, i, seq_at(r, list, i)));
cleanup:
  return err;
}

static int read_regions(yrd *r, ff_foot *f, const yaml_node_t *m) {
  int err = FF_OK;
  FF_TRY(want(r, m, YAML_MAPPING_NODE, "'regions' as a map of name: [parts]"));
  int n = (int)(m->data.mapping.pairs.top - m->data.mapping.pairs.start);
  FF_CALLOC(r->ctx, f->region, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_pair_t *p = m->data.mapping.pairs.start + i;
    yaml_node_t *k = ynode(r, p->key), *v = ynode(r, p->value);
    const char *name = NULL;
    FF_TRY(get_string(r, k, "a region name", &name));
    if (ff_foot_find_region(f, name) >= 0) FF_YAML_FAIL(r, k, "duplicate region name '%s'", name);
    ff_foot_region *g = &f->region[f->nregion++];
    FF_TRY(ff_strdup(name, &g->name, r->ctx));
    FF_TRY(read_region(r, f, v, g));
  }
cleanup:
  return err;
}

static int read_plantar(yrd *r, ff_foot *f, const yaml_node_t *list) {
  static const char *const keys[] = {"name", "x", "y", NULL};
  int err = FF_OK;
  FF_TRY(want(r, list, YAML_SEQUENCE_NODE, "'plantar_regions' as a list of {name, x, y}"));
  int n = seq_len(list);
  FF_CALLOC(r->ctx, f->plantar, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *e = seq_at(r, list, i), *v[3];
    const char *name = NULL;
    FF_TRY(map_keys(r, e, "a plantar region", keys, v));
    for (int k = 0; k < 3; k++) FF_TRY(required(r, e, v[k], keys[k], "a plantar region"));
    FF_TRY(get_string(r, v[0], "the plantar region name", &name));
    for (int j = 0; j < i; j++)
      if (!strcmp(f->plantar[j].name, name)) FF_YAML_FAIL(r, v[0], "duplicate plantar region name '%s'", name);
    ff_foot_box *b = &f->plantar[f->nplantar++];
    FF_TRY(ff_strdup(name, &b->name, r->ctx));
    FF_TRY(get_vec(r, v[1], "'x' [x0, x1]", 2, b->x));
    FF_TRY(get_vec(r, v[2], "'y' [y0, y1]", 2, b->y));
    if (!(b->x[0] < b->x[1])) FF_YAML_FAIL(r, v[1], "expected 'x' as [x0, x1] with x0 < x1");
    if (!(b->y[0] < b->y[1])) FF_YAML_FAIL(r, v[2], "expected 'y' as [y0, y1] with y0 < y1");
  }
cleanup:
  return err;
}

static int read_axis(yrd *r, const yaml_node_t *e, const char *what, const char *extra_key, yaml_node_t **extra,
                     ff_foot_axis *a) {
  const char *keys[4] = {"point", "axis", extra_key, NULL};
  int err = FF_OK;
  yaml_node_t *v[3];
  FF_TRY(map_keys(r, e, what, keys, v));
  FF_TRY(required(r, e, v[0], "point", what));
  FF_TRY(required(r, e, v[1], "axis", what));
  if (extra_key) {
    FF_TRY(required(r, e, v[2], extra_key, what));
    *extra = v[2];
  }
  FF_TRY(get_vec(r, v[0], "'point' [x, y, z]", 3, a->point));
  FF_TRY(get_vec(r, v[1], "'axis' [x, y, z]", 3, a->axis));
  double len = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
  if (!(len > 1e-12)) FF_YAML_FAIL(r, v[1], "expected a non-zero 'axis'");
  for (int k = 0; k < 3; k++) a->axis[k] /= len;
  a->set = 1;
cleanup:
  return err;
}

static int read_mtp(yrd *r, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  ff_foot_positioning *p = &f->pos;
  FF_TRY(want(r, list, YAML_SEQUENCE_NODE, "'mtp' as a list of {toe, point, axis}"));
  int n = seq_len(list);
  FF_CALLOC(r->ctx, p->mtp_toe, (size_t)n + 1);
  FF_CALLOC(r->ctx, p->mtp, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *toe = NULL;
    FF_TRY(read_axis(r, seq_at(r, list, i), "an MTP axis", "toe", &toe, &p->mtp[i]));
    FF_TRY(bone_ref(r, f, toe, &p->mtp_toe[i]));
    for (int j = 0; j < i; j++)
      if (p->mtp_toe[j] == p->mtp_toe[i]) FF_YAML_FAIL(r, toe, "duplicate MTP axis for '%s'", f->bone[p->mtp_toe[i]].name);
    p->nmtp++;
  }
cleanup:
  return err;
}

static int read_positioning(yrd *r, ff_foot *f, const yaml_node_t *m) {
  static const char *const keys[] = {"mtp", "ankle", "heel_pivot", "forefoot_pivot", NULL};
  int err = FF_OK;
  yaml_node_t *v[4];
  ff_foot_positioning *p = &f->pos;
  FF_TRY(map_keys(r, m, "'positioning'", keys, v));
  if (v[0]) FF_TRY(read_mtp(r, f, v[0]));
  if (v[1]) FF_TRY(read_axis(r, v[1], "'ankle'", NULL, NULL, &p->ankle));
  if (v[2]) FF_TRY(read_axis(r, v[2], "'heel_pivot'", NULL, NULL, &p->heel_pivot));
  if (v[3]) FF_TRY(read_axis(r, v[3], "'forefoot_pivot'", NULL, NULL, &p->forefoot_pivot));
cleanup:
  return err;
}

/* Load path into r->doc; FF_ERR_IO if unreadable, FF_ERR_INPUT (file:line:col) on YAML syntax.
 * On success the caller deletes r->doc; on failure there is none. */
static int load_doc(yrd *r, const char *path, ff_ctx *ctx) {
  int err = FF_OK, parser_ready = 0;
  FILE *fp = NULL;
  yaml_parser_t parser;
  r->path = path;
  r->ctx = ctx;
  const char *slash = strrchr(path, '/');
  size_t nd = slash ? (size_t)(slash - path) : 0;
  FF_CALLOC(ctx, r->dir, nd + 2);
  memcpy(r->dir, path, nd);
  if (slash == path) strcpy(r->dir, "/");
  fp = fopen(path, "rb");
  FF_CHECK(ctx, fp, FF_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  FF_CHECK(ctx, yaml_parser_initialize(&parser), FF_ERR_MEMORY, "out of memory (YAML parser)");
  parser_ready = 1;
  yaml_parser_set_input_file(&parser, fp);
  if (!yaml_parser_load(&parser, &r->doc)) {
    memset(&r->doc, 0, sizeof(r->doc));
    FF_RAISE(ctx, FF_ERR_INPUT, "%s:%zu:%zu: YAML syntax error: %s%s%s", path, parser.problem_mark.line + 1,
             parser.problem_mark.column + 1, parser.problem ? parser.problem : "unknown", parser.context ? " " : "",
             parser.context ? parser.context : "");
  }
  if (!yaml_document_get_root_node(&r->doc)) {
    yaml_document_delete(&r->doc);
    memset(&r->doc, 0, sizeof(r->doc));
    FF_RAISE(ctx, FF_ERR_INPUT, "%s:1:1: expected a YAML map, found an empty file", path);
  }
cleanup:
  if (parser_ready) yaml_parser_delete(&parser);
  if (fp) fclose(fp);
  return err;
}

/* 'units': each one given must be footfe's. */
static int read_units(yrd *r, const yaml_node_t *m) {
  static const char *const ukeys[] = {"length", "force", "stress", "time", NULL};
  static const char *const uval[] = {"mm", "N", "MPa", "s"};
  int err = FF_OK;
  yaml_node_t *u[4];
  FF_TRY(map_keys(r, m, "'units'", ukeys, u));
  for (int k = 0; k < 4; k++) {
    const char *s = NULL;
    if (!u[k]) continue;
    FF_TRY(get_string(r, u[k], "a unit", &s));
    if (strcmp(s, uval[k])) FF_YAML_FAIL(r, u[k], "unsupported %s unit '%s' (expected %s)", ukeys[k], s, uval[k]);
  }
cleanup:
  return err;
}

static int read_foot(yrd *r, ff_foot *f, const yaml_node_t *root) {
  static const char *const keys[] = {"format", "units", "frame", "bones", "articulations", "fat_pad", "ligaments",
                                     "regions", "plantar_regions", "positioning", NULL};
  int err = FF_OK;
  yaml_node_t *v[10];
  const char *fmt = NULL;
  FF_TRY(map_keys(r, root, "the foot model file", keys, v));
  FF_TRY(required(r, root, v[0], "format", "the foot model file"));
  FF_TRY(get_string(r, v[0], "'format'", &fmt));
  if (strcmp(fmt, "footfe-foot-1")) FF_YAML_FAIL(r, v[0], "unknown format '%s' (expected footfe-foot-1)", fmt);
  FF_TRY(ff_strdup(fmt, &f->format, r->ctx));
  if (v[1]) FF_TRY(read_units(r, v[1]));
  if (v[2]) FF_TRY(want(r, v[2], YAML_SCALAR_NODE, "'frame' as a text"));
  FF_TRY(required(r, root, v[3], "bones", "the foot model file"));
  FF_TRY(read_bones(r, f, v[3]));
  FF_TRY(required(r, root, v[4], "articulations", "the foot model file"));
  FF_TRY(read_arts(r, f, v[4]));
  if (v[5]) FF_TRY(read_fatpad(r, f, v[5]));
  if (v[6]) FF_TRY(read_ligaments(r, f, v[6]));
  if (v[7]) FF_TRY(read_regions(r, f, v[7]));
  if (v[8]) FF_TRY(read_plantar(r, f, v[8]));
  if (v[9]) FF_TRY(read_positioning(r, f, v[9]));
cleanup:
  return err;
}

int ff_foot_read(const char *path, ff_foot *f, ff_ctx *ctx) {
  int err = FF_OK, loaded = 0;
  yrd r;
  memset(&r, 0, sizeof(r));
  ff_foot_init(f);
  FF_TRY(load_doc(&r, path, ctx));
  loaded = 1;
  FF_TRY(ff_strdup(path, &f->path, ctx));
  FF_TRY(read_foot(&r, f, yaml_document_get_root_node(&r.doc)));
cleanup:
  if (loaded) yaml_document_delete(&r.doc);
  free(r.dir);
  if (err) ff_foot_free(f);
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Tissues                                                                                    */

void ff_tissues_init(ff_tissues *t) { memset(t, 0, sizeof(*t)); }

void ff_tissues_free(ff_tissues *t) {
  if (!t) return;
  for (int i = 0; i < t->n; i++) {
    free(t->item[i].name);
    free(t->item[i].law);
    free(t->item[i].where);
  }
  free(t->item);
  free(t->path);
  memset(t, 0, sizeof(*t));
}

int ff_tissues_find(const ff_tissues *t, const char *name) {
  for (int i = 0; i < t->n; i++)
    if (t->item[i].name && !strcmp(t->item[i].name, name)) return i;
  return -1;
}

/* One pair of a material's map: name and law are kept for later, scale and the law's parameters
 * go into ti. */
static int tissue_pair(yrd *r, ff_tissue *ti, const yaml_node_pair_t *p, yaml_node_t **name, yaml_node_t **law) {
  int err = FF_OK;
  yaml_node_t *k = ynode(r, p->key), *val = ynode(r, p->value);
  const char *ks = NULL;
  double x, dummy;
  FF_TRY(get_string(r, k, "a key name", &ks));
  if (!strcmp(ks, "name") || !strcmp(ks, "law")) {
    yaml_node_t **slot = ks[0] == 'n' ? name : law;
    if (*slot) FF_YAML_FAIL(r, k, "duplicate key '%s' in a material", ks);
    *slot = val;
    goto cleanup;
  }
  FF_TRY(get_double(r, val, ks, &x));
  if (!strcmp(ks, "scale")) {
    if (!(x > 0)) FF_YAML_FAIL(r, val, "expected a positive 'scale', found %g", x);
    ti->scale = x;
    goto cleanup;
  }
  if (ff_params_find(&ti->params, ks, &dummy)) FF_YAML_FAIL(r, k, "duplicate key '%s' in a material", ks);
  if (ti->params.n >= (int)(sizeof(ti->params.item) / sizeof(ti->params.item[0])))
    FF_YAML_FAIL(r, k, "too many parameters in a material");
  if (strlen(ks) >= sizeof(ti->params.item[0].name)) FF_YAML_FAIL(r, k, "parameter name '%s' too long", ks);
  FF_TRY(ff_params_set(&ti->params, ks, x, r->ctx));
cleanup:
  return err;
}

static int read_tissue(yrd *r, ff_tissues *t, const yaml_node_t *e) {
  int err = FF_OK;
  yaml_node_t *name = NULL, *law = NULL;
  const char *ns = NULL, *ls = NULL;
  ff_material mat = {0};
  FF_TRY(want(r, e, YAML_MAPPING_NODE, "a material {name, law, parameters...}"));
  ff_tissue *ti = &t->item[t->n++];
  ti->scale = 1.0;
  size_t n = strlen(r->path) + 48;
  FF_CALLOC(r->ctx, ti->where, n);
  snprintf(ti->where, n, "%s:%zu:%zu", r->path, e->start_mark.line + 1, e->start_mark.column + 1);
  ti->params.where = ti->where;
  for (yaml_node_pair_t *p = e->data.mapping.pairs.start; p < e->data.mapping.pairs.top; p++)
    FF_TRY(tissue_pair(r, ti, p, &name, &law));
  FF_TRY(required(r, e, name, "name", "a material"));
  FF_TRY(required(r, e, law, "law", "a material"));
  FF_TRY(get_string(r, name, "the material name", &ns));
  if (ff_tissues_find(t, ns) >= 0) FF_YAML_FAIL(r, name, "duplicate material name '%s'", ns);
  FF_TRY(get_string(r, law, "a material law", &ls));
  if (!ff_solid_find(ls) && !ff_rod_find(ls))
    FF_YAML_FAIL(r, law, "unknown law '%s' (expected a registered solid or rod law, docs/materials.md)", ls);
  FF_TRY(ff_strdup(ns, &ti->name, r->ctx));
  FF_TRY(ff_strdup(ls, &ti->law, r->ctx));
  /* Check the parameters now, so that errors point at the file rather than at the build. */
  FF_TRY(ff_tissue_material(ti, &mat, r->ctx));
cleanup:
  free(mat.solid_params);
  free(mat.rod_params);
  return err;
}

int ff_tissues_read(const char *path, ff_tissues *t, ff_ctx *ctx) {
  static const char *const keys[] = {"materials", NULL};
  int err = FF_OK, loaded = 0;
  yrd r;
  yaml_node_t *v[1];
  memset(&r, 0, sizeof(r));
  ff_tissues_init(t);
  FF_TRY(load_doc(&r, path, ctx));
  loaded = 1;
  FF_TRY(ff_strdup(path, &t->path, ctx));
  yaml_node_t *root = yaml_document_get_root_node(&r.doc);
  FF_TRY(map_keys(&r, root, "the tissue file", keys, v));
  FF_TRY(required(&r, root, v[0], "materials", "the tissue file"));
  FF_TRY(want(&r, v[0], YAML_SEQUENCE_NODE, "'materials' as a list of {name, law, parameters...}"));
  int n = seq_len(v[0]);
  FF_CALLOC(ctx, t->item, n);
  for (int i = 0; i < n; i++) FF_TRY(read_tissue(&r, t, seq_at(&r, v[0], i)));
cleanup:
  if (loaded) yaml_document_delete(&r.doc);
  free(r.dir);
  if (err) ff_tissues_free(t);
  return err;
}

int ff_tissue_material(const ff_tissue *t, ff_material *mat, ff_ctx *ctx) {
  int err = FF_OK;
  memset(mat, 0, sizeof(*mat));
  mat->rod_scale = t->scale;
  mat->solid = ff_solid_find(t->law);
  mat->rod = mat->solid ? NULL : ff_rod_find(t->law);
  FF_CHECK(ctx, mat->solid || mat->rod, FF_ERR_INPUT, "%s: unknown law '%s'", t->where, t->law);
  if (mat->solid) {
    FF_CALLOC(ctx, mat->solid_params, mat->solid->param_size);
    FF_TRY(mat->solid->create(&t->params, mat->solid_params, ctx));
  } else {
    FF_CALLOC(ctx, mat->rod_params, mat->rod->param_size);
    FF_TRY(mat->rod->create(&t->params, mat->rod_params, ctx));
  }
cleanup:
  if (err) {
    free(mat->solid_params);
    free(mat->rod_params);
    memset(mat, 0, sizeof(*mat));
  }
  return err;
}
