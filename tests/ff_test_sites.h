/* Synthetic results for the tests of footfe sites and footfe compare: bones as boxes of hex8
 * (structured grids, element size h), an optional fat-pad box, a rod bundle between two bones,
 * landmarks, a von Mises field from a function; built in memory as an ff_result_dir and
 * written as a footfe run directory (result.vtu through ff_vtu_write, model_labels.json,
 * summary.json). Header-only, test use only. */
#ifndef FF_TEST_SITES_H
#define FF_TEST_SITES_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "footfe/foot.h"
#include "footfe/io.h"
#include "footfe/mesh.h"
#include "footfe/model.h"
#include "footfe/result.h"
#include "footfe/sites.h"

#define TS_MAX_BOX 8

/* A box of elements: its lower corner in the foot frame, its size in elements, its tissue and
 * (bone tissue) its bone's name. */
typedef struct ts_box {
  const char *bone;     /* NULL for a fat-pad box */
  double lo[3];
  int n[3];
} ts_box;

typedef double (*ts_field_fn)(const double c[3], int bone, void *data);

typedef struct ts_spec {
  double h;
  int nbox;
  ts_box box[TS_MAX_BOX];
  const char *name;      /* case name */
  const char *subphase;  /* recorded as summary's "subphase" (NULL: not recorded) */
  ts_field_fn vm;        /* element von Mises from the centroid (foot frame) and the bone index (-1 pad) */
  void *vm_data;
  double incline_deg;    /* the result frame: the foot turned about y by this (0: the foot frame) */
  int rod;               /* 1: a bundle 'test_ligament' of 3 rods from bone 0's top to bone 1's bottom */
  double rod_force;      /* each rod's force (N) */
  double grf_z, plantar_peak, contact_area;
} ts_spec;

static inline void ts_spec_default(ts_spec *s) {
  memset(s, 0, sizeof(*s));
  s->h = 2.0;
  s->name = "synthetic";
  s->grf_z = 600, s->plantar_peak = 0.2, s->contact_area = 5000;
}

static inline char *ts_dup(const char *s) {
  size_t n = strlen(s) + 1;
  char *p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

/* The result frame = R foot + t: a turn about y (through the origin). */
static inline void ts_rotation(double deg, double R[9]) {
  double a = deg * M_PI / 180, c = cos(a), s = sin(a);
  double M[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  memcpy(R, M, sizeof(M));
}

/* Build the result in memory (r initialised here; free with ff_result_dir_free). 0 on success. */
static inline int ts_build(const ts_spec *sp, ff_result_dir *r) {
  ff_result_dir_init(r);
  r->dir = ts_dup("(in memory)");
  r->name = ts_dup(sp->name);
  r->version = ts_dup(FF_VERSION);
  r->subphase = sp->subphase ? ts_dup(sp->subphase) : NULL;
  r->converged = 1;
  r->h_case = sp->h;
  ff_result_labels *L = &r->labels;
  ts_rotation(sp->incline_deg, L->R);
  int nn = 0, nh = 0;
  for (int b = 0; b < sp->nbox; b++) {
    const int *n = sp->box[b].n;
    nn += (n[0] + 1) * (n[1] + 1) * (n[2] + 1), nh += n[0] * n[1] * n[2];
  }
  r->nnode = nn, r->nhex = nh;
  r->x = calloc(3 * (size_t)nn, sizeof(double));
  r->u = calloc(3 * (size_t)nn, sizeof(double));
  r->hex = calloc(8 * (size_t)nh, sizeof(int));
  r->vm = calloc((size_t)nh, sizeof(double));
  r->bone = calloc((size_t)nh, sizeof(int));
  r->tissue = calloc((size_t)nh, sizeof(int));
  L->bone = calloc(TS_MAX_BOX, sizeof(char *));
  int *first = calloc(TS_MAX_BOX, sizeof(int));
  if (!r->x || !r->hex || !r->vm || !r->bone || !r->tissue || !L->bone || !first) return 1;
  int v0 = 0, e0 = 0;
  for (int b = 0; b < sp->nbox; b++) {
    const ts_box *B = &sp->box[b];
    int bone = -1;
    if (B->bone) {
      for (int k = 0; k < L->nbone; k++)
        if (!strcmp(L->bone[k], B->bone)) bone = k;
      if (bone < 0) bone = L->nbone, L->bone[L->nbone++] = ts_dup(B->bone);
    }
    first[b] = v0;
    const int nx = B->n[0], ny = B->n[1], nz = B->n[2];
    for (int k = 0; k <= nz; k++)
      for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
          double pf[3] = {B->lo[0] + i * sp->h, B->lo[1] + j * sp->h, B->lo[2] + k * sp->h};
          double *p = r->x + 3 * (size_t)(v0 + i + (nx + 1) * (j + (ny + 1) * k));
          for (int a = 0; a < 3; a++) p[a] = L->R[3 * a] * pf[0] + L->R[3 * a + 1] * pf[1] + L->R[3 * a + 2] * pf[2];
        }
#define TS_N(i, j, k) (v0 + (i) + (nx + 1) * ((j) + (ny + 1) * (k)))
    for (int k = 0; k < nz; k++)
      for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
          int *h = r->hex + 8 * (size_t)e0;
          int c[8] = {TS_N(i, j, k),         TS_N(i + 1, j, k),         TS_N(i + 1, j + 1, k),
                      TS_N(i, j + 1, k),     TS_N(i, j, k + 1),         TS_N(i + 1, j, k + 1),
                      TS_N(i + 1, j + 1, k + 1), TS_N(i, j + 1, k + 1)};
          memcpy(h, c, sizeof(c));
          double cf[3] = {B->lo[0] + (i + 0.5) * sp->h, B->lo[1] + (j + 0.5) * sp->h, B->lo[2] + (k + 0.5) * sp->h};
          r->bone[e0] = bone;
          r->tissue[e0] = bone >= 0 ? FF_TISSUE_BONE : FF_TISSUE_FAT_PAD;
          r->vm[e0] = sp->vm ? sp->vm(cf, bone, sp->vm_data) : 1.0;
          e0++;
        }
#undef TS_N
    v0 += (nx + 1) * (ny + 1) * (nz + 1);
  }
  L->nnode = nn, L->nhex = nh;
  /* A bundle from the top face of box 0 to the bottom face of box 1 (first three nodes of each). */
  L->nbundle = 1;
  L->bundle = calloc(1, sizeof(char *));
  L->fascia = calloc(1, sizeof(int));
  L->bundle[0] = ts_dup("test_ligament");
  if (sp->rod && sp->nbox >= 2) {
    const int *n0 = sp->box[0].n;
    int top0 = first[0] + (n0[0] + 1) * (n0[1] + 1) * n0[2];
    r->nrod = L->nrod = 3;
    r->rod = calloc(6, sizeof(int));
    r->rod_force = calloc(3, sizeof(double));
    L->rod_bundle = calloc(3, sizeof(int));
    for (int q = 0; q < 3; q++) {
      r->rod[2 * q] = top0 + q + 1;
      r->rod[2 * q + 1] = first[1] + q + 1;
      r->rod_force[q] = sp->rod_force;
    }
  } else {
    L->rod_bundle = calloc(1, sizeof(int));
  }
  /* Landmarks: the posterior face of box 0 as load region TS (active); the rod ends. */
  L->landmark = calloc(4, sizeof(ff_landmark));
  if (sp->nbox >= 1 && sp->box[0].bone) {
    const int *n0 = sp->box[0].n;
    ff_landmark *m = &L->landmark[L->nlandmark++];
    m->name = ts_dup("Achilles tendon insertion (TS)");
    m->source = ts_dup("TS");
    m->kind = FF_LANDMARK_LOAD, m->bone = 0, m->active = 1;
    m->node = calloc((size_t)(n0[1] + 1) * (n0[2] + 1), sizeof(int));
    for (int k = 0; k <= n0[2]; k++)
      for (int j = 0; j <= n0[1]; j++) m->node[m->nnode++] = first[0] + (n0[0] + 1) * (j + (n0[1] + 1) * k);
    for (int i = 0; i < m->nnode; i++)
      for (int a = 0; a < 3; a++) m->at[a] += r->x[3 * (size_t)m->node[i] + a] / m->nnode;
  }
  for (int end = 0; end < 2 && r->nrod; end++) {
    ff_landmark *m = &L->landmark[L->nlandmark++];
    char nm[128];
    snprintf(nm, sizeof(nm), "test_ligament on %s", L->bone[end]);
    m->name = ts_dup(nm);
    m->source = ts_dup("test_ligament");
    m->kind = FF_LANDMARK_ROD, m->bone = end, m->active = 1;
    m->node = calloc(3, sizeof(int));
    for (int q = 0; q < 3; q++) m->node[m->nnode++] = r->rod[2 * q + end];
    for (int i = 0; i < 3; i++)
      for (int a = 0; a < 3; a++) m->at[a] += r->x[3 * (size_t)m->node[i] + a] / 3;
  }
  r->has_grf = 1;
  r->grf[2] = sp->grf_z;
  r->has_plantar = 1;
  r->plantar_peak = sp->plantar_peak;
  r->contact_area = sp->contact_area;
  r->nregion = 2;
  r->region = calloc(2, sizeof(char *));
  r->region_force = calloc(2, sizeof(double));
  r->region[0] = ts_dup("heel"), r->region[1] = ts_dup("midfoot");
  r->region_force[0] = 0.6 * sp->grf_z, r->region_force[1] = 0.4 * sp->grf_z;
  free(first);
  return 0;
}

/* Write r as a footfe run directory (dir must exist). 0 on success. */
static inline int ts_write(const char *dir, const ff_result_dir *r) {
  char path[4096];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_model_init(&m);
  m.nnode = r->nnode, m.x = r->x, m.nhex = r->nhex, m.hex = r->hex, m.nrod = r->nrod, m.rod = r->rod;
  ff_result res;
  if (ff_result_alloc(&res, &m, &ctx)) return 1;
  memcpy(res.hex_vm, r->vm, sizeof(double) * (size_t)r->nhex);
  if (r->nrod) memcpy(res.rod_force, r->rod_force, sizeof(double) * (size_t)r->nrod);
  int nc = r->nhex + r->nrod;
  int32_t *bone = calloc((size_t)nc + 1, sizeof(int32_t)), *tissue = calloc((size_t)nc + 1, sizeof(int32_t));
  for (int e = 0; e < r->nhex; e++) bone[e] = r->bone[e], tissue[e] = r->tissue[e];
  for (int q = 0; q < r->nrod; q++) bone[r->nhex + q] = -1, tissue[r->nhex + q] = 3;
  ff_field f[] = {{"bone", 1, 1, 1, bone}, {"tissue", 1, 1, 1, tissue}};
  snprintf(path, sizeof(path), "%s/result.vtu", dir);
  int bad = ff_vtu_write(path, &m, &res, f, 2, &ctx);
  ff_result_free(&res);
  free(bone);
  free(tissue);
  snprintf(path, sizeof(path), "%s/model_labels.json", dir);
  bad = bad || ff_result_labels_write(path, &r->labels, &ctx);
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "footfe_version", FF_VERSION);
  cJSON_AddStringToObject(root, "name", r->name);
  if (r->subphase) cJSON_AddStringToObject(root, "subphase", r->subphase);
  cJSON_AddNumberToObject(root, "h", r->h_case);
  cJSON_AddBoolToObject(root, "converged", 1);
  cJSON *re = cJSON_AddObjectToObject(root, "reactions");
  cJSON_AddItemToObject(re, "ground_N", cJSON_CreateDoubleArray(r->grf, 3));
  cJSON *pl = cJSON_AddObjectToObject(root, "plantar");
  cJSON_AddNumberToObject(pl, "peak_pressure_MPa", r->plantar_peak);
  cJSON_AddNumberToObject(pl, "contact_area_mm2", r->contact_area);
  cJSON *rg = cJSON_AddObjectToObject(pl, "regions_N");
  for (int i = 0; i < r->nregion; i++) cJSON_AddNumberToObject(rg, r->region[i], r->region_force[i]);
  char *text = cJSON_Print(root);
  snprintf(path, sizeof(path), "%s/summary.json", dir);
  FILE *fp = fopen(path, "w");
  if (!fp || !text) bad = 1;
  else fputs(text, fp), fclose(fp);
  free(text);
  cJSON_Delete(root);
  if (bad) fprintf(stderr, "ts_write %s: %s\n", dir, ctx.err_msg);
  return bad;
}

#endif
