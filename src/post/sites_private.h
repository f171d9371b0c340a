/* Helpers shared by the sites and compare files of src/post (not public). */
#ifndef FF_POST_SITES_PRIVATE_H
#define FF_POST_SITES_PRIVATE_H

#include <stddef.h>

#include "footfe/core.h"
#include "footfe/sites.h"

/* The whole file, NUL-terminated, into *text (free()); *len its size (may be NULL). A missing
 * file is FF_ERR_IO "path: cannot open (reason)", a NUL byte inside FF_ERR_INPUT. */
int ff_post_slurp(const char *path, char **text, size_t *len, ff_ctx *ctx);

/* The files a writer has committed, so that a failing writer can take them back (nothing
 * partial stays behind as if it had succeeded). */
typedef struct ff_post_written {
  int n, cap;
  char **path;
} ff_post_written;
int ff_post_written_add(ff_post_written *w, const char *path, ff_ctx *ctx);
/* Remove every file in the list (after an error). */
void ff_post_written_remove(ff_post_written *w);
void ff_post_written_free(ff_post_written *w);

/* Foot-frame coordinates of a result-frame point: R^T (x - t). */
void ff_post_to_foot(const ff_result_labels *L, const double x[3], double out[3]);

/* Short aspect names (the Table 4 codes) and long ones. */
extern const char *const ff_post_aspect_code[6];
const char *ff_post_aspect_name(int aspect);
const char *ff_post_third_name(int third);

/* The outward unit direction of an aspect in the foot frame of a bone (E = e1, e2, e3). */
void ff_post_aspect_dir(const double E[9], int aspect, double d[3]);

/* Bone surface of the hexes of `bone` (all bone hexes if bone < 0) restricted to keep[e] != 0
 * when keep is not NULL: quads (4 per face) and the hex of each, allocated. */
int ff_post_bone_faces(const ff_result_dir *r, int bone, const unsigned char *keep, int **quad, int **hex_of,
                       int *nquad, ff_ctx *ctx);

/* The nodes the quads use, in the foot frame: *xyz (3 * *n, allocated), quad renumbered to them
 * in place (the pictures fit their view to the nodes they are given). */
int ff_post_face_nodes(const ff_result_dir *r, int *quad, int nquad, double **xyz, int *n, ff_ctx *ctx);

/* A uniform grid of cells over points pts[3*idx[k]] (k < n) for neighbour queries. */
typedef struct ff_post_grid {
  const double *pts;
  double lo[3], cell;
  int n[3];
  int *start, *item;   /* CSR: the point indices of each cell */
} ff_post_grid;
int ff_post_grid_build(const double *pts, const int *idx, int n, double cell, ff_post_grid *g, ff_ctx *ctx);
void ff_post_grid_cell(const ff_post_grid *g, const double p[3], int ijk[3]);
/* The points within r of p into *buf (grown as needed, *cap its size): their count, or a
 * negative error code (out of memory). */
int ff_post_grid_near(const ff_post_grid *g, const double p[3], double r, int **buf, int *cap, ff_ctx *ctx);
void ff_post_grid_free(ff_post_grid *g);

#endif
