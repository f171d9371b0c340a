/* Cantilevers against closed forms and published solutions.
 *  1. Linear: tip deflection against Timoshenko beam theory, PL^3/(3EI) + PL/(kappa G A)
 *     (nu = 0, so the clamped face adds no Poisson constraint).
 *  2. Large deflection under a dead tip load P with PL^2/EI = 3: tip deflections against the
 *     elastica solution (Mattiasson 1981, Int. J. Numer. Meth. Eng. 17: vertical w/L = 0.60325,
 *     horizontal u/L = 0.25442).
 *  3. Nearly incompressible (nu = 0.4999) linear bending: the default hex8 formulation (mean
 *     dilatation) follows beam theory; the fully integrated element locks.
 * Tolerances are stated per case: they are the discretisation error of hex8 on these meshes
 * (bending of trilinear bricks), measured and then bounded.
 * ctest-label: verification */
#include "ff_test_model.h"

typedef struct {
  double w, u; /* mean tip deflection (z, downward positive) and axial shortening */
  int iters, capped;
} tip;

static double max_distortion = 0; /* ff_solver_options.max_distortion of the next solve */

static void print_progress(void *data, const ff_progress *p) {
  printf("inc %d it %d load %.3f res %.3e energy %.3e ls %.3f\n", p->increment, p->iteration, p->load_factor, p->residual,
         p->energy, p->line_search);
}

static tip solve_cantilever(int nx, int ny, int nz, double L, double b, double h, const char *law, const char *spec,
                            int form, int nlgeom, double P, int ninc) {
  ff_model m;
  tm_box(&m, nx, ny, nz, L, b, h);
  int mat = tm_material(&m, law, law, spec, NULL, NULL);
  for (int e = 0; e < m.nhex; e++) {
    m.hex_mat[e] = mat;
    m.hex_form[e] = form;
  }
  int s = tm_step(&m, nlgeom, nlgeom ? 1.0 / ninc : 1.0, 1e-4);
  m.step[s].direct = nlgeom;
  m.step[s].max_inc = ninc;
  int ntip = (ny + 1) * (nz + 1);
  for (int k = 0; k <= nz; k++)
    for (int j = 0; j <= ny; j++) {
      for (int d = 0; d < 3; d++) tm_fix(&m, s, tm_node(nx, ny, 0, j, k), d, 0.0);
      /* Tip load spread over the end face with the trapezoidal weights of bilinear faces. */
      double wj = (j == 0 || j == ny) ? 0.5 : 1.0, wk = (k == 0 || k == nz) ? 0.5 : 1.0;
      tm_load(&m, s, tm_node(nx, ny, nx, j, k), 2, -P * wj * wk / (ny * nz));
    }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_result r;
  ff_solve_stats st;
  TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
  ff_solver_options o;
  ff_solver_options_default(&o);
  if (getenv("FF_TEST_VERBOSE")) o.progress = print_progress;
  if (getenv("FF_TEST_NOLS")) o.line_search = 0;
  o.max_distortion = max_distortion;
  TM_OK(&ctx, ff_solve(&m, &o, &r, &st, &ctx));
  if (!st.converged) TM_FAIL("cantilever did not converge: %s", st.message);
  tip t = {0, 0, st.niterations, st.ncapped};
  if (getenv("FF_TEST_VERBOSE")) printf("%d elements: %d increments, %d iterations, %d cutbacks, assembly %.3f s, factor %.3f s, total %.3f s\n", m.nhex, st.nincrements, st.niterations, st.ncutbacks, st.t_assembly, st.t_factor, st.t_total);
  for (int k = 0; k <= nz; k++)
    for (int j = 0; j <= ny; j++) {
      int n = tm_node(nx, ny, nx, j, k);
      t.w += -r.u[3 * n + 2] / ntip;
      t.u += -r.u[3 * n] / ntip;
    }
  ff_solve_stats_free(&st);
  ff_result_free(&r);
  ff_model_free(&m);
  return t;
}

int main(void) {
  const double L = 100, b = 10, h = 10, E = 1000;
  /* 1. Linear, beam theory. */
  {
    double P = 1.0, I = b * h * h * h / 12, G = E / 2, A = b * h;
    double exact = P * L * L * L / (3 * E * I) + P * L / (5.0 / 6.0 * G * A);
    tip t = solve_cantilever(40, 4, 4, L, b, h, "neo_hookean", "E=1000, nu=0", FF_HEX_DEFAULT, 0, P, 1);
    double err = fabs(t.w - exact) / exact;
    if (err > 0.02) TM_FAIL("linear cantilever: tip deflection %.6g, beam theory %.6g (error %.2f %% > 2 %%)", t.w, exact, 100 * err);
  }
  /* 2. Large deflection, PL^2/EI = 3. */
  {
    const double hh = 4, bb = 4, I = bb * hh * hh * hh / 12;
    double P = 3 * E * I / (L * L);
    tip t = solve_cantilever(100, 2, 4, L, bb, hh, "svk", "E=1000, nu=0", FF_HEX_DEFAULT, 1, P, 10);
    double ew = fabs(t.w / L - 0.60325) / 0.60325, eu = fabs(t.u / L - 0.25442) / 0.25442;
    if (ew > 0.02 || eu > 0.04)
      TM_FAIL("large-deflection cantilever: w/L = %.5f (elastica 0.60325, error %.2f %%), u/L = %.5f (0.25442, %.2f %%)",
              t.w / L, 100 * ew, t.u / L, 100 * eu);
    /* 4. The same with the corrections limited. */
    max_distortion = 0.25;
    tip c = solve_cantilever(100, 2, 4, L, bb, hh, "svk", "E=1000, nu=0", FF_HEX_DEFAULT, 1, P, 10);
    max_distortion = 0;
    if (t.capped != 0 || c.capped < 1)
      TM_FAIL("max_distortion: %d corrections shortened without the limit, %d with it (expected 0 and some)", t.capped,
              c.capped);
    if (fabs(c.w - t.w) > 1e-4 * L || fabs(c.u - t.u) > 1e-4 * L)
      TM_FAIL("max_distortion 0.25: tip (%.6f, %.6f) mm, without the limit (%.6f, %.6f) mm (more than 1e-4 L apart)", c.w,
              c.u, t.w, t.u);
    printf("large deflection: %d iterations; with max_distortion 0.25 %d (%d corrections shortened), tip %.2e L apart\n",
           t.iters, c.iters, c.capped, fmax(fabs(c.w - t.w), fabs(c.u - t.u)) / L);
  }
  /* 3. Volumetric locking. */
  {
    double P = 1.0, nu = 0.4999, I = b * h * h * h / 12, G = E / (2 * (1 + nu)), A = b * h;
    double exact = P * L * L * L / (3 * E * I) + P * L / (5.0 / 6.0 * G * A);
    tip md = solve_cantilever(40, 4, 4, L, b, h, "neo_hookean", "E=1000, nu=0.4999", FF_HEX_DEFAULT, 0, P, 1);
    tip full = solve_cantilever(40, 4, 4, L, b, h, "neo_hookean", "E=1000, nu=0.4999", FF_HEX_FULL, 0, P, 1);
    double err = fabs(md.w - exact) / exact;
    if (err > 0.08)
      TM_FAIL("nu = 0.4999 cantilever, mean dilatation: tip %.6g vs beam theory %.6g (error %.1f %% > 8 %%)", md.w, exact, 100 * err);
    if (full.w > 0.5 * exact)
      TM_FAIL("nu = 0.4999 cantilever, full integration: tip %.6g is not locked (beam theory %.6g)", full.w, exact);
  }
  return 0;
}
