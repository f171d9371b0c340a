/* The element kinds as assembly terms (see term.h): hex8 on its 8 corners, rod2 on its 2 ends.
 * Their data is the model itself; block b is element b of its kind. */
#include <string.h>

#include "assembly/term.h"
#include "footfe/element.h"

static void gather(const ff_model *m, const double *u, const int *c, int k, double *X, double *ue) {
  for (int a = 0; a < k; a++)
    for (int i = 0; i < 3; i++) {
      X[3 * a + i] = m->x[3 * c[a] + i];
      ue[3 * a + i] = u[3 * c[a] + i];
    }
}

static int hex8_nodes(const void *data, int b, int *nodes) {
  const ff_model *m = data;
  memcpy(nodes, m->hex + 8 * (size_t)b, 8 * sizeof(int));
  return 8;
}

static int hex8_eval(void *data, int e, const ff_term_state *s, double *fe, double *Ke, double *energy,
                     ff_result *r) {
  const ff_model *m = data;
  double X[24], ue[24];
  gather(m, s->u, m->hex + 8 * (size_t)e, 8, X, ue);
  ff_hex8_out ho;
  const ff_material *mat = &m->mat[m->hex_mat[e]];
  int rc = ff_hex8_eval(X, ue, mat, m->hex_form ? m->hex_form[e] : FF_HEX_DEFAULT, s->nlgeom, s->want_K,
                        s->want_post, &ho);
  if (rc != FF_OK) return rc;
  memcpy(fe, ho.f, sizeof(ho.f));
  if (s->want_K) memcpy(Ke, ho.K, sizeof(ho.K));
  *energy = ho.energy;
  if (s->want_post && r) {
    memcpy(r->hex_stress + 6 * (size_t)e, ho.stress, sizeof(ho.stress));
    r->hex_strain[e] = ho.strain_max;
  }
  return FF_OK;
}

static const ff_term_ops hex8_ops = {.name = "hex8", .parallel = 1, .element = 1, .nodes = hex8_nodes,
                                     .eval = hex8_eval};

int ff_term_hex8(const ff_model *m, ff_term *t, ff_ctx *ctx) {
  (void)ctx;
  *t = (ff_term){.ops = &hex8_ops, .data = (void *)m, .nblock = m->nhex, .max_nodes = 8};
  return FF_OK;
}

static int rod2_nodes(const void *data, int b, int *nodes) {
  const ff_model *m = data;
  nodes[0] = m->rod[2 * (size_t)b];
  nodes[1] = m->rod[2 * (size_t)b + 1];
  return 2;
}

static int rod2_eval(void *data, int q, const ff_term_state *s, double *fe, double *Ke, double *energy,
                     ff_result *r) {
  const ff_model *m = data;
  double X[6], ue[6];
  gather(m, s->u, m->rod + 2 * (size_t)q, 2, X, ue);
  ff_rod2_out ro;
  const ff_material *mat = &m->mat[m->rod_mat[q]];
  int rc = ff_rod2_eval(X, ue, mat, m->rod_area[q], m->rod_share ? m->rod_share[q] : 1.0, s->nlgeom, s->want_K, &ro);
  if (rc != FF_OK) return rc;
  memcpy(fe, ro.f, sizeof(ro.f));
  if (s->want_K) memcpy(Ke, ro.K, sizeof(ro.K));
  *energy = 0; /* the rod laws give forces, not energies */
  if (s->want_post && r) {
    r->rod_force[q] = ro.force;
    r->rod_flags[q] = ro.flags;
  }
  return FF_OK;
}

static const ff_term_ops rod2_ops = {.name = "rod2", .parallel = 1, .element = 1, .nodes = rod2_nodes,
                                     .eval = rod2_eval};

int ff_term_rod2(const ff_model *m, ff_term *t, ff_ctx *ctx) {
  (void)ctx;
  *t = (ff_term){.ops = &rod2_ops, .data = (void *)m, .nblock = m->nrod, .max_nodes = 2};
  return FF_OK;
}
