/* Synthetic plantar contact states for the post-processing tests: rectangular patches of quad
 * faces (each patch with its own nodes, so a field may jump between patches), optionally with
 * the interior nodes jiggled, a nodal pressure from a function, tributary areas from
 * ff_plantar_tributary_area (the faces' integrals of the shape functions) and forces p_i A_i.
 * Also reading a PNG back with libpng. Header-only, test use only. */
#ifndef FF_TEST_PLANTAR_H
#define FF_TEST_PLANTAR_H

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/plantar.h"

/* The regions of meshes/foot.yaml plantar_regions, in its order. */
static const char *const tp_region_names[12] = {
    "heel", "midfoot", "metatarsal_head_1", "metatarsal_head_2", "metatarsal_head_3", "metatarsal_head_4",
    "metatarsal_head_5", "toe_1", "toe_2", "toe_3", "toe_4", "toe_5"};
enum { TP_HEEL = 0, TP_MIDFOOT = 1, TP_MTH1 = 2, TP_TOE1 = 7, TP_NREGION = 12 };

typedef struct tp_contact {
  int nnode, nface, cap_node, cap_face;
  double *xy, *p, *force, *area, *traction;
  int *region, *face;
} tp_contact;

typedef double (*tp_field)(double x, double y, const void *data);

/* A deterministic uniform [0,1) generator (xorshift64*) so failures reproduce. */
static inline double tp_rand(unsigned long long *s) {
  *s ^= *s >> 12, *s ^= *s << 25, *s ^= *s >> 27;
  return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static inline void tp_free(tp_contact *t) {
  free(t->xy), free(t->p), free(t->force), free(t->area), free(t->traction), free(t->region), free(t->face);
  memset(t, 0, sizeof(*t));
}

static inline void tp_reserve(tp_contact *t, int nn, int nf) {
  if (t->nnode + nn > t->cap_node) {
    t->cap_node = 2 * (t->nnode + nn);
    t->xy = realloc(t->xy, 2 * sizeof(double) * t->cap_node);
    t->p = realloc(t->p, sizeof(double) * t->cap_node);
    t->region = realloc(t->region, sizeof(int) * t->cap_node);
  }
  if (t->nface + nf > t->cap_face) {
    t->cap_face = 2 * (t->nface + nf);
    t->face = realloc(t->face, 4 * sizeof(int) * t->cap_face);
  }
  if (!t->xy || !t->p || !t->region || !t->face) {
    fprintf(stderr, "ff_test_plantar.h: out of memory\n");
    exit(3);
  }
}

/* A patch [x0,x1] x [y0,y1] of ex x ey quads, pressure field(x, y) at the nodes (or the constant
 * p when field is NULL), region label lab; interior nodes moved by up to jiggle * h (uniform
 * random in each direction) when jiggle > 0. Corners counter-clockwise seen from above. */
static inline void tp_patch(tp_contact *t, double x0, double x1, double y0, double y1, int ex, int ey, tp_field field,
                            const void *data, double p, int lab, double jiggle, unsigned long long *rng) {
  tp_reserve(t, (ex + 1) * (ey + 1), ex * ey);
  int base = t->nnode;
  double hx = (x1 - x0) / ex, hy = (y1 - y0) / ey;
  for (int j = 0; j <= ey; j++)
    for (int i = 0; i <= ex; i++) {
      double x = x0 + i * hx, y = y0 + j * hy;
      if (jiggle > 0 && i > 0 && i < ex && j > 0 && j < ey) {
        x += jiggle * hx * (2 * tp_rand(rng) - 1);
        y += jiggle * hy * (2 * tp_rand(rng) - 1);
      }
      int n = t->nnode++;
      t->xy[2 * n] = x, t->xy[2 * n + 1] = y;
      t->p[n] = field ? field(x, y, data) : p;
      t->region[n] = lab;
    }
  for (int j = 0; j < ey; j++)
    for (int i = 0; i < ex; i++) {
      int *f = t->face + 4 * t->nface++, a = base + j * (ex + 1) + i;
      f[0] = a, f[1] = a + 1, f[2] = a + ex + 2, f[3] = a + ex + 1;
    }
}

/* The input struct over t; forces from the pressures and the tributary areas. */
static inline ff_plantar_contact tp_finish(tp_contact *t) {
  ff_plantar_contact c = {0};
  t->area = realloc(t->area, sizeof(double) * t->nnode);
  t->force = realloc(t->force, sizeof(double) * t->nnode);
  c.nnode = t->nnode, c.xy = t->xy, c.nface = t->nface, c.face = t->face;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (!t->area || !t->force || ff_plantar_tributary_area(&c, t->area, &ctx)) {
    fprintf(stderr, "ff_test_plantar.h: tributary areas: %s\n", ctx.err_msg);
    exit(3);
  }
  for (int i = 0; i < t->nnode; i++) t->force[i] = t->p[i] * t->area[i];
  c.force = t->force, c.area = t->area, c.traction = t->traction, c.region = t->region;
  c.nregion = TP_NREGION, c.region_names = tp_region_names;
  return c;
}

/* The PNG at path as 8-bit RGB (caller frees *rgb); 0 on success. */
static inline int tp_png_read(const char *path, int *w, int *h, unsigned char **rgb) {
  png_image im;
  memset(&im, 0, sizeof(im));
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path)) return -1;
  im.format = PNG_FORMAT_RGB;
  *rgb = malloc(PNG_IMAGE_SIZE(im));
  if (!*rgb || !png_image_finish_read(&im, NULL, *rgb, 0, NULL)) {
    free(*rgb);
    *rgb = NULL;
    png_image_free(&im);
    return -1;
  }
  *w = (int)im.width, *h = (int)im.height;
  return 0;
}

/* Pixel (x, y) of an RGB buffer of width w. */
static inline const unsigned char *tp_px(const unsigned char *rgb, int w, int x, int y) { return rgb + 3 * ((long)y * w + x); }

#endif
