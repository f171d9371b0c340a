/* The rotational coupling (ff_coupling): a column 2 x 2 x 40 mm fixed at its foot, its top face
 * coupled to a reference point that holds the face's mean rotation, a sideways force P on the top.
 * That is a fixed-guided beam, whose end moments are P L / 2 at both ends whatever its bending and
 * shear stiffness (the deflected shape is antisymmetric about mid-span): the hold's reaction
 * moment must be P L / 2 about y (tolerance 2 %: the foot's fully fixed face and the top's
 * mean-rotation hold are not quite the beam's end conditions). Exact to round-off: the hold
 * reacts with a pure moment (its forces sum to zero), so the foot's reactions balance P; forces
 * and moments of the whole column balance to 1e-6 relative (the figure; measured 5e-8, the
 * round-off of the stiff hold); the top turns by less than
 * 2 M / K_rot; the reference point's displacement is the top face's mean. */
/* ctest-label: verification */
#include "test_contact_util.h"


enum { NX = 2, NZ = 20 };
static const double B = 2.0, L = 40.0, P = 1.0;

int main(void) {
  ff_model m;
  tm_box(&m, NX, NX, NZ, B, B, L);
  int mat = tm_material(&m, "column", "linear_elastic", "E=1000, nu=0.3", NULL, NULL);
  for (int e = 0; e < m.nhex; e++) m.hex_mat[e] = mat;
  int st = tm_step(&m, 0, 1.0, 1e-4);
  for (int v = 0; v < m.nnode; v++)
    if (m.x[3 * v + 2] == 0.0)
      for (int d = 0; d < 3; d++) tm_fix(&m, st, v, d, 0.0);
  int top = tc_nset_plane(&m, "TOP", 2, L);
  m.coupling = calloc(1, sizeof(ff_coupling));
  m.ncoupling = 1;
  m.coupling[0].name = strdup("hold");
  m.coupling[0].nset = top;
  m.coupling[0].ref[0] = B / 2, m.coupling[0].ref[1] = B / 2, m.coupling[0].ref[2] = L;
  const ff_set *T = &m.nset[top];
  for (int k = 0; k < T->n; k++) tm_load(&m, st, T->item[k], 0, P / T->n);
  ff_result r;
  ff_solve_stats ss;
  tc_solve(&m, &r, &ss, NULL);
  CHECK(ss.converged, "not converged: %s", ss.message);
  /* Balance: reactions + applied loads (the hold adds a pure moment). */
  double F[3] = {P, 0, 0}, Mo[3] = {0, 0, 0};
  for (int v = 0; v < m.nnode; v++) {
    double f[3] = {r.rf[3 * v], r.rf[3 * v + 1], r.rf[3 * v + 2]};
    for (int i = 0; i < 3; i++) F[i] += f[i];
    double x[3] = {m.x[3 * v] + r.u[3 * v], m.x[3 * v + 1] + r.u[3 * v + 1], m.x[3 * v + 2] + r.u[3 * v + 2]};
    Mo[0] += x[1] * f[2] - x[2] * f[1], Mo[1] += x[2] * f[0] - x[0] * f[2], Mo[2] += x[0] * f[1] - x[1] * f[0];
  }
  for (int k = 0; k < T->n; k++) { /* the applied force's moment */
    int v = T->item[k];
    double x[3] = {m.x[3 * v] + r.u[3 * v], m.x[3 * v + 1] + r.u[3 * v + 1], m.x[3 * v + 2] + r.u[3 * v + 2]};
    double f = P / T->n;
    Mo[1] += x[2] * f, Mo[2] -= x[1] * f;
  }
  const double *Mh = r.coupling_moment;
  for (int i = 0; i < 3; i++) Mo[i] += Mh[i];
  CHECK(fabs(F[0]) < 1e-6 * P && fabs(F[1]) < 1e-6 * P && fabs(F[2]) < 1e-6 * P,
        "forces do not balance: (%.3e, %.3e, %.3e) N", F[0], F[1], F[2]);
  CHECK(fabs(Mo[0]) < 1e-6 * P * L && fabs(Mo[1]) < 1e-6 * P * L && fabs(Mo[2]) < 1e-6 * P * L,
        "moments do not balance: (%.3e, %.3e, %.3e) N mm", Mo[0], Mo[1], Mo[2]);
  CHECK(fabs(fabs(Mh[1]) - P * L / 2) < 0.02 * P * L / 2, "hold moment %.6g N mm about y, fixed-guided beam %.6g",
        Mh[1], P * L / 2);
  CHECK(fabs(Mh[0]) < 1e-6 * P * L && fabs(Mh[2]) < 1e-6 * P * L, "hold moment (%.3e, -, %.3e) about x, z", Mh[0],
        Mh[2]);
  double rot = sqrt(r.coupling_rot[0] * r.coupling_rot[0] + r.coupling_rot[1] * r.coupling_rot[1] +
                    r.coupling_rot[2] * r.coupling_rot[2]);
  CHECK(rot < 2 * fabs(Mh[1]) / 1e9, "the top turned %.3e rad under the hold (K_rot 1e9 N mm/rad)", rot);
  double ub[3] = {0, 0, 0};
  for (int k = 0; k < T->n; k++)
    for (int i = 0; i < 3; i++) ub[i] += r.u[3 * T->item[k] + i] / T->n;
  for (int i = 0; i < 3; i++)
    CHECK(fabs(ub[i] - r.coupling_u[3 * 0 + i]) < 1e-12 + 1e-9 * fabs(ub[i]), "reference point displacement %d: %.9g, mean %.9g",
          i, r.coupling_u[i], ub[i]);
  if (getenv("FF_TEST_VERBOSE"))
    printf("hold moment (%.4g, %.6g, %.4g) N mm (P L / 2 = %.6g), rotation %.2e rad, top displacement %.6g mm\n", Mh[0],
           Mh[1], Mh[2], P * L / 2, rot, ub[0]);
  ff_result_free(&r);
  ff_solve_stats_free(&ss);
  ff_model_free(&m);
  return fails ? 1 : 0;
}
