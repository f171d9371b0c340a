/* Surface checks: a sound sphere passes; an open surface, an inconsistently oriented one, a
 * degenerate face, a pinched vertex, a self-intersecting surface and two overlapping bones each
 * give FF_ERR_INPUT with a message naming what is wrong (asserted on substrings); a reversed
 * surface is flipped; the winding number is exact, also for rays through vertices and edges; a
 * box's volume moments match the closed form.
 * ctest-label: unit */
#include "footfe/mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FAIL(...) do { fprintf(stderr, "test_mesh_surface_checks: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

static int expect_input_error(ff_surface *s, const char *what, const char *sub1, const char *sub2) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int rc = ff_surface_validate(s, NULL, &ctx);
  if (rc != FF_ERR_INPUT) FAIL("%s: expected FF_ERR_INPUT, got %d (%s)", what, rc, ctx.err_msg);
  if (!strstr(ctx.err_msg, sub1) || (sub2 && !strstr(ctx.err_msg, sub2)))
    FAIL("%s: message lacks '%s'/'%s': %s", what, sub1, sub2 ? sub2 : "", ctx.err_msg);
  return 0;
}

static int merge(const ff_surface *a, const ff_surface *b, const char *name, ff_surface *out, ff_ctx *ctx) {
  int nv = a->nvert + b->nvert, nt = a->ntri + b->ntri;
  double *x = malloc(3 * (size_t)nv * sizeof(double));
  int *t = malloc(3 * (size_t)nt * sizeof(int));
  memcpy(x, a->x, 3 * (size_t)a->nvert * sizeof(double));
  memcpy(x + 3 * a->nvert, b->x, 3 * (size_t)b->nvert * sizeof(double));
  memcpy(t, a->tri, 3 * (size_t)a->ntri * sizeof(int));
  for (int i = 0; i < 3 * b->ntri; i++) t[3 * a->ntri + i] = b->tri[i] + a->nvert;
  int rc = ff_surface_set(out, name, nv, x, nt, t, ctx);
  free(x);
  free(t);
  if (rc == FF_OK) rc = ff_surface_weld(out, FF_WELD_REL_TOL, NULL, ctx);
  return rc;
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  const double c0[3] = {0, 0, 0};
  ff_surface sph;
  if (ff_surface_make_sphere(&sph, c0, 10.0, 3, &ctx)) FAIL("sphere: %s", ctx.err_msg);
  ff_surface_report r;
  if (ff_surface_validate(&sph, &r, &ctx)) FAIL("sound sphere rejected: %s", ctx.err_msg);
  double vex = 4.0 / 3.0 * M_PI * 1000.0;
  if (r.volume > vex || r.volume < 0.97 * vex || r.ncomponents != 1 || r.reversed)
    FAIL("sphere: volume %g (exact %g, the inscribed icosphere must be within 3 %% below), %d components", r.volume, vex,
         r.ncomponents);

  /* winding: the centre ray along +x passes through a vertex of the icosphere (level >= 1) */
  if (ff_surface_winding(&sph, c0) != 1) FAIL("winding at the centre is %d, expected 1", ff_surface_winding(&sph, c0));
  srand(7);
  for (int i = 0; i < 2000; i++) {
    double p[3];
    for (int d = 0; d < 3; d++) p[d] = 24.0 * rand() / RAND_MAX - 12.0;
    if (i % 3 == 0) p[1] = sph.x[3 * (i % sph.nvert) + 1], p[2] = sph.x[3 * (i % sph.nvert) + 2]; /* through a vertex */
    double rr = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (rr > 9.0 && rr < 10.01) continue; /* between the icosphere and the sphere */
    int want = rr < 9.0, got = ff_surface_winding(&sph, p);
    if (got != want) FAIL("winding at (%g %g %g), r = %g: %d, expected %d", p[0], p[1], p[2], rr, got, want);
  }
  /* closest point: to the box from outside a face, an edge and a corner, and from inside */
  {
    ff_surface box;
    const double lo[3] = {0, 0, 0}, hi[3] = {10, 10, 10};
    ff_surface_make_box(&box, lo, hi, &ctx);
    const double p[4][3] = {{5, 5, 13}, {13, 5, -4}, {-1, -2, -2}, {5, 5, 2}};
    const double q[4][3] = {{5, 5, 10}, {10, 5, 0}, {0, 0, 0}, {5, 5, 0}};
    const double dist[4] = {3, 5, 3, 2};
    for (int i = 0; i < 4; i++) {
      double c[3];
      int t;
      double d = ff_surface_closest(&box, p[i], c, &t);
      if (fabs(d - dist[i]) > 1e-12 || t < 0 || fabs(c[0] - q[i][0]) + fabs(c[1] - q[i][1]) + fabs(c[2] - q[i][2]) > 1e-12)
        FAIL("closest point %d: distance %g at (%g %g %g)", i, d, c[0], c[1], c[2]);
    }
    ff_surface_free(&box);
  }
  /* a box: rays along its edges and faces */
  {
    ff_surface box;
    const double lo[3] = {0, 0, 0}, hi[3] = {10, 10, 10};
    if (ff_surface_make_box(&box, lo, hi, &ctx)) FAIL("box: %s", ctx.err_msg);
    for (int i = 0; i <= 20; i++)
      for (int j = 0; j <= 20; j++) {
        double p[3] = {-3.0 + 0.8 * i, -5.0 + 1.0 * j, 5.0};
        double q[3] = {p[0], 0.0, 10.0 * (j % 2)}; /* exactly on an edge line of the ray grid */
        int inside = p[0] > 0 && p[0] < 10 && p[1] > 0 && p[1] < 10;
        if (p[1] != 0 && p[1] != 10 && p[0] != 0 && p[0] != 10 && ff_surface_winding(&box, p) != inside)
          FAIL("box winding at (%g %g %g)", p[0], p[1], p[2]);
        int w = ff_surface_winding(&box, q);
        if (w != 0 && w != 1) FAIL("box winding on an edge line is %d", w);
      }
    ff_surface_free(&box);
  }

  /* open */
  {
    ff_surface s;
    ff_surface_copy(&sph, &s, &ctx);
    s.ntri -= 1;
    if (expect_input_error(&s, "open surface", "not closed", "3 boundary edges")) return 1;
    ff_surface_free(&s);
  }
  /* inconsistent orientation */
  {
    ff_surface s;
    ff_surface_copy(&sph, &s, &ctx);
    int q = s.tri[1];
    s.tri[1] = s.tri[2], s.tri[2] = q;
    if (expect_input_error(&s, "flipped triangle", "inconsistently oriented", "3 edges")) return 1;
    if (ff_surface_check(&s, &r, &ctx) || r.nunbalanced_edges != 3) FAIL("flipped triangle: %d unbalanced edges", r.nunbalanced_edges);
    ff_surface_free(&s);
  }
  /* all reversed: accepted and flipped */
  {
    ff_surface s;
    ff_surface_copy(&sph, &s, &ctx);
    ff_surface_flip(&s);
    if (ff_surface_validate(&s, &r, &ctx)) FAIL("reversed sphere rejected: %s", ctx.err_msg);
    if (!r.reversed || ff_surface_volume(&s) <= 0.0) FAIL("reversed sphere not flipped");
    ff_surface_free(&s);
  }
  /* degenerate: a zero-area sliver that keeps the cube closed and consistent */
  {
    const double x[9][3] = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {0, 0, 10},
                            {10, 0, 10}, {10, 10, 10}, {0, 10, 10}, {5, 0, 0}};
    const int t[13][3] = {{8, 0, 3}, {8, 3, 2}, {8, 2, 1}, {1, 0, 8}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5},
                          {0, 5, 4}, {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}};
    int tt[14 * 3];
    memcpy(tt, t, sizeof(t));
    tt[39] = 0, tt[40] = 7, tt[41] = 3;
    ff_surface s;
    if (ff_surface_set(&s, "sliver.stl", 9, &x[0][0], 14, tt, &ctx)) FAIL("set: %s", ctx.err_msg);
    if (expect_input_error(&s, "degenerate", "sliver.stl: 1 degenerate", "(5.000, 0.000, 0.000)")) return 1;
    ff_surface_free(&s);
  }
  /* two cubes touching at one corner: a pinched (non-manifold) vertex */
  {
    ff_surface a, b, s;
    const double lo[3] = {0, 0, 0}, mid[3] = {10, 10, 10}, hi[3] = {20, 20, 20};
    ff_surface_make_box(&a, lo, mid, &ctx);
    ff_surface_make_box(&b, mid, hi, &ctx);
    if (merge(&a, &b, "pinch", &s, &ctx)) FAIL("merge: %s", ctx.err_msg);
    if (expect_input_error(&s, "pinched vertex", "not manifold", "(10.000, 10.000, 10.000)")) return 1;
    if (ff_surface_check(&s, &r, &ctx) || r.nunbalanced_edges != 0) FAIL("pinch: %d unbalanced edges", r.nunbalanced_edges);
    ff_surface_free(&s);
    /* two overlapping cubes in one surface: self-intersection */
    const double lo2[3] = {5, 5, 5}, hi2[3] = {15, 15.5, 16};
    ff_surface_free(&b);
    ff_surface_make_box(&b, lo2, hi2, &ctx);
    if (merge(&a, &b, "twocubes.obj", &s, &ctx)) FAIL("merge: %s", ctx.err_msg);
    if (expect_input_error(&s, "self-intersection", "twocubes.obj: surface intersects itself", "crossing triangle pairs"))
      return 1;
    ff_surface_free(&s);
    ff_surface_free(&a);
    ff_surface_free(&b);
  }
  /* a fine sphere inside a box of 12 large triangles: no crossing, two components (and the
   * grid must not blow up on the large triangles) */
  {
    ff_surface fine, box, s;
    const double lo[3] = {-50, -50, -50}, hi[3] = {50, 50, 50};
    ff_surface_make_sphere(&fine, c0, 20.0, 5, &ctx);
    ff_surface_make_box(&box, lo, hi, &ctx);
    if (merge(&fine, &box, "nested", &s, &ctx)) FAIL("merge: %s", ctx.err_msg);
    if (ff_surface_check(&s, &r, &ctx)) FAIL("check: %s", ctx.err_msg);
    if (r.nself_intersections != 0 || r.ncomponents != 2 || r.nboundary_edges != 0)
      FAIL("nested shells: %d crossings, %d components", r.nself_intersections, r.ncomponents);
    ff_surface_free(&fine);
    ff_surface_free(&box);
    ff_surface_free(&s);
  }
  /* two bones: overlapping and apart */
  {
    ff_surface two[2];
    const double c1[3] = {17, 0, 0}, c2[3] = {25, 0, 0};
    ff_surface_copy(&sph, &two[0], &ctx);
    ff_surface_make_sphere(&two[1], c1, 10.0, 3, &ctx);
    free(two[0].name), free(two[1].name);
    ff_strdup("talus", &two[0].name, &ctx);
    ff_strdup("navicular", &two[1].name, &ctx);
    ff_error_clear(&ctx);
    int rc = ff_surfaces_validate(2, two, &ctx);
    if (rc != FF_ERR_INPUT || !strstr(ctx.err_msg, "talus and navicular overlap") || !strstr(ctx.err_msg, "inside"))
      FAIL("overlap: rc %d, message: %s", rc, ctx.err_msg);
    ff_surface_free(&two[1]);
    ff_surface_make_sphere(&two[1], c2, 10.0, 3, &ctx);
    ff_error_clear(&ctx);
    if (ff_surfaces_validate(2, two, &ctx)) FAIL("separate spheres rejected: %s", ctx.err_msg);
    ff_surface_free(&two[0]);
    ff_surface_free(&two[1]);
  }
  /* volume moments of a box against the closed form: V = abc, the centre, C = diag(a^2, b^2, c^2) / 12
   * (a box turned inside out: V negative, the same centre and C), to 1e-12 relative */
  for (int flip = 0; flip < 2; flip++) {
    ff_surface box;
    const double lo[3] = {3, -2, 10}, hi[3] = {23, 4, 12.5}, a = 20, b = 6, c = 2.5;
    if (ff_surface_make_box(&box, lo, hi, &ctx)) FAIL("box: %s", ctx.err_msg);
    if (flip)
      for (int k = 0; k < box.ntri; k++) {
        int t = box.tri[3 * k + 1];
        box.tri[3 * k + 1] = box.tri[3 * k + 2], box.tri[3 * k + 2] = t;
      }
    double cen[3], V, C[9];
    ff_surface_volume_moments(&box, cen, &V, C);
    const double want[9] = {a * a / 12, 0, 0, 0, b * b / 12, 0, 0, 0, c * c / 12}, wc[3] = {13, 1, 11.25};
    double err = fabs(fabs(V) - a * b * c) / (a * b * c);
    for (int i = 0; i < 3; i++) err = fmax(err, fabs(cen[i] - wc[i]) / 25);
    for (int i = 0; i < 9; i++) err = fmax(err, fabs(C[i] - want[i]) / (a * a / 12));
    if (!(err < 1e-12) || (flip ? V > 0 : V < 0))
      FAIL("box volume moments%s: V %.17g, centre (%g, %g, %g), C diag (%g, %g, %g): error %.3g", flip ? " (inside out)" : "", V,
           cen[0], cen[1], cen[2], C[0], C[4], C[8], err);
    ff_surface_free(&box);
  }
  ff_surface_free(&sph);
  return 0;
}
