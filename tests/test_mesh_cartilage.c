/* Cartilage and fat pad on two spheres (radius 10 mm, 2 mm apart, 5 mm above the ground) at
 * h = 1.5, 2 (default) and 2.5 mm: the articulation gives one connected cartilage layer that
 * shares a face with each bone; no two bones share a face or even a node; every bone is one piece and the whole is one
 * body; the fat pad reaches the ground plane, its ground nodes stay exactly on z = 0 after
 * smoothing, it is bonded to the bone by faces and fills the columns of its flat sole from the
 * ground up to the bone; no element is inverted; an x range bounds the pad's footprint (the pad
 * ends fatpad_margin beyond it); a LAYER part with no thickness is FF_ERR_INPUT. Also: an
 * articulation between far-apart bones, and one listed twice, are FF_ERR_INPUT naming them.
 * ctest-label: verification */
#include "footfe/mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FAIL(...) do { fprintf(stderr, "test_mesh_cartilage: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

static int elem_at(const ff_hexmesh *m, const int *vox, int i, int j, int k) {
  if (i < 0 || j < 0 || k < 0 || i >= m->dims[0] || j >= m->dims[1] || k >= m->dims[2]) return -1;
  return vox[((size_t)k * m->dims[1] + j) * m->dims[0] + i];
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_surface b[2];
  const double c1[3] = {0, 0, 15}, c2[3] = {22, 0, 15};
  if (ff_surface_make_sphere(&b[0], c1, 10, 4, &ctx) || ff_surface_make_sphere(&b[1], c2, 10, 4, &ctx))
    FAIL("%s", ctx.err_msg);
  const int art[2] = {0, 1};
  /* all of bone 0, x >= 28 of bone 1; both filled from the ground, rounded with their own pad
   * thickness (the spheres' lowest points are 5 mm up) */
  const ff_fatpad_part fp[2] = {{0, 0.0, 1.0, FF_FATPAD_FILL, 0.0, 0.0}, {1, 0.8, 1.0, FF_FATPAD_FILL, 0.0, 0.0}};
  const char *names[2] = {"talus", "navicular"};
  ff_mesh_input in = {.nbone = 2, .bone = b, .bone_name = names, .nart = 1, .art = art, .nfat = 2, .fat = fp};
  ff_mesh_opts o;
  ff_hexmesh m;
  /* the joint space (2 mm) against h = 1.5, 2 (default) and 2.5 mm */
  const double hs[3] = {1.5, FF_MESH_DEFAULT_H, 2.5};
  for (int ih = 0; ih < 3; ih++) {
    ff_mesh_opts_default(&o);
    o.h = hs[ih];
    if (ff_hexmesh_build(&in, &o, &m, &ctx)) FAIL("build at h = %g: %s", o.h, ctx.err_msg);
    const ff_hexmesh_stats *s = &m.stats;
    if (s->nhex_art[0] <= 0 || s->art_components[0] != 1)
      FAIL("cartilage: %d elements in %d components", s->nhex_art[0], s->art_components[0]);
    if (s->bone_components[0] != 1 || s->bone_components[1] != 1 || s->nbody_components != 1)
      FAIL("components: bones %d %d, body %d", s->bone_components[0], s->bone_components[1], s->nbody_components);
    if (s->nsj_negative || s->min_scaled_jacobian <= 0.0) FAIL("inverted elements (min SJ %g)", s->min_scaled_jacobian);
    if (s->nhex_tissue[FF_TISSUE_FAT_PAD] <= 0) FAIL("no fat pad");

    size_t nvox = (size_t)m.dims[0] * m.dims[1] * m.dims[2];
    int *vox = malloc(nvox * sizeof(int)), *nbone = malloc((size_t)m.nnode * sizeof(int));
    for (size_t v = 0; v < nvox; v++) vox[v] = -1;
    for (int e = 0; e < m.nhex; e++) vox[((size_t)m.ijk[3 * e + 2] * m.dims[1] + m.ijk[3 * e + 1]) * m.dims[0] + m.ijk[3 * e]] = e;
    /* no node shared by two bones; node_bone agrees */
    for (int n = 0; n < m.nnode; n++) nbone[n] = -1;
    for (int e = 0; e < m.nhex; e++) {
      if (m.tissue[e] != FF_TISSUE_BONE) continue;
      for (int c = 0; c < 8; c++) {
        int n = m.hex[8 * e + c];
        if (nbone[n] >= 0 && nbone[n] != m.owner[e]) FAIL("node %d is shared by bones %d and %d", n, nbone[n], m.owner[e]);
        nbone[n] = m.owner[e];
      }
    }
    for (int n = 0; n < m.nnode; n++)
      if (nbone[n] != m.node_bone[n]) FAIL("node_bone[%d] = %d, expected %d", n, m.node_bone[n], nbone[n]);
    /* faces: cartilage against both bones, fat pad against bone, never bone against bone */
    int cart_touch[2] = {0, 0}, fat_bone = 0;
    for (int e = 0; e < m.nhex; e++) {
      const int f6[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
      for (int f = 0; f < 6; f++) {
        int w = elem_at(&m, vox, m.ijk[3 * e] + f6[f][0], m.ijk[3 * e + 1] + f6[f][1], m.ijk[3 * e + 2] + f6[f][2]);
        if (w < 0) continue;
        if (m.tissue[e] == FF_TISSUE_BONE && m.tissue[w] == FF_TISSUE_BONE && m.owner[e] != m.owner[w])
          FAIL("bones %d and %d share a face", m.owner[e], m.owner[w]);
        if (m.tissue[e] == FF_TISSUE_CARTILAGE && m.tissue[w] == FF_TISSUE_BONE) cart_touch[m.owner[w]] = 1;
        if (m.tissue[e] == FF_TISSUE_FAT_PAD && m.tissue[w] == FF_TISSUE_BONE) fat_bone = 1;
      }
    }
    /* the layer lies in the joint space: near the segment between the spheres' closest points
     * (x = 10 .. 12 on the axis y = 0, z = 15), not wrapped around either bone */
    for (int e = 0; e < m.nhex; e++) {
      if (m.tissue[e] != FF_TISSUE_CARTILAGE) continue;
      double c[3];
      for (int d = 0; d < 3; d++) c[d] = m.origin[d] + (m.ijk[3 * e + d] + 0.5) * m.h;
      if (c[0] < 10.0 - 2.0 * o.h || c[0] > 12.0 + 2.0 * o.h || fabs(c[1]) > 7.0 || fabs(c[2] - 15.0) > 7.0)
        FAIL("cartilage element at (%g, %g, %g), outside the joint space", c[0], c[1], c[2]);
    }
    if (!cart_touch[0] || !cart_touch[1]) FAIL("cartilage does not share a face with both bones (%d %d)", cart_touch[0], cart_touch[1]);
    if (!fat_bone) FAIL("fat pad not bonded to a bone");
    /* ground */
    int nground = 0;
    double zmin = 1e30;
    for (int n = 0; n < m.nnode; n++) {
      if (m.x[3 * n + 2] < zmin) zmin = m.x[3 * n + 2];
      if (m.node_flags[n] & FF_NODE_GROUND) {
        nground++;
        if (m.x[3 * n + 2] != 0.0) FAIL("ground node %d moved to z = %g", n, m.x[3 * n + 2]);
      }
    }
    if (nground == 0 || zmin != 0.0) FAIL("%d ground nodes, lowest z %g", nground, zmin);
    /* the pad stays within its footprint dilated by fatpad_margin: none under 10 + 4 + h < x < 28 - 4 - h */
    int nfat_far = 0;
    for (int e = 0; e < m.nhex; e++) {
      if (m.tissue[e] != FF_TISSUE_FAT_PAD) continue;
      if (m.owner[e] != -1) FAIL("fat-pad owner %d", m.owner[e]);
      double xc = m.origin[0] + (m.ijk[3 * e] + 0.5) * m.h;
      if (xc > 10.0 + o.fatpad_margin + o.h && xc < 28.0 - o.fatpad_margin - o.h)
        FAIL("fat-pad element at x = %g, outside the footprint", xc);
      nfat_far += xc > 28.0;
    }
    if (nfat_far == 0) FAIL("no fat pad under the anterior part of bone 1");
    /* under bone 0 (wholly a fat-pad part) the pad fills each column of the flat sole (the
     * footprint of radius 10 shrunk by R - m = 1 mm, less a voxel) from the ground up to the bone */
    for (int j = 0; j < m.dims[1]; j++)
      for (int i = 0; i < m.dims[0]; i++) {
        double xc = m.origin[0] + (i + 0.5) * m.h, yc = m.origin[1] + (j + 0.5) * m.h;
        if (hypot(xc, yc) > 9.0 - m.h) continue;
        int klow = -1, kfat = -1;
        for (int k = 0; k < m.dims[2]; k++) {
          int e = elem_at(&m, vox, i, j, k);
          if (e < 0) continue;
          if (m.tissue[e] == FF_TISSUE_FAT_PAD) kfat = k;
          else if (klow < 0) klow = k;
        }
        if (klow < 0) continue;
        int e = elem_at(&m, vox, i, j, klow);
        int kground = (int)lround(-m.origin[2] / m.h), full = 1;
        for (int k = kground; k < klow; k++) {
          int w = elem_at(&m, vox, i, j, k);
          full &= w >= 0 && m.tissue[w] == FF_TISSUE_FAT_PAD;
        }
        if (m.tissue[e] == FF_TISSUE_BONE && m.owner[e] == 0 && (!full || kfat != klow - 1))
          FAIL("column (%d, %d): the pad does not fill it from the ground up to bone 0 at %d", i, j, klow);
      }
    /* nearest bone-surface node of bone 1 to a point on its far side lies on bone 1's surface */
    {
      const double p[3] = {32.5, 0.0, 15.0};
      double d;
      int n = ff_hexmesh_nearest_node(&m, 1, FF_NODE_BONE_SURFACE, p, &d);
      if (n < 0 || m.node_bone[n] != 1 || !(m.node_flags[n] & FF_NODE_BONE_SURFACE) || d > 0.5 * o.h + 0.5)
        FAIL("nearest node %d at distance %g", n, d);
      if (ff_hexmesh_nearest_node(&m, 1, FF_NODE_GROUND, p, NULL) != -1) FAIL("a bone node flagged as ground");
    }
    /* the text report names the bones and says the body is one piece */
    char rep[4096];
    int len = ff_hexmesh_summary(&m, names, rep, sizeof(rep));
    if (len <= 0 || len >= (int)sizeof(rep) || !strstr(rep, "navicular") || !strstr(rep, "1 connected body") ||
        strstr(rep, "NOT ONE PIECE") || !strstr(rep, "min scaled Jacobian"))
      FAIL("summary: %s", rep);
    free(vox);
    free(nbone);
    ff_hexmesh_free(&m);
  }
  /* an x range bounds the pad's footprint: the pad ends fatpad_margin beyond it (and a voxel) */
  o.fatpad_xrange[0] = -5.0;
  o.fatpad_xrange[1] = 5.0;
  if (ff_hexmesh_build(&in, &o, &m, &ctx)) FAIL("build with x range: %s", ctx.err_msg);
  for (int e = 0; e < m.nhex; e++) {
    double xc = m.origin[0] + (m.ijk[3 * e] + 0.5) * m.h, lim = 5.0 + o.fatpad_margin + m.h;
    if (m.tissue[e] == FF_TISSUE_FAT_PAD && (xc < -lim || xc > lim)) FAIL("fat pad at x = %g outside [-%g, %g]", xc, lim, lim);
  }
  if (m.stats.nhex_tissue[FF_TISSUE_FAT_PAD] <= 0) FAIL("x range left no fat pad");
  ff_hexmesh_free(&m);
  o.fatpad_xrange[0] = -HUGE_VAL;
  o.fatpad_xrange[1] = HUGE_VAL;

  /* a layer needs a thickness */
  {
    const ff_fatpad_part bad[1] = {{1, 0.0, 1.0, FF_FATPAD_LAYER, 0.0, 0.0}};
    ff_mesh_input in1 = in;
    in1.nfat = 1, in1.fat = bad;
    ff_error_clear(&ctx);
    int rc1 = ff_hexmesh_build(&in1, &o, &m, &ctx);
    if (rc1 != FF_ERR_INPUT || !strstr(ctx.err_msg, "fat-pad part 0 (navicular)") || !strstr(ctx.err_msg, "thickness"))
      FAIL("layer without thickness: rc %d, %s", rc1, ctx.err_msg);
  }
  /* far apart: an error naming the articulation */
  ff_surface_free(&b[1]);
  const double c3[3] = {40, 0, 15};
  ff_surface_make_sphere(&b[1], c3, 10, 3, &ctx);
  in.nfat = 0;
  ff_error_clear(&ctx);
  int rc = ff_hexmesh_build(&in, &o, &m, &ctx);
  /* the articulation counted from 1, by its bones, with the surfaces' true distance */
  if (rc != FF_ERR_INPUT || !strstr(ctx.err_msg, "articulation 1 [talus, navicular]") ||
      !strstr(ctx.err_msg, "mm apart at their closest"))
    FAIL("far-apart articulation: rc %d, %s", rc, ctx.err_msg);
  /* the same joint listed twice */
  const int twice[4] = {0, 1, 1, 0};
  in.art = twice;
  in.nart = 2;
  ff_error_clear(&ctx);
  rc = ff_hexmesh_build(&in, &o, &m, &ctx);
  if (rc != FF_ERR_INPUT || !strstr(ctx.err_msg, "repeats articulation 0")) FAIL("repeated articulation: rc %d, %s", rc, ctx.err_msg);
  ff_surface_free(&b[0]);
  ff_surface_free(&b[1]);
  return 0;
}
