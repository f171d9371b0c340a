/* Newton's line search on a stiffening law, under force control: one fat-pad element (a =
 * 0.006 MPa, b = 10.1, the seed's exponential-like stiffening) compressed in one increment by full
 * Newton under a dead force of 2, 8, 50 and 300 N on its face x = 10 (to 0.86-0.39 of its
 * length). From the undeformed state the tangent is the soft one and the full steps overshoot
 * into the stiff range, where the line search must shorten them: each load converges within 12
 * iterations to round-off, and to the right state: the same element driven by the displacement
 * found reacts with the force to 1e-6. (On the foot the root search where the chord rule crawls
 * took toe-off at h = 4 from 2991 to 1708 iterations; this element converges alike either way,
 * so the test guards the convergence and the answer, not that gain.)
 * ctest-label: verification */
#include "ff_test_model.h"

typedef struct {
  int n, short_steps;
} history;

static void record(void *data, const ff_progress *p) {
  history *h = data;
  h->n++;
  if (p->line_search < 0.99) h->short_steps++;
}

int main(void) {
  const double forces[4] = {2.0, 8.0, 50.0, 300.0}; /* N on the 10 x 10 mm face */
  for (int c = 0; c < 4; c++) {
    ff_model m;
    int mat;
    int s = tm_sym_cube(&m, "fat_pad", "a=0.006, b=10.1, nu=0.49", &mat);
    for (int k = 0; k <= 1; k++)
      for (int j = 0; j <= 1; j++) tm_load(&m, s, tm_node(1, 1, 1, j, k), 0, -forces[c] / 4);
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_result r;
    ff_solve_stats st;
    history h = {0, 0};
    ff_solver_options o;
    ff_solver_options_default(&o);
    o.method = FF_METHOD_NEWTON;
    o.tol_force = 1e-10; /* to round-off: its displacement drives the check below */
    o.tol_energy = 1e-16;
    o.progress = record;
    o.progress_data = &h;
    TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
    TM_OK(&ctx, ff_solve(&m, &o, &r, &st, &ctx));
    if (!st.converged) TM_FAIL("%g N: did not converge in one increment: %s", forces[c], st.message);
    const double ux = r.u[3 * tm_node(1, 1, 1, 1, 1)];
    printf("fat-pad element under %g N: compressed to %.3f of its length in %d Newton iterations (%d shortened steps)\n",
           forces[c], 1 + ux / 10, h.n, h.short_steps);
    if (h.n > 12) TM_FAIL("%g N: %d iterations for one increment (at most 12 expected)", forces[c], h.n);
    if (!(ux < -1.0)) TM_FAIL("%g N: compressed by only %.3f mm", forces[c], -ux);
    /* the same element driven by that displacement: its reaction is the force */
    ff_model d;
    int md;
    int sd = tm_sym_cube(&d, "fat_pad", "a=0.006, b=10.1, nu=0.49", &md);
    for (int k = 0; k <= 1; k++)
      for (int j = 0; j <= 1; j++) tm_fix(&d, sd, tm_node(1, 1, 1, j, k), 0, ux);
    ff_result rd;
    ff_solve_stats std;
    ff_solver_options od;
    ff_solver_options_default(&od);
    od.tol_force = 1e-10;
    od.tol_energy = 1e-16;
    TM_OK(&ctx, ff_result_alloc(&rd, &d, &ctx));
    TM_OK(&ctx, ff_solve(&d, &od, &rd, &std, &ctx));
    double rf = 0;
    for (int k = 0; k <= 1; k++)
      for (int j = 0; j <= 1; j++) rf += rd.rf[3 * tm_node(1, 1, 1, j, k)];
    if (!std.converged || tm_rel(-rf, forces[c], 1e-12) > 1e-6)
      TM_FAIL("%g N: the displacement-driven element reacts with %.9g N", forces[c], -rf);
    ff_result_free(&r);
    ff_result_free(&rd);
    ff_solve_stats_free(&st);
    ff_solve_stats_free(&std);
    ff_model_free(&m);
    ff_model_free(&d);
  }
  printf("test_solver_line_search: ok\n");
  return 0;
}
