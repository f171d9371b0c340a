/* Rod ends spread over patches (model.h rod_patch_*, src/assembly/elements.c): the end is the
 * weighted mean of its patch nodes and its force is shared among them by the same weights.
 *  1. Closed form: a linear hex8 block 4 x 4 x 4 mm (E 100 MPa, nu 0, bottom on rollers) pulled
 *     at its top face by a linear rod (EA/L = 500 * 2 / 10 = 100 N/mm) whose lower end is the
 *     mean of the four top nodes and whose upper end, 10 mm above the face's centre, is moved up
 *     by 0.1 mm. Block and rod are springs in series (k_b = E A / H = 400 N/mm): the rod carries
 *     0.1 * 400 * 100 / 500 = 8 N and the face rises uniformly by 8 / 400 = 0.02 mm (nu = 0 and
 *     equal nodal forces on one hex8: a uniform uniaxial stress, exact). With the rod on one
 *     corner node instead, the face tilts (checked, so that the patch is what makes it uniform).
 *     Tolerance 1e-9 relative (a linear solve).
 *  2. Consistent tangent: an NLGEOM rod of the cubic ligament law between a three-node patch
 *     (weights 0.5, 0.3, 0.2) and a two-node patch, stretched 4 % and turned; every column of the
 *     term's tangent against central differences of its forces (step 1e-6 mm), to 1e-6 of the
 *     tangent's largest entry; the forces on each patch sum to the rod's axial force along its
 *     axis (1e-12 relative) and each node's share is its weight (1e-12).
 *  3. Why: a bone-like block (20 x 20 x 10 mm, E 7300 MPa, nu 0.3, linear, bottom fixed) pulled
 *     up by 100 N through a rod on the centre of its top face, meshed at h = 2, 1 and 0.5 mm. On
 *     one node the force is a point load and the peak element von Mises grows as the mesh is
 *     refined (about as 1/h^2: required to grow by more than 2.5 times from h = 1 to 0.5); spread
 *     over the top-face nodes within 2.5 mm (footfe's default patch) it settles (required to
 *     change by less than 25 % from h = 1 to 0.5). The figures are printed.
 * ctest-label: verification */
#include "test_contact_util.h"

#include "assembly/term.h"

/* Patches: CSR over the 2 * nrod ends. */
static void set_patches(ff_model *m, const int *start, const int *node, const double *w) {
  const int n = start[2 * m->nrod];
  m->rod_patch_start = tm_alloc(sizeof(int) * (size_t)(2 * m->nrod + 1));
  m->rod_patch_node = tm_alloc(sizeof(int) * (size_t)n);
  m->rod_patch_w = tm_alloc(sizeof(double) * (size_t)n);
  memcpy(m->rod_patch_start, start, sizeof(int) * (size_t)(2 * m->nrod + 1));
  memcpy(m->rod_patch_node, node, sizeof(int) * (size_t)n);
  memcpy(m->rod_patch_w, w, sizeof(double) * (size_t)n);
}

/* The block of part 1 with its anchor node (index 8), rod from `end0` (a top node) to the anchor;
 * patch: the four top nodes. Returns the rod's force; top[4] the top nodes' z displacements. */
static double block_pull(int patch, double top[4]) {
  ff_model m;
  tm_box(&m, 1, 1, 1, 4, 4, 4);
  m.x = realloc(m.x, sizeof(double) * 27);
  m.node_id = realloc(m.node_id, sizeof(int) * 9);
  m.x[24] = 2, m.x[25] = 2, m.x[26] = 14;
  m.node_id[8] = 9;
  m.nnode = 9;
  const int block = tm_material(&m, "block", "linear_elastic", "E=100, nu=0", NULL, NULL);
  m.hex_mat[0] = block;
  const int rod = tm_material(&m, "rod", NULL, NULL, "linear", "E=500");
  const int pair[2] = {4, 8};
  tm_rods(&m, 1, pair, rod, 2.0);
  if (patch) {
    const int start[3] = {0, 4, 5}, node[5] = {4, 5, 6, 7, 8};
    const double w[5] = {0.25, 0.25, 0.25, 0.25, 1.0};
    set_patches(&m, start, node, w);
  }
  const int st = tm_step(&m, 0, 1.0, 1e-3);
  for (int v = 0; v < 4; v++) tm_fix(&m, st, v, 2, 0.0); /* rollers */
  tm_fix(&m, st, 0, 0, 0.0), tm_fix(&m, st, 0, 1, 0.0), tm_fix(&m, st, 1, 1, 0.0);
  for (int d = 0; d < 2; d++) tm_fix(&m, st, 8, d, 0.0);
  tm_fix(&m, st, 8, 2, 0.1);
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.tol_force = 1e-12;
  ff_result r;
  ff_solve_stats ss;
  tc_solve(&m, &r, &ss, &o);
  CHECK(ss.converged, "block (patch %d): not converged: %s", patch, ss.message);
  for (int v = 0; v < 4; v++) top[v] = r.u[3 * (4 + v) + 2];
  const double N = r.rod_force[0];
  ff_result_free(&r);
  ff_solve_stats_free(&ss);
  ff_model_free(&m);
  return N;
}

static void part1(void) {
  double top[4];
  const double N = block_pull(1, top);
  CHECK(tm_rel(N, 8.0, 1e-12) <= 1e-9, "patch: rod force %.12g N, closed form 8 N", N);
  for (int v = 0; v < 4; v++)
    CHECK(tm_rel(top[v], 0.02, 1e-12) <= 1e-9, "patch: top node %d rises %.12g mm, closed form 0.02 mm", v, top[v]);
  printf("patch: rod %.12f N (8 closed form), top face %.9f %.9f %.9f %.9f mm (0.02)\n", N, top[0], top[1], top[2],
         top[3]);
  double t1[4];
  const double N1 = block_pull(0, t1);
  const double tilt = fmax(fmax(t1[0], t1[1]), fmax(t1[2], t1[3])) - fmin(fmin(t1[0], t1[1]), fmin(t1[2], t1[3]));
  CHECK(tilt > 1e-3, "one-node end: the top face should tilt, spread %.3g mm", tilt);
  printf("one node: rod %.6f N, top face %.6f %.6f %.6f %.6f mm (tilted by %.4f mm)\n", N1, t1[0], t1[1], t1[2], t1[3],
         tilt);
}

static void part2(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_model_init(&m);
  m.nnode = 5;
  m.x = tm_alloc(sizeof(double) * 15);
  m.node_id = tm_alloc(sizeof(int) * 5);
  const double X[15] = {0, 0, 0, 1.5, 0.2, 0, 0.3, 1.4, 0.1, 20, 3, 5, 21, 4.5, 5.5};
  memcpy(m.x, X, sizeof(X));
  for (int i = 0; i < 5; i++) m.node_id[i] = i + 1;
  const int lig = tm_material(&m, "lig", NULL, NULL, "ligament_cubic", "a=-4.09, b=5.388, c=0.287, e=0.0017");
  const int pair[2] = {0, 3};
  tm_rods(&m, 1, pair, lig, 1.0);
  const int start[3] = {0, 3, 5}, node[5] = {0, 1, 2, 3, 4};
  const double w[5] = {0.5, 0.3, 0.2, 0.6, 0.4};
  set_patches(&m, start, node, w);
  ff_term t;
  TM_OK(&ctx, ff_term_rod2(&m, &t, &ctx));
  int nodes[8];
  const int k = t.ops->nodes(t.data, 0, nodes);
  CHECK(k == 5 && t.max_nodes >= 5, "the patched rod has %d nodes (max_nodes %d), expected 5", k, t.max_nodes);
  /* a displacement: stretch the axis by 4 % and turn it a little */
  double u[15] = {0};
  const double ea[3] = {0.5 * 0 + 0.3 * 1.5 + 0.2 * 0.3, 0.3 * 0.2 + 0.2 * 1.4, 0.2 * 0.1};
  const double eb[3] = {0.6 * 20 + 0.4 * 21, 0.6 * 3 + 0.4 * 4.5, 0.6 * 5 + 0.4 * 5.5};
  for (int v = 3; v < 5; v++) {
    u[3 * v] = 0.04 * (eb[0] - ea[0]) + 0.3;
    u[3 * v + 1] = 0.04 * (eb[1] - ea[1]) - 0.5;
    u[3 * v + 2] = 0.04 * (eb[2] - ea[2]) + 0.2;
  }
  u[0] = 0.05, u[4] = -0.03, u[8] = 0.02;
  ff_term_state s = {.m = &m, .u = u, .nlgeom = 1, .want_K = 1, .load = 1.0};
  double fe[15], Ke[225], fp[15], fm[15], Kd[225], energy;
  t.ops->begin_increment(t.data, 1.0, 0.0);
  TM_OK(&ctx, t.ops->eval(t.data, 0, &s, fe, Ke, &energy, NULL));
  s.want_K = 0;
  double kmax = 0;
  for (int i = 0; i < 225; i++) kmax = fmax(kmax, fabs(Ke[i]));
  const double hstep = 1e-6;
  for (int j = 0; j < 15; j++) {
    const int v = nodes[j / 3];
    const double u0 = u[3 * v + j % 3];
    u[3 * v + j % 3] = u0 + hstep;
    TM_OK(&ctx, t.ops->eval(t.data, 0, &s, fp, Kd, &energy, NULL));
    u[3 * v + j % 3] = u0 - hstep;
    TM_OK(&ctx, t.ops->eval(t.data, 0, &s, fm, Kd, &energy, NULL));
    u[3 * v + j % 3] = u0;
    for (int i = 0; i < 15; i++) {
      const double fd = (fp[i] - fm[i]) / (2 * hstep);
      CHECK(fabs(fd - Ke[15 * i + j]) <= 1e-6 * kmax, "K[%d][%d] %.9g, central difference %.9g", i, j, Ke[15 * i + j],
            fd);
    }
  }
  /* each end's forces: the rod's force along its axis, shared by the weights */
  double a[3] = {0}, b[3] = {0};
  for (int q = 0; q < 5; q++)
    for (int i = 0; i < 3; i++) (q < 3 ? a : b)[i] += w[q] * (X[3 * q + i] + u[3 * q + i]);
  double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  double fa[3] = {0}, fb[3] = {0};
  for (int q = 0; q < 5; q++)
    for (int i = 0; i < 3; i++) (q < 3 ? fa : fb)[i] += fe[3 * q + i];
  const double N = fb[0] * d[0] / l + fb[1] * d[1] / l + fb[2] * d[2] / l;
  CHECK(N > 0, "the stretched rod's force %.6g N should be tensile", N);
  for (int i = 0; i < 3; i++) {
    CHECK(fabs(fa[i] + fb[i]) <= 1e-12 * N, "the ends' forces do not balance: %.3g", fa[i] + fb[i]);
    CHECK(fabs(fb[i] - N * d[i] / l) <= 1e-12 * N, "end b's force is not along the axis: %.12g vs %.12g", fb[i],
          N * d[i] / l);
  }
  for (int q = 0; q < 5; q++)
    for (int i = 0; i < 3; i++) {
      const double whole = q < 3 ? fa[i] : fb[i];
      CHECK(fabs(fe[3 * q + i] - w[q] * whole) <= 1e-12 * N, "node %d's share %.12g, its weight's %.12g", q,
            fe[3 * q + i], w[q] * whole);
    }
  printf("patched cubic rod at 4 %% stretch: %.6f N; tangent against central differences: %s\n", N,
         fails ? "FAILED" : "within 1e-6");
  t.ops->destroy(t.data);
  ff_model_free(&m);
}

/* Peak element von Mises of the block of part 3 at mesh size h, the rod's lower end spread over
 * the top-face nodes within R of the face's centre (R = 0: the centre node alone). */
static double block_peak(double h, double R) {
  const int nx = (int)lround(20 / h), nz = (int)lround(10 / h);
  ff_model m;
  tm_box(&m, nx, nx, nz, 20, 20, 10);
  const int top = tm_node(nx, nx, nx / 2, nx / 2, nz), anchor = m.nnode;
  m.x = realloc(m.x, sizeof(double) * 3 * (size_t)(m.nnode + 1));
  m.node_id = realloc(m.node_id, sizeof(int) * (size_t)(m.nnode + 1));
  m.x[3 * anchor] = 10, m.x[3 * anchor + 1] = 10, m.x[3 * anchor + 2] = 30;
  m.node_id[anchor] = anchor + 1;
  m.nnode++;
  const int bone = tm_material(&m, "bone", "linear_elastic", "E=7300, nu=0.3", NULL, NULL);
  for (int e = 0; e < m.nhex; e++) m.hex_mat[e] = bone;
  const int rod = tm_material(&m, "rod", NULL, NULL, "linear", "E=1000");
  const int pair[2] = {top, anchor};
  tm_rods(&m, 1, pair, rod, 1.0);
  int *node = tm_alloc(sizeof(int) * (size_t)(m.nnode + 1));
  double *w = tm_alloc(sizeof(double) * (size_t)(m.nnode + 1));
  int n = 0;
  node[n++] = top;
  for (int j = 0; j <= nx; j++)
    for (int i = 0; i <= nx; i++) {
      const int v = tm_node(nx, nx, i, j, nz);
      const double dx = m.x[3 * v] - 10, dy = m.x[3 * v + 1] - 10;
      if (v != top && dx * dx + dy * dy <= R * R) node[n++] = v;
    }
  node[n] = anchor;
  for (int k = 0; k < n; k++) w[k] = 1.0 / n;
  w[n] = 1.0;
  const int start[3] = {0, n, n + 1};
  set_patches(&m, start, node, w);
  free(node);
  free(w);
  const int st = tm_step(&m, 0, 1.0, 1e-3);
  for (int j = 0; j <= nx; j++)
    for (int i = 0; i <= nx; i++)
      for (int d = 0; d < 3; d++) tm_fix(&m, st, tm_node(nx, nx, i, j, 0), d, 0.0);
  tm_fix(&m, st, anchor, 0, 0.0), tm_fix(&m, st, anchor, 1, 0.0);
  tm_load(&m, st, anchor, 2, 100.0);
  ff_solver_options o;
  ff_solver_options_default(&o);
  ff_result r;
  ff_solve_stats ss;
  tc_solve(&m, &r, &ss, &o);
  CHECK(ss.converged, "block h %g R %g: not converged: %s", h, R, ss.message);
  double peak = 0;
  for (int e = 0; e < m.nhex; e++) peak = fmax(peak, r.hex_vm[e]);
  CHECK(fabs(r.rod_force[0] - 100.0) < 1e-6, "block h %g: the rod carries %.9g N, not the anchor's 100 N", h,
        r.rod_force[0]);
  ff_result_free(&r);
  ff_solve_stats_free(&ss);
  ff_model_free(&m);
  return peak;
}

static void part3(void) {
  const double hs[3] = {2, 1, 0.5};
  double one[3], patch[3];
  for (int k = 0; k < 3; k++) {
    one[k] = block_peak(hs[k], 0.0);
    patch[k] = block_peak(hs[k], 2.5);
    printf("block pulled by 100 N, h = %.1f mm: peak von Mises %.3f MPa on one node, %.3f MPa over the 2.5 mm patch\n",
           hs[k], one[k], patch[k]);
  }
  CHECK(one[2] > 2.5 * one[1], "one node: the peak grew only %.2f times from h = 1 to 0.5", one[2] / one[1]);
  CHECK(fabs(patch[2] / patch[1] - 1) < 0.25, "patch: the peak changed %.2f times from h = 1 to 0.5",
        patch[2] / patch[1]);
}

int main(void) {
  part1();
  part2();
  part3();
  return fails ? 1 : 0;
}
