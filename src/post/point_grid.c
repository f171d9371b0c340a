/* A uniform grid over a set of points for neighbour queries within a radius (the sites' robust
 * figure, the element matching of footfe compare): cells of a given size, items in CSR order. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "post/sites_private.h"

static size_t cell_index(const ff_post_grid *g, int i, int j, int k) {
  return ((size_t)k * g->n[1] + j) * g->n[0] + i;
}

void ff_post_grid_cell(const ff_post_grid *g, const double p[3], int ijk[3]) {
  for (int d = 0; d < 3; d++) {
    double t = floor((p[d] - g->lo[d]) / g->cell);
    ijk[d] = t < 0 ? 0 : t >= g->n[d] ? g->n[d] - 1 : (int)t;
  }
}

int ff_post_grid_build(const double *pts, const int *idx, int n, double cell, ff_post_grid *g, ff_ctx *ctx) {
  int err = FF_OK;
  int *cnt = NULL;
  double hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
  memset(g, 0, sizeof(*g));
  g->pts = pts;
  for (int d = 0; d < 3; d++) g->lo[d] = n ? DBL_MAX : 0, hi[d] = n ? -DBL_MAX : 0;
  for (int k = 0; k < n; k++)
    for (int d = 0; d < 3; d++) {
      double v = pts[3 * (size_t)idx[k] + d];
      g->lo[d] = fmin(g->lo[d], v), hi[d] = fmax(hi[d], v);
    }
  FF_CHECK(ctx, cell > 0 && isfinite(cell), FF_ERR_INTERNAL, "point grid: cell size %g", cell);
  /* At most 2^24 cells: a sparse cloud over a large box gets coarser cells. */
  double span = 1;
  for (int d = 0; d < 3; d++) span *= (hi[d] - g->lo[d]) / cell + 1;
  g->cell = span > (double)(1 << 24) ? cell * cbrt(span / (1 << 24)) * 1.01 : cell;
  size_t nc = 1;
  for (int d = 0; d < 3; d++) {
    g->n[d] = (int)floor((hi[d] - g->lo[d]) / g->cell) + 1;
    nc *= (size_t)g->n[d];
  }
  FF_CALLOC(ctx, g->start, nc + 1);
  FF_CALLOC(ctx, g->item, n);
  FF_CALLOC(ctx, cnt, nc);
  for (int k = 0; k < n; k++) {
    int c[3];
    ff_post_grid_cell(g, pts + 3 * (size_t)idx[k], c);
    cnt[cell_index(g, c[0], c[1], c[2])]++;
  }
  for (size_t c = 0; c < nc; c++) g->start[c + 1] = g->start[c] + cnt[c], cnt[c] = g->start[c];
  for (int k = 0; k < n; k++) {
    int c[3];
    ff_post_grid_cell(g, pts + 3 * (size_t)idx[k], c);
    g->item[cnt[cell_index(g, c[0], c[1], c[2])]++] = idx[k];
  }
cleanup:
  free(cnt);
  if (err) ff_post_grid_free(g);
  return err;
}

int ff_post_grid_near(const ff_post_grid *g, const double p[3], double r, int **buf, int *cap, ff_ctx *ctx) {
  int lo[3], hi[3], n = 0;
  double a[3], b[3];
  for (int d = 0; d < 3; d++) a[d] = p[d] - r, b[d] = p[d] + r;
  ff_post_grid_cell(g, a, lo);
  ff_post_grid_cell(g, b, hi);
  const double r2 = r * r;
  for (int k = lo[2]; k <= hi[2]; k++)
    for (int j = lo[1]; j <= hi[1]; j++)
      for (int i = lo[0]; i <= hi[0]; i++) {
        size_t c = cell_index(g, i, j, k);
        for (int t = g->start[c]; t < g->start[c + 1]; t++) {
          const double *q = g->pts + 3 * (size_t)g->item[t];
          double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
          if (d2 > r2) continue;
          if (n == *cap) {
            int nc = *cap ? 2 * *cap : 64;
            int *nb = realloc(*buf, sizeof(int) * (size_t)nc);
            if (!nb) return -ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (neighbours)");
            *buf = nb, *cap = nc;
          }
          (*buf)[n++] = g->item[t];
        }
      }
  return n;
}

void ff_post_grid_free(ff_post_grid *g) {
  free(g->start);
  free(g->item);
  memset(g, 0, sizeof(*g));
}
