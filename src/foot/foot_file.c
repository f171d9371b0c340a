/* Readers of the foot model file (footfe-foot-1, docs/foot_model.md) and of the tissue set
 * (docs/materials.md), on the shared YAML helpers of src/io/yaml_read.h. Every error names the
 * file, the line and column of the offending node (libyaml's marks, 1-based) and what was
 * expected. */
#include "footfe/foot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/yaml_read.h"

void ff_foot_init(ff_foot *f) {
  memset(f, 0, sizeof(*f));
  ff_foot_landmarks *L = &f->landmarks;
  f->scan.scale = 1.0;
  L->heel = L->talus = L->navicular = L->hallux = -1;
  for (int i = 0; i < 5; i++) L->metatarsal[i] = -1;
}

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
    for (int k = 0; k < f->bone[i].nmore; k++) free(f->bone[i].more[k]);
    free(f->bone[i].more);
  }
  free(f->bone);
  free(f->art);
  free(f->art_line);
  free(f->art_max_gap);
  free(f->art_slack);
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
  for (int k = 0; k < FF_FOOT_NMAT; k++) free(f->material[k].name);
  ff_foot_init(f);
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

static int bone_ref(ff_yaml *y, const ff_foot *f, const yaml_node_t *n, int *out) {
  int err = FF_OK;
  const char *s = NULL;
  FF_TRY(ff_yaml_string(y, n, "a bone name", &s));
  *out = ff_foot_find_bone(f, s);
  if (*out < 0) FF_YAML_FAIL(y, n, "unknown bone '%s' (expected a name from 'bones:')", s);
cleanup:
  return err;
}

static int read_bone(ff_yaml *y, ff_foot *f, const yaml_node_t *e, ff_foot_bone *b) {
  static const char *const keys[] = {"name", "file", "scale", "transform", NULL};
  int err = FF_OK;
  yaml_node_t *v[4];
  const char *name = NULL, *file = NULL;
  FF_TRY(ff_yaml_map(y, e, "a bone", keys, v));
  FF_TRY(ff_yaml_required(y, e, v[0], "name", "a bone"));
  FF_TRY(ff_yaml_required(y, e, v[1], "file", "a bone"));
  FF_TRY(ff_yaml_string(y, v[0], "the bone name", &name));
  if (ff_foot_find_bone(f, name) >= 0) FF_YAML_FAIL(y, v[0], "duplicate bone name '%s'", name);
  /* one surface, or a list of them for a bone made of several (a toe as its phalanges) */
  const int nfile = v[1]->type == YAML_SEQUENCE_NODE ? ff_yaml_len(v[1]) : 1;
  if (nfile < 1) FF_YAML_FAIL(y, v[1], "expected the bone's file name or a list of them, found an empty list");
  FF_TRY(ff_yaml_string(y, v[1]->type == YAML_SEQUENCE_NODE ? ff_yaml_at(y, v[1], 0) : v[1], "the bone's file name", &file));
  f->nbone++; /* counted from here on, so that ff_foot_free releases what follows on an error */
  b->line = (int)e->start_mark.line + 1;
  FF_TRY(ff_strdup(name, &b->name, y->ctx));
  FF_TRY(ff_yaml_resolve(y, file, &b->file));
  if (nfile > 1) {
    FF_CALLOC(y->ctx, b->more, nfile - 1);
    for (int k = 1; k < nfile; k++) {
      FF_TRY(ff_yaml_string(y, ff_yaml_at(y, v[1], k), "the bone's file name", &file));
      FF_TRY(ff_yaml_resolve(y, file, &b->more[k - 1]));
      b->nmore = k;
    }
  }
  b->scale = 1.0;
  if (v[2]) {
    FF_TRY(ff_yaml_double(y, v[2], "the bone's scale", &b->scale));
    if (!(b->scale > 0)) FF_YAML_FAIL(y, v[2], "expected a positive scale, found %g", b->scale);
  }
  if (v[3]) {
    FF_TRY(ff_yaml_want(y, v[3], YAML_SEQUENCE_NODE, "'transform' as 3 rows of 4 numbers"));
    if (ff_yaml_len(v[3]) != 3) FF_YAML_FAIL(y, v[3], "expected 'transform' as 3 rows of 4 numbers, found %d rows", ff_yaml_len(v[3]));
    for (int k = 0; k < 3; k++) FF_TRY(ff_yaml_vec(y, ff_yaml_at(y, v[3], k), "a transform row", 4, b->transform + 4 * k));
    b->has_transform = 1;
  }
cleanup:
  return err;
}

static int read_bones(ff_yaml *y, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, list, YAML_SEQUENCE_NODE, "'bones' as a list of {name, file, scale, transform}"));
  int n = ff_yaml_len(list);
  if (n == 0) FF_YAML_FAIL(y, list, "expected at least one bone in 'bones'");
  FF_CALLOC(y->ctx, f->bone, n);
  for (int i = 0; i < n; i++) FF_TRY(read_bone(y, f, ff_yaml_at(y, list, i), &f->bone[i]));
cleanup:
  return err;
}

static int read_arts(ff_yaml *y, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, list, YAML_SEQUENCE_NODE, "'articulations' as a list of [bone, bone] pairs"));
  int n = ff_yaml_len(list);
  FF_CALLOC(y->ctx, f->art, 2 * (size_t)n + 1);
  FF_CALLOC(y->ctx, f->art_line, (size_t)n + 1);
  FF_CALLOC(y->ctx, f->art_max_gap, (size_t)n + 1);
  FF_CALLOC(y->ctx, f->art_slack, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *e = ff_yaml_at(y, list, i);
    int a, b;
    FF_TRY(ff_yaml_want(y, e, YAML_SEQUENCE_NODE, "an articulation [bone, bone]"));
    if (ff_yaml_len(e) != 2 && ff_yaml_len(e) != 3)
      FF_YAML_FAIL(y, e, "expected an articulation as [bone, bone] or [bone, bone, {max_gap: MM, slack: MM}], found %d items",
                   ff_yaml_len(e));
    f->art_slack[i] = -1;
    if (ff_yaml_len(e) == 3) {
      static const char *const jk[] = {"max_gap", "slack", NULL};
      yaml_node_t *jv[2];
      FF_TRY(ff_yaml_map(y, ff_yaml_at(y, e, 2), "the joint's cartilage options", jk, jv));
      if (jv[0]) {
        FF_TRY(ff_yaml_double(y, jv[0], "the joint's max_gap (mm)", &f->art_max_gap[i]));
        if (!(f->art_max_gap[i] > 0 && f->art_max_gap[i] <= 50))
          FF_YAML_FAIL(y, jv[0], "max_gap must be in (0, 50] mm, found %g", f->art_max_gap[i]);
      }
      if (jv[1]) {
        FF_TRY(ff_yaml_double(y, jv[1], "the joint's slack (mm)", &f->art_slack[i]));
        if (!(f->art_slack[i] >= 0 && f->art_slack[i] <= 20))
          FF_YAML_FAIL(y, jv[1], "slack must be in [0, 20] mm, found %g", f->art_slack[i]);
      }
    }
    FF_TRY(bone_ref(y, f, ff_yaml_at(y, e, 0), &a));
    FF_TRY(bone_ref(y, f, ff_yaml_at(y, e, 1), &b));
    if (a == b) FF_YAML_FAIL(y, e, "an articulation joins two different bones ('%s' twice)", f->bone[a].name);
    for (int j = 0; j < i; j++)
      if ((f->art[2 * j] == a && f->art[2 * j + 1] == b) || (f->art[2 * j] == b && f->art[2 * j + 1] == a))
        FF_YAML_FAIL(y, e, "duplicate articulation [%s, %s]", f->bone[a].name, f->bone[b].name);
    f->art[2 * i] = a;
    f->art[2 * i + 1] = b;
    f->art_line[i] = (int)e->start_mark.line + 1;
    f->nart++;
  }
cleanup:
  return err;
}

static int read_covers(ff_yaml *y, ff_foot *f, const yaml_node_t *list) {
  static const char *const ckeys[] = {"bone", "aspect", "thickness", NULL};
  int err = FF_OK;
  ff_foot_fatpad *fp = &f->fat;
  FF_TRY(ff_yaml_want(y, list, YAML_SEQUENCE_NODE, "'covers' as a list of {bone, aspect}"));
  int n = ff_yaml_len(list);
  FF_CALLOC(y->ctx, fp->cover, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *e = ff_yaml_at(y, list, i), *c[3];
    const char *a = NULL;
    FF_TRY(ff_yaml_map(y, e, "a fat-pad cover", ckeys, c));
    FF_TRY(ff_yaml_required(y, e, c[0], "bone", "a fat-pad cover"));
    FF_TRY(ff_yaml_required(y, e, c[1], "aspect", "a fat-pad cover"));
    FF_TRY(bone_ref(y, f, c[0], &fp->cover[i].bone));
    FF_TRY(ff_yaml_string(y, c[1], "an aspect", &a));
    if (!strcmp(a, "plantar")) fp->cover[i].aspect = FF_ASPECT_PLANTAR;
    else if (!strcmp(a, "plantar_head")) fp->cover[i].aspect = FF_ASPECT_PLANTAR_HEAD;
    else if (!strcmp(a, "plantar_layer")) fp->cover[i].aspect = FF_ASPECT_PLANTAR_LAYER;
    else FF_YAML_FAIL(y, c[1], "unknown aspect '%s' (expected plantar, plantar_head or plantar_layer)", a);
    if ((fp->cover[i].aspect == FF_ASPECT_PLANTAR_LAYER) != (c[2] != NULL))
      FF_YAML_FAIL(y, c[2] ? c[2] : e, "a 'thickness' goes with aspect plantar_layer, and only there");
    if (c[2]) {
      FF_TRY(ff_yaml_double(y, c[2], "the layer's 'thickness'", &fp->cover[i].thickness));
      if (!(fp->cover[i].thickness > 0)) FF_YAML_FAIL(y, c[2], "expected a 'thickness' > 0, found %g", fp->cover[i].thickness);
    }
    fp->ncover++;
  }
cleanup:
  return err;
}

static int read_fatpad(ff_yaml *y, ff_foot *f, const yaml_node_t *m) {
  static const char *const keys[] = {"covers", "ground_z", "x_range", "side_margin", "thickness_heel",
                                     "thickness_metatarsal_heads", NULL};
  int err = FF_OK;
  yaml_node_t *v[6];
  ff_foot_fatpad *fp = &f->fat;
  FF_TRY(ff_yaml_map(y, m, "'fat_pad'", keys, v));
  FF_TRY(ff_yaml_required(y, m, v[0], "covers", "'fat_pad'"));
  FF_TRY(read_covers(y, f, v[0]));
  fp->side_margin = 10.0;
  if (v[1]) FF_TRY(ff_yaml_double(y, v[1], "'ground_z'", &fp->ground_z));
  if (v[2]) {
    FF_TRY(ff_yaml_vec(y, v[2], "'x_range'", 2, fp->x_range));
    if (!(fp->x_range[0] < fp->x_range[1])) FF_YAML_FAIL(y, v[2], "expected 'x_range' as [xmin, xmax] with xmin < xmax");
    fp->has_x_range = 1;
  }
  if (v[3]) {
    FF_TRY(ff_yaml_double(y, v[3], "'side_margin'", &fp->side_margin));
    if (fp->side_margin < 0) FF_YAML_FAIL(y, v[3], "expected a 'side_margin' >= 0, found %g", fp->side_margin);
  }
  if (v[4]) FF_TRY(ff_yaml_double(y, v[4], "'thickness_heel'", &fp->thickness_heel));
  if (v[5]) {
    FF_TRY(ff_yaml_vec(y, v[5], "'thickness_metatarsal_heads'", 5, fp->thickness_mth));
    fp->nthickness_mth = 5;
  }
cleanup:
  return err;
}

/* One part {bone, at, radius[, weight]}. */
static int read_part(ff_yaml *y, const ff_foot *f, const yaml_node_t *e, ff_foot_part *p) {
  static const char *const keys[] = {"bone", "at", "radius", "weight", NULL};
  int err = FF_OK;
  yaml_node_t *v[4];
  FF_TRY(ff_yaml_map(y, e, "a region {bone, at, radius}", keys, v));
  FF_TRY(ff_yaml_required(y, e, v[0], "bone", "a region"));
  FF_TRY(ff_yaml_required(y, e, v[1], "at", "a region"));
  FF_TRY(ff_yaml_required(y, e, v[2], "radius", "a region"));
  FF_TRY(bone_ref(y, f, v[0], &p->bone));
  FF_TRY(ff_yaml_vec(y, v[1], "'at' [x, y, z]", 3, p->at));
  FF_TRY(ff_yaml_double(y, v[2], "'radius'", &p->radius));
  if (!(p->radius > 0)) FF_YAML_FAIL(y, v[2], "expected a positive 'radius', found %g", p->radius);
  p->weight = 1.0;
  if (v[3]) {
    FF_TRY(ff_yaml_double(y, v[3], "'weight'", &p->weight));
    if (!(p->weight > 0)) FF_YAML_FAIL(y, v[3], "expected a positive 'weight', found %g", p->weight);
  }
  p->line = (int)e->start_mark.line + 1;
cleanup:
  return err;
}

/* A region: one part (a map) or a non-empty list of parts. */
static int read_region(ff_yaml *y, const ff_foot *f, const yaml_node_t *n, ff_foot_region *g) {
  int err = FF_OK;
  if (n && n->type == YAML_MAPPING_NODE) {
    FF_CALLOC(y->ctx, g->part, 1);
    g->npart = 1;
    FF_TRY(read_part(y, f, n, g->part));
    goto cleanup;
  }
  FF_TRY(ff_yaml_want(y, n, YAML_SEQUENCE_NODE, "a region {bone, at, radius} or a list of them"));
  int k = ff_yaml_len(n);
  if (k == 0) FF_YAML_FAIL(y, n, "expected at least one part in the region");
  FF_CALLOC(y->ctx, g->part, k);
  for (int i = 0; i < k; i++) {
    FF_TRY(read_part(y, f, ff_yaml_at(y, n, i), &g->part[i]));
    g->npart++;
  }
cleanup:
  return err;
}

static int read_ligament(ff_yaml *y, ff_foot *f, int i, const yaml_node_t *e) {
  static const char *const keys[] = {"name", "from", "to", "rods", "law", "fascia", NULL};
  int err = FF_OK;
  yaml_node_t *v[6];
  const char *name = NULL, *law = NULL;
  FF_TRY(ff_yaml_map(y, e, "a ligament", keys, v));
  for (int k = 0; k < 4; k++) FF_TRY(ff_yaml_required(y, e, v[k], keys[k], "a ligament"));
  ff_foot_ligament *L = &f->lig[i];
  f->nlig++;
  FF_TRY(ff_yaml_string(y, v[0], "the ligament name", &name));
  for (int j = 0; j < i; j++)
    if (!strcmp(f->lig[j].name, name)) FF_YAML_FAIL(y, v[0], "duplicate ligament name '%s'", name);
  FF_TRY(ff_strdup(name, &L->name, y->ctx));
  FF_TRY(read_region(y, f, v[1], &L->from));
  FF_TRY(read_region(y, f, v[2], &L->to));
  FF_TRY(ff_yaml_int(y, v[3], "'rods'", 1, &L->rods));
  if (L->rods < L->from.npart || L->rods < L->to.npart)
    FF_YAML_FAIL(y, v[3], "expected at least one rod per region part (%d rods, %d and %d parts)", L->rods, L->from.npart,
                 L->to.npart);
  L->law = FF_LAW_LIGAMENT;
  if (v[4]) {
    FF_TRY(ff_yaml_string(y, v[4], "a ligament law", &law));
    if (!strcmp(law, "ligament")) L->law = FF_LAW_LIGAMENT;
    else if (!strcmp(law, "plantar_fascia")) L->law = FF_LAW_PLANTAR_FASCIA;
    else FF_YAML_FAIL(y, v[4], "unknown law '%s' (expected ligament or plantar_fascia)", law);
  }
  if (v[5]) FF_TRY(ff_yaml_bool(y, v[5], "'fascia'", &L->fascia));
cleanup:
  return err;
}

static int read_ligaments(ff_yaml *y, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, list, YAML_SEQUENCE_NODE, "'ligaments' as a list of bundles"));
  int n = ff_yaml_len(list);
  FF_CALLOC(y->ctx, f->lig, (size_t)n + 1);
  for (int i = 0; i < n; i++) FF_TRY(read_ligament(y, f, i, ff_yaml_at(y, list, i)));
cleanup:
  return err;
}

static int read_regions(ff_yaml *y, ff_foot *f, const yaml_node_t *m) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, m, YAML_MAPPING_NODE, "'regions' as a map of name: [parts]"));
  int n = (int)(m->data.mapping.pairs.top - m->data.mapping.pairs.start);
  FF_CALLOC(y->ctx, f->region, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_pair_t *p = m->data.mapping.pairs.start + i;
    yaml_node_t *k = ff_yaml_node(y, p->key), *v = ff_yaml_node(y, p->value);
    const char *name = NULL;
    FF_TRY(ff_yaml_string(y, k, "a region name", &name));
    if (ff_foot_find_region(f, name) >= 0) FF_YAML_FAIL(y, k, "duplicate region name '%s'", name);
    ff_foot_region *g = &f->region[f->nregion++];
    FF_TRY(ff_strdup(name, &g->name, y->ctx));
    FF_TRY(read_region(y, f, v, g));
  }
cleanup:
  return err;
}

static int read_plantar(ff_yaml *y, ff_foot *f, const yaml_node_t *list) {
  static const char *const keys[] = {"name", "x", "y", NULL};
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, list, YAML_SEQUENCE_NODE, "'plantar_regions' as a list of {name, x, y}"));
  int n = ff_yaml_len(list);
  FF_CALLOC(y->ctx, f->plantar, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *e = ff_yaml_at(y, list, i), *v[3];
    const char *name = NULL;
    FF_TRY(ff_yaml_map(y, e, "a plantar region", keys, v));
    for (int k = 0; k < 3; k++) FF_TRY(ff_yaml_required(y, e, v[k], keys[k], "a plantar region"));
    FF_TRY(ff_yaml_string(y, v[0], "the plantar region name", &name));
    for (int j = 0; j < i; j++)
      if (!strcmp(f->plantar[j].name, name)) FF_YAML_FAIL(y, v[0], "duplicate plantar region name '%s'", name);
    ff_foot_box *b = &f->plantar[f->nplantar++];
    FF_TRY(ff_strdup(name, &b->name, y->ctx));
    FF_TRY(ff_yaml_vec(y, v[1], "'x' [x0, x1]", 2, b->x));
    FF_TRY(ff_yaml_vec(y, v[2], "'y' [y0, y1]", 2, b->y));
    if (!(b->x[0] < b->x[1])) FF_YAML_FAIL(y, v[1], "expected 'x' as [x0, x1] with x0 < x1");
    if (!(b->y[0] < b->y[1])) FF_YAML_FAIL(y, v[2], "expected 'y' as [y0, y1] with y0 < y1");
  }
cleanup:
  return err;
}

static int read_axis(ff_yaml *y, const yaml_node_t *e, const char *what, const char *extra_key, yaml_node_t **extra,
                     ff_foot_axis *a) {
  const char *keys[4] = {"point", "axis", extra_key, NULL};
  int err = FF_OK;
  yaml_node_t *v[3];
  FF_TRY(ff_yaml_map(y, e, what, keys, v));
  FF_TRY(ff_yaml_required(y, e, v[0], "point", what));
  FF_TRY(ff_yaml_required(y, e, v[1], "axis", what));
  if (extra_key) {
    FF_TRY(ff_yaml_required(y, e, v[2], extra_key, what));
    *extra = v[2];
  }
  FF_TRY(ff_yaml_vec(y, v[0], "'point' [x, y, z]", 3, a->point));
  FF_TRY(ff_yaml_vec(y, v[1], "'axis' [x, y, z]", 3, a->axis));
  double len = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
  if (!(len > 1e-12)) FF_YAML_FAIL(y, v[1], "expected a non-zero 'axis'");
  for (int k = 0; k < 3; k++) a->axis[k] /= len;
  a->set = 1;
cleanup:
  return err;
}

static int read_mtp(ff_yaml *y, ff_foot *f, const yaml_node_t *list) {
  int err = FF_OK;
  ff_foot_positioning *p = &f->pos;
  FF_TRY(ff_yaml_want(y, list, YAML_SEQUENCE_NODE, "'mtp' as a list of {toe, point, axis}"));
  int n = ff_yaml_len(list);
  FF_CALLOC(y->ctx, p->mtp_toe, (size_t)n + 1);
  FF_CALLOC(y->ctx, p->mtp, (size_t)n + 1);
  for (int i = 0; i < n; i++) {
    yaml_node_t *toe = NULL;
    FF_TRY(read_axis(y, ff_yaml_at(y, list, i), "an MTP axis", "toe", &toe, &p->mtp[i]));
    FF_TRY(bone_ref(y, f, toe, &p->mtp_toe[i]));
    for (int j = 0; j < i; j++)
      if (p->mtp_toe[j] == p->mtp_toe[i]) FF_YAML_FAIL(y, toe, "duplicate MTP axis for '%s'", f->bone[p->mtp_toe[i]].name);
    p->nmtp++;
  }
cleanup:
  return err;
}

static int read_positioning(ff_yaml *y, ff_foot *f, const yaml_node_t *m) {
  static const char *const keys[] = {"mtp", "ankle", "heel_pivot", "forefoot_pivot", NULL};
  int err = FF_OK;
  yaml_node_t *v[4];
  ff_foot_positioning *p = &f->pos;
  FF_TRY(ff_yaml_map(y, m, "'positioning'", keys, v));
  if (v[0]) FF_TRY(read_mtp(y, f, v[0]));
  if (v[1]) FF_TRY(read_axis(y, v[1], "'ankle'", NULL, NULL, &p->ankle));
  if (v[2]) FF_TRY(read_axis(y, v[2], "'heel_pivot'", NULL, NULL, &p->heel_pivot));
  if (v[3]) FF_TRY(read_axis(y, v[3], "'forefoot_pivot'", NULL, NULL, &p->forefoot_pivot));
cleanup:
  return err;
}

/* 'units': each one given must be footfe's. */
static int read_units(ff_yaml *y, const yaml_node_t *m) {
  static const char *const ukeys[] = {"length", "force", "stress", "time", NULL};
  static const char *const uval[] = {"mm", "N", "MPa", "s"};
  int err = FF_OK;
  yaml_node_t *u[4];
  FF_TRY(ff_yaml_map(y, m, "'units'", ukeys, u));
  for (int k = 0; k < 4; k++) {
    const char *s = NULL;
    if (!u[k]) continue;
    FF_TRY(ff_yaml_string(y, u[k], "a unit", &s));
    if (strcmp(s, uval[k])) FF_YAML_FAIL(y, u[k], "unsupported %s unit '%s' (expected %s)", ukeys[k], s, uval[k]);
  }
cleanup:
  return err;
}

const char *const ff_foot_material_key[FF_FOOT_NMAT] = {"bone", "cartilage", "fat_pad", "ligament", "plantar_fascia"};

/* 'materials': the tissue-set entry of each tissue, by default the entry of the tissue's name. */
static int read_materials(ff_yaml *y, ff_foot *f, const yaml_node_t *m) {
  const char *keys[FF_FOOT_NMAT + 1];
  int err = FF_OK;
  yaml_node_t *v[FF_FOOT_NMAT];
  for (int k = 0; k < FF_FOOT_NMAT; k++) keys[k] = ff_foot_material_key[k], v[k] = NULL;
  keys[FF_FOOT_NMAT] = NULL;
  if (m) FF_TRY(ff_yaml_map(y, m, "'materials'", keys, v));
  for (int k = 0; k < FF_FOOT_NMAT; k++) {
    const char *name = ff_foot_material_key[k];
    if (v[k]) {
      FF_TRY(ff_yaml_string(y, v[k], "a material name of the tissue set", &name));
      f->material[k].line = (int)v[k]->start_mark.line + 1;
      f->material[k].col = (int)v[k]->start_mark.column + 1;
    }
    FF_TRY(ff_strdup(name, &f->material[k].name, y->ctx));
  }
cleanup:
  return err;
}

/* 'landmarks': the bones the dimensions are measured on; each absent one is the default foot's
 * bone of that name if the model has it, else -1 (not measured). */
static int read_landmarks(ff_yaml *y, ff_foot *f, const yaml_node_t *m) {
  static const char *const keys[] = {"heel", "talus", "navicular", "hallux", "metatarsals", NULL};
  static const char *const dflt[] = {"calcaneus", "talus", "navicular", "toe_1"};
  int err = FF_OK;
  yaml_node_t *v[5] = {NULL};
  ff_foot_landmarks *L = &f->landmarks;
  int *one[4] = {&L->heel, &L->talus, &L->navicular, &L->hallux};
  if (m) FF_TRY(ff_yaml_map(y, m, "'landmarks'", keys, v));
  for (int k = 0; k < 4; k++) {
    if (v[k]) FF_TRY(bone_ref(y, f, v[k], one[k]));
    else *one[k] = ff_foot_find_bone(f, dflt[k]);
  }
  if (v[4]) {
    FF_TRY(ff_yaml_want(y, v[4], YAML_SEQUENCE_NODE, "'metatarsals' as a list of the 5 metatarsals, 1st to 5th"));
    if (ff_yaml_len(v[4]) != 5)
      FF_YAML_FAIL(y, v[4], "expected 'metatarsals' as a list of the 5 metatarsals, 1st to 5th, found %d items",
                   ff_yaml_len(v[4]));
    for (int i = 0; i < 5; i++) FF_TRY(bone_ref(y, f, ff_yaml_at(y, v[4], i), &L->metatarsal[i]));
  } else {
    for (int i = 0; i < 5; i++) {
      char name[16];
      snprintf(name, sizeof(name), "metatarsal_%d", i + 1);
      L->metatarsal[i] = ff_foot_find_bone(f, name);
    }
  }
cleanup:
  return err;
}

/* scan: {scale: S, transform: auto | [[a, b, c, t], ...3 rows]} */
static int read_scan(ff_yaml *y, ff_foot *f, const yaml_node_t *m) {
  static const char *const keys[] = {"scale", "transform", NULL};
  int err = FF_OK;
  yaml_node_t *v[2];
  FF_TRY(ff_yaml_map(y, m, "'scan'", keys, v));
  if (v[0]) {
    FF_TRY(ff_yaml_double(y, v[0], "the scan's scale", &f->scan.scale));
    if (!(f->scan.scale > 0)) FF_YAML_FAIL(y, v[0], "expected a positive scale (file units to mm), found %g", f->scan.scale);
  }
  if (v[1] && ff_yaml_is(v[1], "auto")) {
    f->scan.automatic = 1;
  } else if (v[1]) {
    FF_TRY(ff_yaml_want(y, v[1], YAML_SEQUENCE_NODE, "'transform' as 'auto' or 3 rows of 4 numbers"));
    if (ff_yaml_len(v[1]) != 3)
      FF_YAML_FAIL(y, v[1], "expected 'transform' as 'auto' or 3 rows of 4 numbers, found %d rows", ff_yaml_len(v[1]));
    for (int k = 0; k < 3; k++) FF_TRY(ff_yaml_vec(y, ff_yaml_at(y, v[1], k), "a transform row", 4, f->scan.transform + 4 * k));
    f->scan.has_transform = 1;
  }
cleanup:
  return err;
}

static int read_foot(ff_yaml *y, ff_foot *f, const yaml_node_t *root) {
  static const char *const keys[] = {"format",  "units",           "frame",       "bones",     "articulations",
                                     "fat_pad", "ligaments",       "regions",     "plantar_regions",
                                     "positioning", "materials",   "landmarks",   "scan",      NULL};
  int err = FF_OK;
  yaml_node_t *v[13];
  const char *fmt = NULL;
  FF_TRY(ff_yaml_map(y, root, "the foot model file", keys, v));
  FF_TRY(ff_yaml_required(y, root, v[0], "format", "the foot model file"));
  FF_TRY(ff_yaml_string(y, v[0], "'format'", &fmt));
  if (strcmp(fmt, "footfe-foot-1")) FF_YAML_FAIL(y, v[0], "unknown format '%s' (expected footfe-foot-1)", fmt);
  FF_TRY(ff_strdup(fmt, &f->format, y->ctx));
  if (v[1]) FF_TRY(read_units(y, v[1]));
  if (v[2]) FF_TRY(ff_yaml_want(y, v[2], YAML_SCALAR_NODE, "'frame' as a text"));
  FF_TRY(ff_yaml_required(y, root, v[3], "bones", "the foot model file"));
  FF_TRY(read_bones(y, f, v[3]));
  FF_TRY(ff_yaml_required(y, root, v[4], "articulations", "the foot model file"));
  FF_TRY(read_arts(y, f, v[4]));
  if (v[5]) FF_TRY(read_fatpad(y, f, v[5]));
  if (v[6]) FF_TRY(read_ligaments(y, f, v[6]));
  if (v[7]) FF_TRY(read_regions(y, f, v[7]));
  if (v[8]) FF_TRY(read_plantar(y, f, v[8]));
  if (v[9]) FF_TRY(read_positioning(y, f, v[9]));
  FF_TRY(read_materials(y, f, v[10]));
  FF_TRY(read_landmarks(y, f, v[11]));
  if (v[12]) FF_TRY(read_scan(y, f, v[12]));
cleanup:
  return err;
}

int ff_foot_read(const char *path, ff_foot *f, ff_ctx *ctx) {
  int err = FF_OK;
  ff_yaml y;
  yaml_node_t *root = NULL;
  ff_foot_init(f);
  FF_TRY(ff_yaml_open(&y, path, &root, ctx));
  FF_TRY(ff_strdup(path, &f->path, ctx));
  FF_TRY(read_foot(&y, f, root));
cleanup:
  ff_yaml_close(&y);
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
static int tissue_pair(ff_yaml *y, ff_tissue *ti, const yaml_node_pair_t *p, yaml_node_t **name, yaml_node_t **law) {
  int err = FF_OK;
  yaml_node_t *k = ff_yaml_node(y, p->key), *val = ff_yaml_node(y, p->value);
  const char *ks = NULL;
  double x, dummy;
  FF_TRY(ff_yaml_string(y, k, "a key name", &ks));
  if (!strcmp(ks, "name") || !strcmp(ks, "law")) {
    yaml_node_t **slot = ks[0] == 'n' ? name : law;
    if (*slot) FF_YAML_FAIL(y, k, "duplicate key '%s' in a material", ks);
    *slot = val;
    goto cleanup;
  }
  FF_TRY(ff_yaml_double(y, val, ks, &x));
  if (!strcmp(ks, "scale")) {
    if (!(x > 0)) FF_YAML_FAIL(y, val, "expected a positive 'scale', found %g", x);
    ti->scale = x;
    goto cleanup;
  }
  if (ff_params_find(&ti->params, ks, &dummy)) FF_YAML_FAIL(y, k, "duplicate key '%s' in a material", ks);
  if (ti->params.n >= (int)(sizeof(ti->params.item) / sizeof(ti->params.item[0])))
    FF_YAML_FAIL(y, k, "too many parameters in a material");
  if (strlen(ks) >= sizeof(ti->params.item[0].name)) FF_YAML_FAIL(y, k, "parameter name '%s' too long", ks);
  FF_TRY(ff_params_set(&ti->params, ks, x, y->ctx));
cleanup:
  return err;
}

static int read_tissue(ff_yaml *y, ff_tissues *t, const yaml_node_t *e) {
  int err = FF_OK;
  yaml_node_t *name = NULL, *law = NULL;
  const char *ns = NULL, *ls = NULL;
  ff_material mat = {0};
  FF_TRY(ff_yaml_want(y, e, YAML_MAPPING_NODE, "a material {name, law, parameters...}"));
  ff_tissue *ti = &t->item[t->n++];
  ti->scale = 1.0;
  size_t n = strlen(y->path) + 48;
  FF_CALLOC(y->ctx, ti->where, n);
  snprintf(ti->where, n, "%s:%zu:%zu", y->path, e->start_mark.line + 1, e->start_mark.column + 1);
  ti->params.where = ti->where;
  for (yaml_node_pair_t *p = e->data.mapping.pairs.start; p < e->data.mapping.pairs.top; p++)
    FF_TRY(tissue_pair(y, ti, p, &name, &law));
  FF_TRY(ff_yaml_required(y, e, name, "name", "a material"));
  FF_TRY(ff_yaml_required(y, e, law, "law", "a material"));
  FF_TRY(ff_yaml_string(y, name, "the material name", &ns));
  if (ff_tissues_find(t, ns) >= 0) FF_YAML_FAIL(y, name, "duplicate material name '%s'", ns);
  FF_TRY(ff_yaml_string(y, law, "a material law", &ls));
  if (!ff_solid_find(ls) && !ff_rod_find(ls))
    FF_YAML_FAIL(y, law, "unknown law '%s' (expected a registered solid or rod law, docs/materials.md)", ls);
  FF_TRY(ff_strdup(ns, &ti->name, y->ctx));
  FF_TRY(ff_strdup(ls, &ti->law, y->ctx));
  /* Check the parameters now, so that errors point at the file rather than at the build. */
  FF_TRY(ff_tissue_material(ti, &mat, y->ctx));
cleanup:
  free(mat.solid_params);
  free(mat.rod_params);
  return err;
}

int ff_tissues_read(const char *path, ff_tissues *t, ff_ctx *ctx) {
  static const char *const keys[] = {"materials", NULL};
  int err = FF_OK;
  ff_yaml y;
  yaml_node_t *root = NULL, *v[1];
  ff_tissues_init(t);
  FF_TRY(ff_yaml_open(&y, path, &root, ctx));
  FF_TRY(ff_strdup(path, &t->path, ctx));
  FF_TRY(ff_yaml_map(&y, root, "the tissue file", keys, v));
  FF_TRY(ff_yaml_required(&y, root, v[0], "materials", "the tissue file"));
  FF_TRY(ff_yaml_want(&y, v[0], YAML_SEQUENCE_NODE, "'materials' as a list of {name, law, parameters...}"));
  int n = ff_yaml_len(v[0]);
  FF_CALLOC(ctx, t->item, n);
  for (int i = 0; i < n; i++) FF_TRY(read_tissue(&y, t, ff_yaml_at(&y, v[0], i)));
cleanup:
  ff_yaml_close(&y);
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
