/* Helpers for tests: build small models in memory (structured boxes, materials by law name,
 * steps, boundary conditions, loads) without going through a deck. Header-only, test use only. */
#ifndef FF_TEST_MODEL_H
#define FF_TEST_MODEL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/footfe.h"

#define TM_FAIL(...)                                   \
  do {                                                 \
    fprintf(stderr, "%s:%d: ", __FILE__, __LINE__);    \
    fprintf(stderr, __VA_ARGS__);                      \
    fprintf(stderr, "\n");                             \
    exit(1);                                           \
  } while (0)
#define TM_OK(ctx, expr)                                                    \
  do {                                                                      \
    int tm_rc_ = (expr);                                                    \
    if (tm_rc_ != FF_OK) TM_FAIL("%s failed (%d): %s", #expr, tm_rc_, (ctx)->err_msg); \
  } while (0)

static inline void *tm_alloc(size_t n) {
  void *p = calloc(n ? n : 1, 1);
  if (!p) TM_FAIL("out of memory");
  return p;
}

/* Node index of grid point (i,j,k) of a box of nx*ny*nz elements. */
static inline int tm_node(int nx, int ny, int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); }

/* A box [0,lx]x[0,ly]x[0,lz] of nx*ny*nz hex8, all with material 0 (not yet defined). */
static inline void tm_box(ff_model *m, int nx, int ny, int nz, double lx, double ly, double lz) {
  ff_model_init(m);
  m->source = strdup("test model");
  m->nnode = (nx + 1) * (ny + 1) * (nz + 1);
  m->x = tm_alloc(sizeof(double) * 3 * (size_t)m->nnode);
  m->node_id = tm_alloc(sizeof(int) * (size_t)m->nnode);
  for (int k = 0; k <= nz; k++)
    for (int j = 0; j <= ny; j++)
      for (int i = 0; i <= nx; i++) {
        int n = tm_node(nx, ny, i, j, k);
        m->x[3 * n] = lx * i / nx;
        m->x[3 * n + 1] = ly * j / ny;
        m->x[3 * n + 2] = lz * k / nz;
        m->node_id[n] = n + 1;
      }
  m->nhex = nx * ny * nz;
  m->hex = tm_alloc(sizeof(int) * 8 * (size_t)m->nhex);
  m->hex_id = tm_alloc(sizeof(int) * (size_t)m->nhex);
  m->hex_mat = tm_alloc(sizeof(int) * (size_t)m->nhex);
  m->hex_form = tm_alloc(sizeof(int) * (size_t)m->nhex);
  int e = 0;
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++, e++) {
        int *c = m->hex + 8 * e;
        c[0] = tm_node(nx, ny, i, j, k);
        c[1] = tm_node(nx, ny, i + 1, j, k);
        c[2] = tm_node(nx, ny, i + 1, j + 1, k);
        c[3] = tm_node(nx, ny, i, j + 1, k);
        c[4] = tm_node(nx, ny, i, j, k + 1);
        c[5] = tm_node(nx, ny, i + 1, j, k + 1);
        c[6] = tm_node(nx, ny, i + 1, j + 1, k + 1);
        c[7] = tm_node(nx, ny, i, j + 1, k + 1);
        m->hex_id[e] = e + 1;
      }
}

/* Parse "a=1, b=2" into ff_params. */
static inline void tm_params(ff_params *p, const char *spec) {
  memset(p, 0, sizeof(*p));
  p->where = "test";
  char buf[512];
  snprintf(buf, sizeof(buf), "%s", spec ? spec : "");
  for (char *tok = strtok(buf, ", "); tok; tok = strtok(NULL, ", ")) {
    char *eq = strchr(tok, '=');
    if (!eq) TM_FAIL("bad parameter spec '%s'", spec);
    *eq = '\0';
    snprintf(p->item[p->n].name, sizeof(p->item[p->n].name), "%s", tok);
    p->item[p->n].value = atof(eq + 1);
    p->n++;
  }
}

/* Add a material with an optional solid law and an optional rod law; returns its index. */
static inline int tm_material(ff_model *m, const char *name, const char *solid, const char *solid_spec,
                              const char *rod, const char *rod_spec) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  m->mat = realloc(m->mat, sizeof(ff_material) * (size_t)(m->nmat + 1));
  ff_material *mt = &m->mat[m->nmat];
  memset(mt, 0, sizeof(*mt));
  mt->name = strdup(name);
  mt->rod_scale = 1.0;
  ff_params p;
  if (solid) {
    mt->solid = ff_solid_find(solid);
    if (!mt->solid) TM_FAIL("no solid law %s", solid);
    mt->solid_params = tm_alloc(mt->solid->param_size);
    tm_params(&p, solid_spec);
    TM_OK(&ctx, mt->solid->create(&p, mt->solid_params, &ctx));
  }
  if (rod) {
    mt->rod = ff_rod_find(rod);
    if (!mt->rod) TM_FAIL("no rod law %s", rod);
    mt->rod_params = tm_alloc(mt->rod->param_size);
    tm_params(&p, rod_spec);
    TM_OK(&ctx, mt->rod->create(&p, mt->rod_params, &ctx));
  }
  return m->nmat++;
}

/* Append rods between node pairs (all with material mat, area, share 1). */
static inline void tm_rods(ff_model *m, int n, const int *pairs, int mat, double area) {
  m->rod = realloc(m->rod, sizeof(int) * 2 * (size_t)(m->nrod + n));
  m->rod_id = realloc(m->rod_id, sizeof(int) * (size_t)(m->nrod + n));
  m->rod_mat = realloc(m->rod_mat, sizeof(int) * (size_t)(m->nrod + n));
  m->rod_area = realloc(m->rod_area, sizeof(double) * (size_t)(m->nrod + n));
  m->rod_share = realloc(m->rod_share, sizeof(double) * (size_t)(m->nrod + n));
  for (int q = 0; q < n; q++) {
    int r = m->nrod + q;
    m->rod[2 * r] = pairs[2 * q];
    m->rod[2 * r + 1] = pairs[2 * q + 1];
    m->rod_id[r] = 100000 + r + 1;
    m->rod_mat[r] = mat;
    m->rod_area[r] = area;
    m->rod_share[r] = 1.0;
  }
  m->nrod += n;
}

/* Add a step; returns its index. */
static inline int tm_step(ff_model *m, int nlgeom, double dt0, double dtmin) {
  m->step = realloc(m->step, sizeof(ff_step) * (size_t)(m->nstep + 1));
  ff_step *s = &m->step[m->nstep];
  memset(s, 0, sizeof(*s));
  s->name = strdup("step");
  s->nlgeom = nlgeom;
  s->dt0 = dt0;
  s->period = 1.0;
  s->dtmin = dtmin;
  s->dtmax = 1.0;
  s->max_inc = 1000;
  s->max_iter = 25;
  return m->nstep++;
}

static inline void tm_fix(ff_model *m, int step, int node, int dof, double value) {
  ff_step *s = &m->step[step];
  s->bc = realloc(s->bc, sizeof(ff_dof_value) * (size_t)(s->nbc + 1));
  s->bc[s->nbc++] = (ff_dof_value){node, dof, value};
}

static inline void tm_load(ff_model *m, int step, int node, int dof, double value) {
  ff_step *s = &m->step[step];
  s->load = realloc(s->load, sizeof(ff_dof_value) * (size_t)(s->nload + 1));
  s->load[s->nload++] = (ff_dof_value){node, dof, value};
}

/* Relative difference |a-b| / max(|a|,|b|,floor). */
static inline double tm_rel(double a, double b, double floor) {
  double s = fmax(fmax(fabs(a), fabs(b)), floor);
  return fabs(a - b) / s;
}

/* One 10 mm cube element of the given law on the symmetry planes x = 0, y = 0 and z = 0, in a
 * large-deformation step of one fixed increment: the step's index; *mat the material. The four
 * nodes of the face x = 10 are tm_node(1, 1, 1, j, k), j, k in {0, 1}, for the caller to load. */
static inline int tm_sym_cube(ff_model *m, const char *law, const char *spec, int *mat) {
  tm_box(m, 1, 1, 1, 10, 10, 10);
  *mat = tm_material(m, law, law, spec, NULL, NULL);
  m->hex_mat[0] = *mat;
  int s = tm_step(m, 1, 1.0, 1e-6);
  m->step[s].direct = 1;
  m->step[s].max_inc = 1;
  for (int k = 0; k <= 1; k++)
    for (int j = 0; j <= 1; j++)
      for (int i = 0; i <= 1; i++) {
        int n = tm_node(1, 1, i, j, k);
        if (i == 0) tm_fix(m, s, n, 0, 0.0);
        if (j == 0) tm_fix(m, s, n, 1, 0.0);
        if (k == 0) tm_fix(m, s, n, 2, 0.0);
      }
  return s;
}

#endif
