/* Tendon segments of constant tension between two nodes (model.h ff_cable): node a is pulled
 * towards node p and p towards a with T = tension x the load factor, along their current line.
 * The pair is a follower load: as the toe a tendon pulls turns, the pull turns with it, towards
 * the pulley point p on the next bone. Potential T L; internal forces fe_a = -T e, fe_p = T e
 * (e = (x_p - x_a) / L), tangent (T / L) [[P, -P], [-P, P]] with P = I - e e^T: symmetric and
 * positive semi-definite (a taut string's geometric stiffness). */
#include <math.h>
#include <string.h>

#include "assembly/term.h"

static int cable_nodes(const void *data, int b, int *nodes) {
  const ff_model *m = data;
  nodes[0] = m->cable[b].a, nodes[1] = m->cable[b].p;
  return 2;
}

static int cable_eval(void *data, int b, const ff_term_state *s, double *fe, double *Ke, double *energy, ff_result *r) {
  (void)r;
  const ff_model *m = data;
  const ff_cable *c = &m->cable[b];
  double d[3];
  for (int i = 0; i < 3; i++) d[i] = m->x[3 * c->p + i] + s->u[3 * c->p + i] - m->x[3 * c->a + i] - s->u[3 * c->a + i];
  const double L = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), T = c->tension * s->load;
  if (!(L > 0)) return FF_ERR_NUMERIC;
  double e[3] = {d[0] / L, d[1] / L, d[2] / L};
  for (int i = 0; i < 3; i++) fe[i] = -T * e[i], fe[3 + i] = T * e[i];
  *energy = T * L;
  if (s->want_K) {
    memset(Ke, 0, 36 * sizeof(double));
    const double k = T / L;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        const double P = k * ((i == j) - e[i] * e[j]);
        Ke[6 * i + j] = P, Ke[6 * i + 3 + j] = -P, Ke[6 * (3 + i) + j] = -P, Ke[6 * (3 + i) + 3 + j] = P;
      }
  }
  return FF_OK;
}

static const ff_term_ops cable_ops = {.name = "cables", .parallel = 1, .element = 0, .nodes = cable_nodes, .eval = cable_eval};

int ff_term_cables(const ff_model *m, ff_term *t, ff_ctx *ctx) {
  (void)ctx;
  *t = (ff_term){.ops = &cable_ops, .data = (void *)m, .nblock = m->ncable, .max_nodes = 2};
  return FF_OK;
}
