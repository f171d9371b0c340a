/* Shared fixture for the writer tests (VTU, PVD, CSV): a small model of two hexes sharing a
 * face and one rod from a hex corner to an extra node, with two materials, sets, one step with
 * output requests, and a result filled with distinct, non-round values. */
#ifndef FOOTFE_TEST_IO_VTU_COMMON_H
#define FOOTFE_TEST_IO_VTU_COMMON_H

#include "footfe/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TFAIL(...)                                        \
  do {                                                    \
    fprintf(stderr, "%s:%d: ", __FILE__, __LINE__);       \
    fprintf(stderr, __VA_ARGS__);                         \
    fputc('\n', stderr);                                  \
    return 1;                                             \
  } while (0)

static inline char *tdup(const char *s) {
  char *p = malloc(strlen(s) + 1);
  strcpy(p, s);
  return p;
}

/* Nodes 0..11: two slightly skewed 10 x 8 x 6 mm bricks side by side along x; node 12 anchors the rod. */
static inline void fixture_model(ff_model *m) {
  ff_model_init(m);
  m->source = tdup("test fixture");
  m->nnode = 13;
  m->x = calloc(3 * 13, sizeof(double));
  m->node_id = calloc(13, sizeof(int));
  for (int k = 0; k < 2; k++)
    for (int j = 0; j < 2; j++)
      for (int i = 0; i < 3; i++) {
        int n = i + 3 * j + 6 * k;
        m->x[3 * n] = 10.0 * i + 0.125 * j;
        m->x[3 * n + 1] = 8.0 * j;
        m->x[3 * n + 2] = 6.0 * k + 0.0625 * i;
      }
  m->x[36] = 25.5, m->x[37] = -4.25, m->x[38] = 13.0;
  for (int n = 0; n < 13; n++) m->node_id[n] = 101 + 2 * n;
  m->nhex = 2;
  m->hex = calloc(16, sizeof(int));
  m->hex_id = calloc(2, sizeof(int));
  m->hex_mat = calloc(2, sizeof(int));
  m->hex_form = calloc(2, sizeof(int));
  for (int e = 0; e < 2; e++) {
    /* C3D8 order: bottom face counter-clockwise seen from above, then the top face. */
    int b = e;
    int c[8] = {b, b + 1, b + 4, b + 3, b + 6, b + 7, b + 10, b + 9};
    memcpy(m->hex + 8 * e, c, sizeof(c));
    m->hex_id[e] = 7 + e;
    m->hex_mat[e] = 0;
  }
  m->nrod = 1;
  m->rod = calloc(2, sizeof(int));
  m->rod_id = calloc(1, sizeof(int));
  m->rod_mat = calloc(1, sizeof(int));
  m->rod_area = calloc(1, sizeof(double));
  m->rod_share = calloc(1, sizeof(double));
  m->rod[0] = 11, m->rod[1] = 12;
  m->rod_id[0] = 50;
  m->rod_mat[0] = 1;
  m->rod_area[0] = 4.0;
  m->rod_share[0] = 1.0;
  m->nmat = 2;
  m->mat = calloc(2, sizeof(ff_material));
  m->mat[0].name = tdup("bone");
  m->mat[1].name = tdup("ligament, plantar"); /* a comma, to exercise CSV quoting */
  m->mat[0].rod_scale = m->mat[1].rod_scale = 1.0;
  m->nnset = 1;
  m->nset = calloc(1, sizeof(ff_set));
  m->nset[0].name = tdup("TOP");
  m->nset[0].n = 3;
  m->nset[0].item = calloc(3, sizeof(int));
  m->nset[0].item[0] = 9, m->nset[0].item[1] = 10, m->nset[0].item[2] = 11;
  m->nelset = 1;
  m->elset = calloc(1, sizeof(ff_set));
  m->elset[0].name = tdup("MIX");
  m->elset[0].n = 2;
  m->elset[0].item = calloc(2, sizeof(int));
  m->elset[0].item[0] = 1, m->elset[0].item[1] = 2; /* hex 1 and the rod (unified index) */
  m->nstep = 1;
  m->step = calloc(1, sizeof(ff_step));
  m->step[0].name = tdup("load");
  m->step[0].nreq = 3;
  m->step[0].req = calloc(3, sizeof(ff_output_request));
  m->step[0].req[0] = (ff_output_request){0, 0, FF_OUT_U | FF_OUT_RF, 1};
  m->step[0].req[1] = (ff_output_request){1, 0, FF_OUT_S | FF_OUT_E | FF_OUT_AXIAL, 1};
  m->step[0].req[2] = (ff_output_request){0, -1, FF_OUT_RF, 0};
}

static inline void fixture_result(const ff_model *m, ff_result *r, ff_ctx *ctx) {
  ff_result_alloc(r, m, ctx);
  for (int i = 0; i < 3 * m->nnode; i++) {
    r->u[i] = 0.01 * sin(1.0 + i) / 3.0;
    r->rf[i] = (i % 4 == 0) ? 12.5 * cos(0.5 * i) : 0.0;
  }
  for (int e = 0; e < m->nhex; e++) {
    for (int k = 0; k < 6; k++) r->hex_stress[6 * e + k] = 0.7 * sin(2.0 + 7 * e + k) + (k < 3 ? -0.3 : 0.0);
    ff_stress_invariants(r->hex_stress + 6 * e, &r->hex_vm[e], r->hex_principal + 3 * e);
    r->hex_strain[e] = 1e-3 * (e + 1) / 7.0;
  }
  r->rod_force[0] = 33.0 / 7.0;
  r->rod_flags[0] = FF_ROD_OVERSTRETCHED;
  r->step = 0;
  r->increment = 4;
  r->time = 0.75;
}

#endif
