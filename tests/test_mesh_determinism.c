/* Determinism: meshing three bones (two articulations, a fat pad of two parts filled from the
 * ground, one with its own rounding radius, and a layer under the third bone) with 1 and with 2 OpenMP
 * threads (and with ctx->nthreads = 2), every loop forced parallel, gives identical arrays, bit
 * for bit.
 * ctest-label: unit */
#include "footfe/mesh.h"

#include <omp.h>
#include <stdio.h>
#include <string.h>

#define FAIL(...) do { fprintf(stderr, "test_mesh_determinism: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_surface b[3];
  const double c[3][3] = {{0, 0, 14}, {21.5, 1.0, 14.5}, {10, 20.3, 16}};
  const double r[3] = {10, 9.5, 8};
  for (int i = 0; i < 3; i++)
    if (ff_surface_make_sphere(&b[i], c[i], r[i], 4, &ctx)) FAIL("%s", ctx.err_msg);
  const int art[4] = {0, 1, 0, 2};
  const ff_fatpad_part fp[3] = {{0, 0.0, 1.0, FF_FATPAD_FILL, 0.0, 0.0}, {1, 0.6, 1.0, FF_FATPAD_FILL, 0.0, 6.0},
                                {2, 0.0, 1.0, FF_FATPAD_LAYER, 3.0, 0.0}};
  ff_mesh_input in = {.nbone = 3, .bone = b, .nart = 2, .art = art, .nfat = 3, .fat = fp};
  ff_mesh_opts o;
  ff_mesh_opts_default(&o);
  o.h = 1.7;
  o.parallel_min = 0; /* every loop parallel, however small */
  ff_hexmesh m[2];
  for (int t = 0; t < 2; t++) {
    omp_set_num_threads(t + 1);
    if (ff_hexmesh_build(&in, &o, &m[t], &ctx)) FAIL("threads %d: %s", t + 1, ctx.err_msg);
  }
  /* ctx->nthreads overrides the OpenMP default */
  {
    omp_set_num_threads(1);
    ctx.nthreads = 2;
    ff_hexmesh m2;
    if (ff_hexmesh_build(&in, &o, &m2, &ctx)) FAIL("ctx.nthreads 2: %s", ctx.err_msg);
    if (m2.nhex != m[0].nhex || memcmp(m2.x, m[0].x, 3 * (size_t)m2.nnode * sizeof(double)))
      FAIL("ctx.nthreads = 2 differs from 1 thread");
    ff_hexmesh_free(&m2);
  }
  if (m[0].nnode != m[1].nnode || m[0].nhex != m[1].nhex) FAIL("sizes differ");
  size_t nn = (size_t)m[0].nnode, ne = (size_t)m[0].nhex;
  if (memcmp(m[0].x, m[1].x, 3 * nn * sizeof(double)) || memcmp(m[0].x0, m[1].x0, 3 * nn * sizeof(double)))
    FAIL("coordinates differ");
  if (memcmp(m[0].hex, m[1].hex, 8 * ne * sizeof(int)) || memcmp(m[0].tissue, m[1].tissue, ne * sizeof(int)) ||
      memcmp(m[0].owner, m[1].owner, ne * sizeof(int)))
    FAIL("elements differ");
  if (memcmp(m[0].node_flags, m[1].node_flags, nn * sizeof(unsigned)) ||
      memcmp(m[0].node_bone, m[1].node_bone, nn * sizeof(int)))
    FAIL("node flags differ");
  if (m[0].stats.nhex_art[0] <= 0 || m[0].stats.nhex_art[1] <= 0) FAIL("an articulation has no cartilage");
  if (m[0].stats.nhex_tissue[FF_TISSUE_FAT_PAD] <= 0 || m[0].stats.skin_moved <= 0) FAIL("no fat pad, or no skin node moved");
  for (int t = 0; t < 2; t++) ff_hexmesh_free(&m[t]);
  for (int i = 0; i < 3; i++) ff_surface_free(&b[i]);
  return 0;
}
