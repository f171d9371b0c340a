/* Lifetime of ff_result (see footfe/result.h). */
#include "footfe/result.h"

#include <stdlib.h>
#include <string.h>

int ff_result_alloc(ff_result *r, const ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  memset(r, 0, sizeof(*r));
  r->nnode = m->nnode;
  r->nhex = m->nhex;
  r->nrod = m->nrod;
  r->ncontact = m->ncontact;
  r->ncoupling = m->ncoupling;
  FF_CALLOC(ctx, r->u, 3 * (size_t)m->nnode);
  FF_CALLOC(ctx, r->rf, 3 * (size_t)m->nnode);
  FF_CALLOC(ctx, r->hex_stress, 6 * (size_t)m->nhex);
  FF_CALLOC(ctx, r->hex_vm, m->nhex);
  FF_CALLOC(ctx, r->hex_principal, 3 * (size_t)m->nhex);
  FF_CALLOC(ctx, r->hex_strain, m->nhex);
  FF_CALLOC(ctx, r->rod_force, m->nrod);
  FF_CALLOC(ctx, r->rod_flags, m->nrod);
  if (m->ncontact > 0) {
    FF_CALLOC(ctx, r->fc, 3 * (size_t)m->nnode);
    FF_CALLOC(ctx, r->contact_area, m->nnode);
    FF_CALLOC(ctx, r->contact_state, m->nnode);
  }
  if (m->ncoupling > 0) {
    FF_CALLOC(ctx, r->coupling_moment, 3 * (size_t)m->ncoupling);
    FF_CALLOC(ctx, r->coupling_force, 3 * (size_t)m->ncoupling);
    FF_CALLOC(ctx, r->coupling_u, 3 * (size_t)m->ncoupling);
    FF_CALLOC(ctx, r->coupling_rot, 3 * (size_t)m->ncoupling);
  }
cleanup:
  if (err) ff_result_free(r);
  return err;
}

void ff_result_free(ff_result *r) {
  if (!r) return;
  free(r->u);
  free(r->rf);
  free(r->hex_stress);
  free(r->hex_vm);
  free(r->hex_principal);
  free(r->hex_strain);
  free(r->rod_force);
  free(r->rod_flags);
  free(r->fc);
  free(r->contact_area);
  free(r->contact_state);
  free(r->coupling_moment);
  free(r->coupling_force);
  free(r->coupling_u);
  free(r->coupling_rot);
  memset(r, 0, sizeof(*r));
}
