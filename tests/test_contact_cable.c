/* A constant-tension cable (model.h ff_cable, src/contact/cable.c), the follower pull footfe gives a
 * tendon from where it leaves a toe to its pulley: a bar O-A (linear rod, pinned at O, free to
 * turn in the x-y plane) with a cable of tension T from its end A to a fixed point P, off the
 * bar's axis (O = 0, A = (10, 0, 0), P = (20, 10, 0)). At equilibrium the cable's pull and the
 * bar's force at A must be collinear, so A ends on the line O-P (the bar turns 26.6 degrees) with
 * the bar's tension equal to T: the closed form. A dead load of T along the cable's first
 * direction (45 degrees) would instead turn the bar to 45 degrees. Tolerances: A within 1e-6 mm of the
 * line, the bar's force within 1e-6 of T, the reaction at P equal to the cable's pull (1e-6).
 * Newton converges on the cable's consistent tangent (T / L)(I - e e^T) in a few iterations.
 * ctest-label: verification */
#include "test_contact_util.h"

int main(void) {
  (void)fails;
  ff_model m;
  ff_model_init(&m);
  m.nnode = 3;
  m.x = tm_alloc(sizeof(double) * 9);
  m.node_id = tm_alloc(sizeof(int) * 3);
  const double X[9] = {0, 0, 0, 10, 0, 0, 20, 10, 0}, T = 5.0;
  memcpy(m.x, X, sizeof(X));
  for (int i = 0; i < 3; i++) m.node_id[i] = i + 1;
  int mat = tm_material(&m, "bar", NULL, NULL, "linear", "E=500");
  const int pair[2] = {0, 1};
  tm_rods(&m, 1, pair, mat, 2.0);
  m.cable = tm_alloc(sizeof(ff_cable));
  m.cable[0] = (ff_cable){.a = 1, .p = 2, .tension = T};
  m.ncable = 1;
  int st = tm_step(&m, 1, 0.25, 1e-4);
  for (int d = 0; d < 3; d++) tm_fix(&m, st, 0, d, 0.0), tm_fix(&m, st, 2, d, 0.0);
  tm_fix(&m, st, 1, 2, 0.0);
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.tol_force = 1e-10;
  ff_result r;
  ff_solve_stats ss;
  tc_solve(&m, &r, &ss, &o);
  if (!ss.converged) TM_FAIL("not converged: %s", ss.message);
  const double ax = X[3] + r.u[3], ay = X[4] + r.u[4];
  /* on the line y = x / 2 through O and P */
  const double off = fabs(ay - 0.5 * ax) / sqrt(1.25);
  if (!(off < 1e-6)) TM_FAIL("A at (%.9g, %.9g): %.3e mm off the line O-P", ax, ay, off);
  if (!(ax > 0 && ax < 20)) TM_FAIL("A at (%.9g, %.9g): not between O and P", ax, ay);
  if (fabs(r.rod_force[0] - T) > 1e-6 * T) TM_FAIL("the bar carries %.9g N, the cable %g N", r.rod_force[0], T);
  /* P's reaction balances the cable's pull on it: T towards A */
  const double L = hypot(20 - ax, 10 - ay), ex = (ax - 20) / L, ey = (ay - 10) / L;
  if (fabs(r.rf[6] + T * ex) > 1e-6 * T || fabs(r.rf[7] + T * ey) > 1e-6 * T)
    TM_FAIL("reaction at P (%.9g, %.9g), the cable pulls it with (%.9g, %.9g)", r.rf[6], r.rf[7], T * ex, T * ey);
  printf("A at (%.6f, %.6f) mm (on the line O-P to %.1e mm), bar force %.9f N, %d increments, %d iterations\n", ax, ay, off,
         r.rod_force[0], ss.nincrements, ss.niterations);
  ff_result_free(&r);
  ff_solve_stats_free(&ss);
  ff_model_free(&m);
  return 0;
}
