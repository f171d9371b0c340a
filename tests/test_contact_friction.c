/* Coulomb friction on a rigid plane: a block (10 x 10 x 5 mm, linear elastic E = 100 MPa) pressed
 * on the plane by a vertical force N, friction coefficient mu = 0.5, and a sideways load T on its
 * top (the load inclined at atan(T/N) from the normal):
 *  - T = 0.3 N: it sticks. The friction forces balance T exactly (1e-6), the block moves
 *    sideways only by its elastic shear (less than twice T H / (G A)) and at most the rim of the
 *    sole slips.
 *  - T = 0.7 N: it slides; a static solve has no equilibrium and must end unconverged, with the
 *    reason naming the slip on the plane, not crash and not report a converged state.
 *  - the sole moved 0.05 mm sideways (prescribed), under N: every sole node slips and the
 *    friction forces' magnitudes sum to mu N to 1e-3 (the augmented Lagrangian stops when the slip
 *    bounds move by less than friction_tol, 1e-2 by default, of the total normal force), node by
 *    node within mu friction_tol N in all, and to 1e-9 of mu N with friction_tol at 1e-12, in
 *    more rounds; opposing the motion (along x to 1e-3:
 *    the slip directions fan out by the sole's lateral expansion);
 *  - the same stick and slide in a large-deformation step of four increments, with friction
 *    released after the load ramp and with friction along it (ff_step.friction_ramp), each with
 *    the exact rounds in every increment, with one round on the load path, and with that and
 *    each increment's first round sticking (ff_contact_plane.stick_first). */
/* ctest-label: verification */
#include "test_contact_util.h"


enum { NX = 6, NY = 6, NZ = 3 };
static const double L = 10.0, H = 5.0, E = 100.0, NU = 0.3, MU = 0.5, P = 0.1; /* N = P L^2 = 10 N */

/* mode 0: push the top with T by force, 1: move the sole by 0.05 mm; path 0: a linear step (one
 * increment, the law at once), 1: large deformation in increments of 0.25 with friction released
 * after the ramp, 2: the same with friction along the ramp. */
static void build(ff_model *m, int mode, double T, int *sole, int path) {
  tm_box(m, NX, NY, NZ, L, L, H);
  char spec[64];
  snprintf(spec, sizeof(spec), "E=%g, nu=%g", E, NU);
  int mat = tm_material(m, "block", "linear_elastic", spec, NULL, NULL);
  for (int e = 0; e < m->nhex; e++) m->hex_mat[e] = mat;
  int st = tm_step(m, path > 0, path > 0 ? 0.25 : 1.0, 1e-4);
  if (path > 0) m->step[st].dtmax = 0.25;
  m->step[st].friction_ramp = path == 2;
  *sole = tc_nset_plane(m, "SOLE", 2, 0.0);
  tc_plane(m, *sole, (double[3]){0, 0, 0}, (double[3]){0, 0, 1}, MU);
  tc_top_traction(m, st, NX, NY, NZ, L, L, 2, -P);
  if (mode == 0) tc_top_traction(m, st, NX, NY, NZ, L, L, 0, T / (L * L));
  else
    for (int k = 0; k < m->nset[*sole].n; k++) tm_fix(m, st, m->nset[*sole].item[k], 0, 0.05);
}

static void sums(const ff_model *m, const ff_result *r, int sole, double f[3], int *nslip, int *nopen) {
  const ff_set *S = &m->nset[sole];
  f[0] = f[1] = f[2] = 0;
  *nslip = *nopen = 0;
  for (int k = 0; k < S->n; k++) {
    int v = S->item[k];
    for (int i = 0; i < 3; i++) f[i] += r->fc[3 * v + i];
    *nslip += r->contact_state[v] == FF_CONTACT_SLIP;
    *nopen += r->contact_state[v] == FF_CONTACT_OPEN;
  }
}

/* Solved to equilibrium well below the 1e-6 checked (the default force tolerance is 1e-4); with
 * path_rounds, one round of iterations at 1e-4 in the increments before the last (a case's
 * default load path, docs/contact.md "Rounds on the load path"). */
static void solve_tight_path(ff_model *m, ff_result *r, ff_solve_stats *ss, int path_rounds) {
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.tol_force = 1e-9;
  if (path_rounds) o.path_rounds = 1, o.tol_force_path = 1e-4;
  tc_solve(m, r, ss, &o);
}

int main(void) {
  const double N = P * L * L, G = E / (2 * (1 + NU));
  const int verbose = getenv("FF_TEST_VERBOSE") != NULL;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  { /* sticks */
    ff_model m;
    int sole;
    const double T = 0.3 * N;
    build(&m, 0, T, &sole, 0);
    ff_result r;
    ff_solve_stats ss;
    solve_tight_path(&m, &r, &ss, 0);
    CHECK(ss.converged, "stick: not converged: %s", ss.message);
    double f[3];
    int nslip, nopen;
    sums(&m, &r, sole, f, &nslip, &nopen);
    CHECK(fabs(f[0] + T) < 1e-6 * T, "stick: friction %.9g N, applied %.9g N", f[0], T);
    CHECK(fabs(f[2] - N) < 1e-6 * N, "stick: normal force %.9g N, applied %.9g N", f[2], N);
    double ux = r.u[3 * tm_node(NX, NY, NX / 2, NY / 2, 0)], shear = T * H / (G * L * L);
    CHECK(fabs(ux) < 2 * shear, "stick: the sole moved %.3e mm sideways (elastic shear of the block %.3e mm)", ux, shear);
    int rim = 4 * NX; /* nodes on the sole's boundary */
    CHECK(nslip <= rim, "stick: %d sole nodes slip, more than the %d on the rim", nslip, rim);
    if (verbose)
      printf("stick: friction %.6g N (T %.6g), sole centre moved %.3e mm (shear %.3e), %d of %d slipping, %d open\n", f[0],
             T, ux, shear, nslip, m.nset[sole].n, nopen);
    ff_result_free(&r);
    ff_solve_stats_free(&ss);
    ff_model_free(&m);
  }
  /* slides: with the default friction_tol, and with one so tight that the rounds go on until
   * the slip bounds are Coulomb's to round-off (more rounds, and the sum exact to 1e-9) */
  int naug_default = 0;
  for (int tight = 0; tight <= 1; tight++) {
    ff_model m;
    int sole;
    build(&m, 1, 0, &sole, 0);
    if (tight) m.contact[0].friction_tol = 1e-12;
    const char *how = tight ? "slide, friction_tol 1e-12" : "slide";
    ff_result r;
    ff_solve_stats ss;
    tc_solve(&m, &r, &ss, NULL);
    CHECK(ss.converged, "%s: not converged: %s", how, ss.message);
    double f[3];
    int nslip, nopen;
    sums(&m, &r, sole, f, &nslip, &nopen);
    /* Each node's friction has the magnitude mu lam (Coulomb); along x it loses a little to the
     * sole's lateral (Poisson) spreading, which turns the slip directions outwards by ~0.03 rad. */
    double tsum = 0, tnode = 0; /* node by node: | |t| - mu lam | summed */
    for (int k = 0; k < m.nset[sole].n; k++) {
      int v = m.nset[sole].item[k];
      const double t = hypot(r.fc[3 * v], r.fc[3 * v + 1]);
      tsum += t;
      tnode += fabs(t - MU * r.fc[3 * v + 2]);
    }
    CHECK(fabs(tsum - MU * f[2]) < 1e-3 * MU * N, "%s: friction magnitudes sum to %.12g N, mu N = %.12g N", how, tsum,
          MU * f[2]);
    /* node by node within the tolerance's bound, mu friction_tol N */
    const double ttol = tight ? 1e-9 : 1e-2;
    CHECK(tnode < ttol * MU * N, "%s: the nodes' friction off mu lam by %.3g N in all (bound %.3g N)", how, tnode,
          ttol * MU * N);
    CHECK(f[0] < 0 && fabs(f[0] + MU * N) < 1e-3 * MU * N, "%s: friction along x %.9g N, mu N = %.9g N", how, f[0],
          -MU * N);
    CHECK(nslip == m.nset[sole].n, "%s: %d of %d sole nodes slip", how, nslip, m.nset[sole].n);
    if (tight)
      CHECK(ss.naugment > naug_default, "%s: %d rounds, no more than the default tolerance's %d", how, ss.naugment,
            naug_default);
    else
      naug_default = ss.naugment;
    if (verbose)
      printf("%s: friction %.9g N (mu N %.6g), node by node %.3e of mu N off mu lam, normal %.9g N, %d of %d "
             "slipping, %d augmentations\n",
             how, f[0], MU * N, tnode / (MU * N), f[2], nslip, m.nset[sole].n, ss.naugment);
    ff_result_free(&r);
    ff_solve_stats_free(&ss);
    ff_model_free(&m);
  }
  { /* cannot stand */
    ff_model m;
    int sole;
    build(&m, 0, 0.7 * N, &sole, 0);
    ff_result r;
    ff_solve_stats ss;
    TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
    int rc = ff_solve(&m, NULL, &r, &ss, &ctx);
    CHECK(rc == FF_OK, "over the friction limit: ff_solve returned %d (%s) instead of a reason", rc, ctx.err_msg);
    CHECK(!ss.converged, "over the friction limit: reported converged");
    CHECK(strstr(ss.message, "slip") != NULL, "over the friction limit: the reason does not name the slip: %s",
          ss.message);
    if (verbose) printf("over the limit: %s (%s)\n", ff_reason_name(ss.reason), ss.message);
    ff_result_free(&r);
    ff_solve_stats_free(&ss);
    ff_model_free(&m);
  }
  /* Loaded in increments (large deformation), friction released after the ramp or acting along
   * it, each with the exact rounds in every increment and with one round on the load path (a
   * case's default): the block sticks under T = 0.3 N, the friction balancing T, at most the rim
   * slipping and the sole moving sideways by less than twice the block's elastic shear; and slides
   * when its sole is moved, the friction forces summing to mu N. (Friction is path-dependent:
   * the two ways to the full load need not give the same sideways displacement within that.) */
  for (int path = 1; path <= 2; path++)
    for (int mode = 0; mode < 2; mode++)
      for (int rounds = 0; rounds <= 2; rounds++) {
        char how[128];
        snprintf(how, sizeof(how), "friction %s, %s", path == 1 ? "released after the ramp" : "along the ramp",
                 rounds == 2 ? "one round on the path, each increment starting to stick"
                 : rounds    ? "one round on the path"
                             : "every round");
        ff_model m;
        int sole;
        const double T = 0.3 * N;
        build(&m, mode, mode ? 0 : T, &sole, path);
        m.contact[m.ncontact - 1].stick_first = rounds == 2; /* each increment's first round sticking */
        ff_result r;
        ff_solve_stats ss;
        solve_tight_path(&m, &r, &ss, rounds > 0);
        CHECK(ss.converged, "%s, %s: not converged: %s", how, mode ? "slide" : "stick", ss.message);
        double f[3];
        int nslip, nopen;
        sums(&m, &r, sole, f, &nslip, &nopen);
        CHECK(fabs(f[2] - N) < 1e-6 * N, "%s: normal force %.9g N, applied %.9g N", how, f[2], N);
        if (mode == 0) {
          double ux = r.u[3 * tm_node(NX, NY, NX / 2, NY / 2, 0)], shear = T * H / (G * L * L);
          CHECK(fabs(f[0] + T) < 1e-6 * T, "%s, stick: friction %.9g N, applied %.9g N", how, f[0], T);
          CHECK(nslip <= 4 * NX, "%s, stick: %d sole nodes slip, more than the rim's %d", how, nslip, 4 * NX);
          CHECK(fabs(ux) < 2 * shear, "%s, stick: the sole moved %.3e mm sideways (elastic shear %.3e mm)", how, ux,
                shear);
        } else {
          double tsum = 0;
          for (int k = 0; k < m.nset[sole].n; k++) {
            int v = m.nset[sole].item[k];
            tsum += hypot(r.fc[3 * v], r.fc[3 * v + 1]);
          }
          CHECK(fabs(tsum - MU * f[2]) < 1e-3 * MU * N && nslip == m.nset[sole].n,
                "%s, slide: friction magnitudes sum to %.9g N, mu N = %.9g N; %d of %d slip", how, tsum, MU * f[2],
                nslip, m.nset[sole].n);
          CHECK(f[0] < 0 && fabs(f[0] + MU * N) < 1e-3 * MU * N, "%s, slide: friction along x %.9g N, mu N = %.9g N",
                how, f[0], -MU * N);
        }
        if (verbose)
          printf("%s, %s: friction %.9g N, normal %.9g N, %d of %d slipping, %d increments, %d iterations, %d rounds\n",
                 how, mode ? "slide" : "stick", f[0], f[2], nslip, m.nset[sole].n, ss.nincrements, ss.niterations,
                 ss.naugment);
        ff_result_free(&r);
        ff_solve_stats_free(&ss);
        ff_model_free(&m);
      }
  return fails ? 1 : 0;
}
