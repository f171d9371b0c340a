/* model_labels.json: what footfe sites and footfe compare need of a run's model beyond
 * result.vtu -- the names behind its bone indices, the rods' bundles, the rigid placement of the
 * foot frame, and the landmarks (load regions and ligament ends, with their nodes). Written by
 * every footfe run beside result.vtu; format FF_LABELS_FORMAT (docs/sites.md, "Files"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "footfe/io.h"
#include "footfe/sites.h"
#include "post/sites_private.h"

void ff_result_labels_init(ff_result_labels *L) {
  memset(L, 0, sizeof(*L));
  L->R[0] = L->R[4] = L->R[8] = 1;
}

void ff_result_labels_free(ff_result_labels *L) {
  if (!L) return;
  for (int b = 0; b < L->nbone; b++) free(L->bone[b]);
  for (int b = 0; b < L->nbundle; b++) free(L->bundle[b]);
  for (int k = 0; k < L->nlandmark; k++) {
    free(L->landmark[k].name);
    free(L->landmark[k].source);
    free(L->landmark[k].node);
  }
  free(L->bone);
  free(L->bundle);
  free(L->fascia);
  free(L->rod_bundle);
  free(L->landmark);
  ff_result_labels_init(L);
}

/* ---- writing ------------------------------------------------------------------------------ */

static cJSON *int_array(const int *v, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++) cJSON_AddItemToArray(a, cJSON_CreateNumber(v[i]));
  return a;
}

int ff_result_labels_write(const char *path, const ff_result_labels *L, ff_ctx *ctx) {
  int err = FF_OK;
  char *text = NULL;
  ff_outfile out = {0};
  cJSON *root = cJSON_CreateObject();
  FF_CHECK(ctx, root != NULL, FF_ERR_MEMORY, "out of memory (labels)");
  cJSON_AddStringToObject(root, "format", FF_LABELS_FORMAT);
  cJSON_AddStringToObject(root, "footfe_version", FF_VERSION);
  cJSON_AddStringToObject(root, "about",
                          "labels of the model of result.vtu beside this file (docs/sites.md): bone and bundle "
                          "names, rod bundles, landmarks with their nodes (0-based point indices of result.vtu); "
                          "result frame = R foot frame + t; mm");
  cJSON_AddNumberToObject(root, "nodes", L->nnode);
  cJSON_AddNumberToObject(root, "hex8_elements", L->nhex);
  cJSON_AddNumberToObject(root, "rod_elements", L->nrod);
  cJSON *fr = cJSON_AddObjectToObject(root, "foot_to_result");
  cJSON_AddItemToObject(fr, "R", cJSON_CreateDoubleArray(L->R, 9));
  cJSON_AddItemToObject(fr, "t", cJSON_CreateDoubleArray(L->t, 3));
  cJSON_AddItemToObject(root, "bones", cJSON_CreateStringArray((const char *const *)L->bone, L->nbone));
  cJSON *bu = cJSON_AddArrayToObject(root, "bundles");
  for (int b = 0; b < L->nbundle; b++) {
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", L->bundle[b]);
    cJSON_AddBoolToObject(e, "fascia", L->fascia[b]);
    cJSON_AddItemToArray(bu, e);
  }
  cJSON_AddItemToObject(root, "rod_bundle", int_array(L->rod_bundle, L->nrod));
  cJSON *lm = cJSON_AddArrayToObject(root, "landmarks");
  for (int k = 0; k < L->nlandmark; k++) {
    const ff_landmark *m = &L->landmark[k];
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", m->name);
    cJSON_AddStringToObject(e, "source", m->source);
    cJSON_AddStringToObject(e, "kind", m->kind == FF_LANDMARK_ROD ? "rod" : "load");
    if (m->bone >= 0) cJSON_AddStringToObject(e, "bone", L->bone[m->bone]);
    else cJSON_AddNullToObject(e, "bone");
    cJSON_AddBoolToObject(e, "active", m->active);
    cJSON_AddItemToObject(e, "at", cJSON_CreateDoubleArray(m->at, 3));
    cJSON_AddItemToObject(e, "nodes", int_array(m->node, m->nnode));
    cJSON_AddItemToArray(lm, e);
  }
  text = cJSON_PrintUnformatted(root);
  FF_CHECK(ctx, text != NULL, FF_ERR_MEMORY, "out of memory (labels)");
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FF_CHECK(ctx, fputs(text, out.fp) >= 0 && fputc('\n', out.fp) != EOF, FF_ERR_IO, "%s: write failed", path);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  free(text);
  cJSON_Delete(root);
  return err;
}

/* ---- reading ------------------------------------------------------------------------------ */

static int ints(const char *path, const cJSON *a, const char *what, int lo, int hi, int n, int *out, ff_ctx *ctx) {
  int err = FF_OK, i = 0;
  FF_CHECK(ctx, cJSON_IsArray(a) && cJSON_GetArraySize(a) == n, FF_ERR_INPUT,
           "%s: '%s' is not a list of %d numbers", path, what, n);
  const cJSON *e;
  cJSON_ArrayForEach(e, a) {
    FF_CHECK(ctx, cJSON_IsNumber(e) && e->valuedouble == floor(e->valuedouble) && e->valuedouble >= lo &&
                      e->valuedouble <= hi,
             FF_ERR_INPUT, "%s: '%s' entry %d is not a whole number in %d..%d", path, what, i, lo, hi);
    out[i++] = (int)e->valuedouble;
  }
cleanup:
  return err;
}

static int reals(const char *path, const cJSON *a, const char *what, int n, double *out, ff_ctx *ctx) {
  int err = FF_OK, i = 0;
  FF_CHECK(ctx, cJSON_IsArray(a) && cJSON_GetArraySize(a) == n, FF_ERR_INPUT,
           "%s: '%s' is not a list of %d numbers", path, what, n);
  const cJSON *e;
  cJSON_ArrayForEach(e, a) {
    FF_CHECK(ctx, cJSON_IsNumber(e) && isfinite(e->valuedouble), FF_ERR_INPUT, "%s: '%s' entry %d is not a number",
             path, what, i);
    out[i++] = e->valuedouble;
  }
cleanup:
  return err;
}

static int count(const char *path, const cJSON *root, const char *key, int *n, ff_ctx *ctx) {
  int err = FF_OK;
  const cJSON *e = cJSON_GetObjectItemCaseSensitive(root, key);
  FF_CHECK(ctx, cJSON_IsNumber(e) && e->valuedouble >= 0 && e->valuedouble < 2147483647.0 &&
                    e->valuedouble == floor(e->valuedouble),
           FF_ERR_INPUT, "%s: no count '%s'", path, key);
  *n = (int)e->valuedouble;
cleanup:
  return err;
}

static int names(const char *path, const cJSON *a, const char *what, char ***out, int *n, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, cJSON_IsArray(a), FF_ERR_INPUT, "%s: '%s' is not a list", path, what);
  *n = cJSON_GetArraySize(a);
  FF_CALLOC(ctx, *out, *n);
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, a) {
    const cJSON *s = cJSON_IsObject(e) ? cJSON_GetObjectItemCaseSensitive(e, "name") : e;
    FF_CHECK(ctx, cJSON_IsString(s) && s->valuestring[0], FF_ERR_INPUT, "%s: '%s' entry %d has no name", path, what, i);
    FF_TRY(ff_strdup(s->valuestring, &(*out)[i], ctx));
    i++;
  }
cleanup:
  return err;
}

static int landmark(const char *path, const cJSON *e, int k, ff_result_labels *L, ff_ctx *ctx) {
  int err = FF_OK;
  ff_landmark *m = &L->landmark[k];
  m->bone = -1;
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(e, "name"), *src = cJSON_GetObjectItemCaseSensitive(e, "source"),
              *kind = cJSON_GetObjectItemCaseSensitive(e, "kind"), *bone = cJSON_GetObjectItemCaseSensitive(e, "bone"),
              *act = cJSON_GetObjectItemCaseSensitive(e, "active"),
              *nodes = cJSON_GetObjectItemCaseSensitive(e, "nodes");
  FF_CHECK(ctx, cJSON_IsString(name) && cJSON_IsString(src) && cJSON_IsString(kind) && cJSON_IsBool(act),
           FF_ERR_INPUT, "%s: landmark %d lacks name, source, kind or active", path, k);
  FF_TRY(ff_strdup(name->valuestring, &m->name, ctx));
  FF_TRY(ff_strdup(src->valuestring, &m->source, ctx));
  FF_CHECK(ctx, !strcmp(kind->valuestring, "load") || !strcmp(kind->valuestring, "rod"), FF_ERR_INPUT,
           "%s: landmark '%s': kind '%s' (expected load or rod)", path, m->name, kind->valuestring);
  m->kind = strcmp(kind->valuestring, "rod") ? FF_LANDMARK_LOAD : FF_LANDMARK_ROD;
  m->active = cJSON_IsTrue(act);
  if (cJSON_IsString(bone)) {
    for (int b = 0; b < L->nbone; b++)
      if (!strcmp(L->bone[b], bone->valuestring)) m->bone = b;
    FF_CHECK(ctx, m->bone >= 0, FF_ERR_INPUT, "%s: landmark '%s' on unknown bone '%s'", path, m->name,
             bone->valuestring);
  }
  FF_TRY(reals(path, cJSON_GetObjectItemCaseSensitive(e, "at"), "at", 3, m->at, ctx));
  FF_CHECK(ctx, cJSON_IsArray(nodes), FF_ERR_INPUT, "%s: landmark '%s' without nodes", path, m->name);
  m->nnode = cJSON_GetArraySize(nodes);
  FF_CALLOC(ctx, m->node, m->nnode);
  FF_TRY(ints(path, nodes, "nodes", 0, L->nnode - 1, m->nnode, m->node, ctx));
cleanup:
  return err;
}

int ff_result_labels_read(const char *path, ff_result_labels *L, ff_ctx *ctx) {
  int err = FF_OK;
  char *text = NULL;
  cJSON *root = NULL;
  ff_result_labels_init(L);
  FF_TRY(ff_post_slurp(path, &text, NULL, ctx));
  root = cJSON_Parse(text);
  FF_CHECK(ctx, cJSON_IsObject(root), FF_ERR_INPUT, "%s: not a JSON object (garbled or truncated)", path);
  const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(root, "format");
  FF_CHECK(ctx, cJSON_IsString(fmt), FF_ERR_INPUT, "%s: no 'format' (not a footfe labels file)", path);
  FF_CHECK(ctx, !strcmp(fmt->valuestring, FF_LABELS_FORMAT), FF_ERR_INPUT,
           "%s: format '%s', this footfe (%s) reads '%s': re-run the case with this version", path, fmt->valuestring,
           FF_VERSION, FF_LABELS_FORMAT);
  FF_TRY(count(path, root, "nodes", &L->nnode, ctx));
  FF_TRY(count(path, root, "hex8_elements", &L->nhex, ctx));
  FF_TRY(count(path, root, "rod_elements", &L->nrod, ctx));
  const cJSON *fr = cJSON_GetObjectItemCaseSensitive(root, "foot_to_result");
  FF_CHECK(ctx, cJSON_IsObject(fr), FF_ERR_INPUT, "%s: no 'foot_to_result'", path);
  FF_TRY(reals(path, cJSON_GetObjectItemCaseSensitive(fr, "R"), "foot_to_result.R", 9, L->R, ctx));
  FF_TRY(reals(path, cJSON_GetObjectItemCaseSensitive(fr, "t"), "foot_to_result.t", 3, L->t, ctx));
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double d = 0;
      for (int k = 0; k < 3; k++) d += L->R[3 * k + i] * L->R[3 * k + j];
      FF_CHECK(ctx, fabs(d - (i == j)) < 1e-6, FF_ERR_INPUT, "%s: foot_to_result.R is not a rotation", path);
    }
  FF_TRY(names(path, cJSON_GetObjectItemCaseSensitive(root, "bones"), "bones", &L->bone, &L->nbone, ctx));
  const cJSON *bu = cJSON_GetObjectItemCaseSensitive(root, "bundles");
  FF_TRY(names(path, bu, "bundles", &L->bundle, &L->nbundle, ctx));
  FF_CALLOC(ctx, L->fascia, L->nbundle);
  {
    int i = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, bu) L->fascia[i++] = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "fascia"));
  }
  const cJSON *rb = cJSON_GetObjectItemCaseSensitive(root, "rod_bundle");
  FF_CHECK(ctx, cJSON_IsArray(rb) && cJSON_GetArraySize(rb) == L->nrod, FF_ERR_INPUT,
           "%s: 'rod_bundle' is not a list of %d numbers", path, L->nrod);
  FF_CALLOC(ctx, L->rod_bundle, L->nrod);
  FF_TRY(ints(path, rb, "rod_bundle", 0, L->nbundle > 0 ? L->nbundle - 1 : 0, L->nrod, L->rod_bundle, ctx));
  const cJSON *lm = cJSON_GetObjectItemCaseSensitive(root, "landmarks");
  FF_CHECK(ctx, cJSON_IsArray(lm), FF_ERR_INPUT, "%s: no 'landmarks' list", path);
  FF_CALLOC(ctx, L->landmark, cJSON_GetArraySize(lm));
  const cJSON *e;
  cJSON_ArrayForEach(e, lm) {
    FF_CHECK(ctx, cJSON_IsObject(e), FF_ERR_INPUT, "%s: landmark %d is not an object", path, L->nlandmark);
    L->nlandmark++;
    FF_TRY(landmark(path, e, L->nlandmark - 1, L, ctx));
  }
cleanup:
  free(text);
  cJSON_Delete(root);
  if (err) ff_result_labels_free(L);
  return err;
}
