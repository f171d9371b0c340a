/* The first active set of a contact plane (docs/contact.md, "The first active set"): a block
 * whose sole stands on a plane tilted by 0.1 degrees, touching it along one edge only, the other
 * sole nodes up to 0.0175 mm above it, pressed by a uniform pressure on its top (frictionless,
 * symmetry planes x = 0 and y = 0 holding the horizontal rigid modes), large strain, one step of
 * four increments. Solved with the plane's close_within 0 (only the touching edge starts closed)
 * and 0.05 mm (every sole node starts closed, the augmented Lagrangian opening any that pull):
 *  - the same answer: every sole node in contact in both, each node's contact force the same to
 *    1e-6 of the largest (both converge to 1e-9 of the load and 1e-7 mm of penetration: with the
 *    default 1e-3 mm they differ by 8e-4 of it, where the two rounds' histories stop), and the contact forces' sum along
 *    the plane's normal the vertical load over cos(0.1 deg) to 1e-6 (the x = 0 plane takes the
 *    horizontal part);
 *  - the option takes effect: the first increment needs fewer Newton iterations with it (every
 *    sole node would close, one ring per round, without it).
 * ctest-label: verification */
#include "test_contact_util.h"

enum { NX = 8, NY = 8, NZ = 4 };
static const double L = 10.0, H = 5.0, P = 0.05;

static void run(double close_within, ff_result *r, ff_solve_stats *ss, ff_model *m, int *sole) {
  tm_box(m, NX, NY, NZ, L, L, H);
  int mat = tm_material(m, "block", "neo_hookean", "E=1, nu=0.3", NULL, NULL);
  for (int e = 0; e < m->nhex; e++) m->hex_mat[e] = mat;
  int st = tm_step(m, 1, 0.25, 1e-9);
  for (int i = 0; i < m->nnode; i++) {
    if (m->x[3 * i] == 0.0) tm_fix(m, st, i, 0, 0.0);
    if (m->x[3 * i + 1] == 0.0) tm_fix(m, st, i, 1, 0.0);
  }
  *sole = tc_nset_plane(m, "SOLE", 2, 0.0);
  const double th = 0.1 * M_PI / 180; /* the plane falls away towards +x: gap x sin(th) */
  tc_plane(m, *sole, (double[3]){0, 0, 0}, (double[3]){sin(th), 0, cos(th)}, 0.0);
  m->contact[m->ncontact - 1].close_within = close_within;
  m->contact[m->ncontact - 1].gap_tol = 1e-7; /* so that the two agree beyond the penalty's penetration */
  tc_top_traction(m, st, NX, NY, NZ, L, L, 2, -P);
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.tol_force = 1e-9;
  tc_solve(m, r, ss, &o);
}

int main(void) {
  ff_model m0, m1;
  ff_result r0, r1;
  ff_solve_stats s0, s1;
  int sole0, sole1;
  run(0.0, &r0, &s0, &m0, &sole0);
  run(0.05, &r1, &s1, &m1, &sole1);
  CHECK(s0.converged && s1.converged, "not converged: %s / %s", s0.message, s1.message);
  if (s0.converged && s1.converged) {
    const ff_set *S = &m0.nset[sole0];
    const double th = 0.1 * M_PI / 180, n[3] = {sin(th), 0, cos(th)};
    double fmax = 0, dmax = 0, sum = 0;
    for (int k = 0; k < S->n; k++) {
      const int v = S->item[k];
      CHECK(r0.contact_state[v] != FF_CONTACT_OPEN && r1.contact_state[v] != FF_CONTACT_OPEN, "sole node %d open", v);
      for (int i = 0; i < 3; i++) {
        fmax = fmax > fabs(r0.fc[3 * v + i]) ? fmax : fabs(r0.fc[3 * v + i]);
        const double d = fabs(r0.fc[3 * v + i] - r1.fc[3 * v + i]);
        dmax = dmax > d ? dmax : d;
      }
      sum += r1.fc[3 * v] * n[0] + r1.fc[3 * v + 1] * n[1] + r1.fc[3 * v + 2] * n[2];
    }
    CHECK(dmax <= 1e-6 * fmax, "contact forces differ by %.3g N (largest %.3g N)", dmax, fmax);
    const double load = P * L * L / n[2]; /* vertical balance; x = 0 holds the plane's horizontal push */
    CHECK(fabs(sum - load) <= 1e-6 * load, "normal contact force %.9g N, expected the load over cos(tilt) %.9g N", sum,
          load);
    CHECK(s0.nincrements >= 1 && s1.nincrements >= 1 && s1.inc[0].iterations < s0.inc[0].iterations,
          "first increment: %d iterations with close_within, %d without (expected fewer)", s1.inc[0].iterations,
          s0.inc[0].iterations);
    if (getenv("FF_TEST_VERBOSE"))
      printf("first increment: %d iterations without, %d with; in all %d / %d; forces differ by %.3g of %.3g N\n",
             s0.inc[0].iterations, s1.inc[0].iterations, s0.niterations, s1.niterations, dmax, fmax);
  }
  ff_result_free(&r0);
  ff_result_free(&r1);
  ff_solve_stats_free(&s0);
  ff_solve_stats_free(&s1);
  ff_model_free(&m0);
  ff_model_free(&m1);
  return fails ? 1 : 0;
}
