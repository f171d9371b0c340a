/* Simple closed test surfaces: icosphere and box (see footfe/mesh.h). */
#include "footfe/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ff_surface_make_box(ff_surface *s, const double lo[3], const double hi[3], ff_ctx *ctx) {
  double x[24];
  for (int v = 0; v < 8; v++) {
    x[3 * v + 0] = (v & 1) ? hi[0] : lo[0];
    x[3 * v + 1] = (v & 2) ? hi[1] : lo[1];
    x[3 * v + 2] = (v & 4) ? hi[2] : lo[2];
  }
  /* outward, counter-clockwise seen from outside */
  static const int t[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                            2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  int err = ff_surface_set(s, "box", 8, x, 12, t, ctx);
  if (err == FF_OK && ff_surface_volume(s) < 0.0) ff_surface_flip(s); /* lo > hi on an odd number of axes */
  return err;
}

int ff_surface_make_sphere(ff_surface *s, const double c[3], double r, int level, ff_ctx *ctx) {
  int err = FF_OK;
  double *x = NULL;
  int *tri = NULL, *tri2 = NULL, *emid = NULL;
  ff_surface_init(s);
  FF_CHECK(ctx, level >= 0 && level <= 7 && r > 0.0, FF_ERR_INPUT, "sphere: level 0..7 and radius > 0 required");
  int nv_max = 10 * (1 << (2 * level)) + 2, nt_max = 20 * (1 << (2 * level));
  FF_CALLOC(ctx, x, 3 * (size_t)nv_max);
  FF_CALLOC(ctx, tri, 3 * (size_t)nt_max);
  FF_CALLOC(ctx, tri2, 3 * (size_t)nt_max);
  const double p = (1.0 + sqrt(5.0)) / 2.0;
  const double v0[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                            {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const int t0[60] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                      3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  int nv = 12, nt = 20;
  for (int v = 0; v < 12; v++) {
    double n = sqrt(v0[v][0] * v0[v][0] + v0[v][1] * v0[v][1] + v0[v][2] * v0[v][2]);
    for (int i = 0; i < 3; i++) x[3 * v + i] = v0[v][i] / n;
  }
  memcpy(tri, t0, sizeof(t0));
  for (int l = 0; l < level; l++) {
    /* midpoint of edge (a, b), a < b, found through a per-vertex list of (b, mid) pairs */
    free(emid);
    emid = NULL;
    FF_CALLOC(ctx, emid, 2 * 6 * (size_t)nv);
    for (int i = 0; i < 12 * nv; i++) emid[i] = -1;
    int nt2 = 0;
    for (int t = 0; t < nt; t++) {
      int m[3];
      for (int k = 0; k < 3; k++) {
        int a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
        if (a > b) { int q = a; a = b; b = q; }
        int *lst = emid + 12 * a, found = -1;
        for (int j = 0; j < 6; j++) {
          if (lst[2 * j] == b) { found = lst[2 * j + 1]; break; }
          if (lst[2 * j] < 0) {
            for (int i = 0; i < 3; i++) x[3 * nv + i] = 0.5 * (x[3 * a + i] + x[3 * b + i]);
            double n = sqrt(x[3 * nv] * x[3 * nv] + x[3 * nv + 1] * x[3 * nv + 1] + x[3 * nv + 2] * x[3 * nv + 2]);
            for (int i = 0; i < 3; i++) x[3 * nv + i] /= n;
            lst[2 * j] = b;
            lst[2 * j + 1] = found = nv++;
            break;
          }
        }
        m[k] = found;
      }
      const int *v = tri + 3 * t;
      int q[12] = {v[0], m[0], m[2], m[0], v[1], m[1], m[2], m[1], v[2], m[0], m[1], m[2]};
      memcpy(tri2 + 3 * nt2, q, sizeof(q));
      nt2 += 4;
    }
    int *sw = tri; tri = tri2; tri2 = sw;
    nt = nt2;
  }
  for (int v = 0; v < nv; v++)
    for (int i = 0; i < 3; i++) x[3 * v + i] = c[i] + r * x[3 * v + i];
  FF_TRY(ff_surface_set(s, "sphere", nv, x, nt, tri, ctx));
  if (ff_surface_volume(s) < 0.0) ff_surface_flip(s);
cleanup:
  free(x);
  free(tri);
  free(tri2);
  free(emid);
  return err;
}
