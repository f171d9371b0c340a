/* rod2 element: force and tangent against central finite differences for each rod law, in
 * tension and (where the law allows it) compression, and zero force and stiffness when slack.
 * ctest-label: unit */
#include "ff_test_model.h"

static void check(const char *law, const char *spec, double stretch, int expect_zero) {
  ff_model m;
  ff_model_init(&m);
  int mat = tm_material(&m, law, NULL, NULL, law, spec);
  double X[6] = {1, 2, 3, 21, 7, -4};
  double u[6] = {0.3, -0.2, 0.1, 0, 0, 0};
  /* Scale the second node's motion to reach the target stretch along a rotated axis. */
  double D[3] = {X[3] - X[0], X[4] - X[1], X[5] - X[2]};
  double L = sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]);
  double dir[3] = {0.8, 0.36, 0.48};
  for (int i = 0; i < 3; i++) u[3 + i] = u[i] - D[i] + stretch * L * dir[i];
  ff_rod2_out o, op, om;
  if (ff_rod2_eval(X, u, &m.mat[mat], 2.0, 0.5, 1, 1, FF_ROD_FREE, &o) != FF_OK) TM_FAIL("%s: eval failed", law);
  double kmax = 0, err = 0;
  for (int k = 0; k < 36; k++) kmax = fmax(kmax, fabs(o.K[k]));
  if (expect_zero) {
    if (o.force != 0 || kmax != 0) TM_FAIL("%s at stretch %g: slack rod has force %g, stiffness %g", law, stretch, o.force, kmax);
    ff_model_free(&m);
    return;
  }
  double h = 1e-7 * L;
  for (int q = 0; q < 6; q++) {
    double up[6], um[6];
    memcpy(up, u, sizeof(u));
    memcpy(um, u, sizeof(u));
    up[q] += h;
    um[q] -= h;
    ff_rod2_eval(X, up, &m.mat[mat], 2.0, 0.5, 1, 0, FF_ROD_FREE, &op);
    ff_rod2_eval(X, um, &m.mat[mat], 2.0, 0.5, 1, 0, FF_ROD_FREE, &om);
    for (int r = 0; r < 6; r++) err = fmax(err, fabs((op.f[r] - om.f[r]) / (2 * h) - o.K[6 * r + q]));
  }
  if (err / kmax > 1e-6) TM_FAIL("%s at stretch %g: tangent vs finite differences: rel error %.3e", law, stretch, err / kmax);
  /* The force is along the current axis and equal and opposite at the two nodes. */
  for (int i = 0; i < 3; i++) {
    if (fabs(o.f[i] + o.f[3 + i]) > 1e-12 * fabs(o.force)) TM_FAIL("%s: end forces not opposite", law);
    if (fabs(o.f[3 + i] - o.force * dir[i]) > 1e-9 * fmax(1, fabs(o.force))) TM_FAIL("%s: force not along the axis", law);
  }
  ff_model_free(&m);
}

int main(void) {
  check("linear", "E=500", 1.05, 0);
  check("linear", "E=500", 0.97, 0);
  check("linear", "k=40", 1.02, 0);
  check("tension_only_linear", "E=500", 1.05, 0);
  check("tension_only_linear", "E=500", 0.97, 1);
  check("ligament_cubic", "", 1.004, 0);
  check("ligament_cubic", "", 1.012, 0); /* past the cubic's peak: plateau */
  check("ligament_cubic", "", 0.99, 1);
  return 0;
}
