/* Contact patch test: a block standing on a rigid frictionless plane under a uniform pressure on
 * its top face. The exact solution is uniaxial stress (lateral expansion free): the contact
 * pressure is the applied pressure at every node of the sole, the top sinks by p H / E. Checked
 * small strain (linear elastic) and large strain (neo-Hookean, 10 % compression, pressure by
 * current area), with symmetry planes x = 0 and y = 0 holding the two horizontal rigid modes.
 * Tolerances: pressure uniform to 1e-3 (the issue asks 1 %; equilibrium alone makes it exact, so
 * only the solver's residual tolerance 1e-4 of the load shows), total force to 1e-6, the
 * penetration below the augmented Lagrangian's default 1e-3 mm. */
/* ctest-label: verification */
#include "test_contact_util.h"


enum { NX = 8, NY = 8, NZ = 4 };
static const double L = 10.0, H = 5.0, E = 1.0, NU = 0.3;

static void run(int nlgeom, double p) {
  ff_model m;
  tm_box(&m, NX, NY, NZ, L, L, H);
  char spec[64];
  snprintf(spec, sizeof(spec), "E=%g, nu=%g", E, NU);
  int mat = tm_material(&m, "block", nlgeom ? "neo_hookean" : "linear_elastic", spec, NULL, NULL);
  for (int e = 0; e < m.nhex; e++) m.hex_mat[e] = mat;
  int st = tm_step(&m, nlgeom, nlgeom ? 0.25 : 1.0, 1e-4);
  for (int i = 0; i < m.nnode; i++) {
    if (m.x[3 * i] == 0.0) tm_fix(&m, st, i, 0, 0.0);
    if (m.x[3 * i + 1] == 0.0) tm_fix(&m, st, i, 1, 0.0);
  }
  int sole = tc_nset_plane(&m, "SOLE", 2, 0.0);
  tc_plane(&m, sole, (double[3]){0, 0, 0}, (double[3]){0, 0, 1}, 0.0);
  tc_top_traction(&m, st, NX, NY, NZ, L, L, 2, -p);
  ff_result r;
  ff_solve_stats ss;
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.tol_force = 1e-9; /* so that the balance checked below to 1e-6 is not the residual's */
  tc_solve(&m, &r, &ss, &o);
  CHECK(ss.converged, "nlgeom %d: not converged: %s", nlgeom, ss.message);
  /* With contact, a step's second increment starts from the tangent predictor, not from the
   * extrapolation of the first (which brings the body onto the plane); the others extrapolate. */
  if (nlgeom && ss.ncutbacks == 0)
    CHECK(ss.nincrements >= 3 && ss.nextrapolated == ss.nincrements - 2,
          "nlgeom: %d increments, %d started from the extrapolation (expected all but the first two)", ss.nincrements,
          ss.nextrapolated);
  const ff_set *S = &m.nset[sole];
  double total = 0, worst = 0, pen = 0;
  const double a = (L / NX) * (L / NY);
  for (int k = 0; k < S->n; k++) {
    int v = S->item[k];
    double fz = r.fc[3 * v + 2];
    total += fz;
    CHECK(fabs(r.fc[3 * v]) < 1e-12 && fabs(r.fc[3 * v + 1]) < 1e-12, "node %d: tangential force without friction", v);
    CHECK(r.contact_state[v] != FF_CONTACT_OPEN, "node %d open", v);
    /* Pressure: by reference area in the small-strain case, by current area in the large. */
    double i = m.x[3 * v] / (L / NX), j = m.x[3 * v + 1] / (L / NY);
    double w = ((i < 0.5 || i > NX - 0.5) ? 0.5 : 1.0) * ((j < 0.5 || j > NY - 0.5) ? 0.5 : 1.0);
    double area = nlgeom ? r.contact_area[v] : w * a;
    double pc = fz / area;
    /* Expected: p (small strain); p over the area ratio of the current top (large strain: the
     * nominal top load p L^2 spread over the expanded sole). */
    double expect = p;
    if (nlgeom) {
      double lx = L + r.u[3 * tm_node(NX, NY, NX, 0, 0)], ly = L + r.u[3 * tm_node(NX, NY, 0, NY, 0) + 1];
      expect = p * L * L / (lx * ly);
    }
    double rel = fabs(pc - expect) / expect;
    if (rel > worst) worst = rel;
    if (-r.u[3 * v + 2] > pen) pen = -r.u[3 * v + 2];
  }
  CHECK(worst < 1e-3, "nlgeom %d: contact pressure not uniform: worst relative error %.3e", nlgeom, worst);
  CHECK(fabs(total - p * L * L) < 1e-6 * p * L * L, "nlgeom %d: total contact force %.9g, applied %.9g", nlgeom, total,
        p * L * L);
  CHECK(pen <= 1e-3 + 1e-12, "nlgeom %d: penetration %.3e mm above the tolerance", nlgeom, pen);
  double utop = r.u[3 * tm_node(NX, NY, NX / 2, NY / 2, NZ) + 2];
  if (!nlgeom) CHECK(fabs(utop + p * H / E) < 1e-3 * p * H / E + 1e-3, "top sinks %.6g, expected %.6g", utop, -p * H / E);
  if (getenv("FF_TEST_VERBOSE"))
    printf("nlgeom %d: pressure error %.2e, total %.9g (applied %.9g), penetration %.2e mm, top %.6g, %d iterations, "
           "%d augmentations\n",
           nlgeom, worst, total, p * L * L, pen, utop, ss.niterations, ss.naugment);
  ff_result_free(&r);
  ff_solve_stats_free(&ss);
  ff_model_free(&m);
}

int main(void) {
  run(0, 0.001);
  run(1, 0.1);
  return fails ? 1 : 0;
}
