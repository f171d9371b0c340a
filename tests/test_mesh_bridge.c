/* A bone given as several surfaces (ff_mesh_input.bone_pieces; a toe as its phalanges): two
 * 10 mm cubes 2.5 mm apart along x, one bone, meshed at h = 1 mm beside a second bone that
 * articulates with it.
 *  - as one bone of two pieces: one body of bone (face-connected), bridged by voxels that all
 *    lie in the space between the cubes (2.25 < x < 4.75 mm between the faces, within the faces'
 *    outline plus one voxel), at least one layer across the whole gap; the bridge's nodes are
 *    flagged FF_NODE_BRIDGE and stay where the grid put them (not projected onto the cubes); the
 *    cartilage of the articulation is unchanged by the bridge;
 *  - as a bone of one surface (bone_pieces NULL): two voxel fragments, the smaller dropped
 *    (the mesher's rule for a surface in several pieces), no bridge;
 *  - pieces farther apart than the cartilage's max_gap (12 mm): not bridged, a warning, the
 *    largest kept.
 * ctest-label: unit */
#include "footfe/mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fails = 0;
#define CHECK(cond, ...)                                  \
  do {                                                    \
    if (!(cond)) {                                        \
      fprintf(stderr, "test_mesh_bridge: " __VA_ARGS__); \
      fprintf(stderr, "\n");                              \
      fails++;                                            \
    }                                                     \
  } while (0)

/* Mesh the bone {cube a, cube b} (gap mm apart along x) and a third cube below it (an
 * articulation 2 mm under the first cube); pieces: 2 or NULL. */
static int mesh(double gap, const int *pieces, ff_hexmesh *m, ff_ctx *ctx) {
  ff_surface s[2], cube;
  const double lo0[3] = {-7.75, -5.25, 1.75}, hi0[3] = {2.25, 4.75, 11.75};
  const double lo1[3] = {2.25 + gap, -5.25, 1.75}, hi1[3] = {12.25 + gap, 4.75, 11.75};
  const double lo2[3] = {-7.75, -5.25, -10.25}, hi2[3] = {2.25, 4.75, -0.25};
  int err = ff_surface_make_box(&s[0], lo0, hi0, ctx) || ff_surface_make_box(&cube, lo1, hi1, ctx) ||
            ff_surface_append(&s[0], &cube, ctx) || ff_surface_make_box(&s[1], lo2, hi2, ctx);
  ff_surface_free(&cube);
  if (err) return 1;
  const int art[2] = {0, 1};
  const char *names[2] = {"toe", "base"};
  ff_mesh_input in = {.nbone = 2, .bone = s, .bone_name = names, .nart = 1, .art = art, .bone_pieces = pieces};
  ff_mesh_opts o;
  ff_mesh_opts_default(&o);
  o.h = 1.0;
  o.z_ground = -20;
  o.smooth_iters = 0; /* only the projection onto the surfaces moves nodes */
  err = ff_hexmesh_build(&in, &o, m, ctx);
  ff_surface_free(&s[0]);
  ff_surface_free(&s[1]);
  return err;
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_hexmesh m;
  const int two[2] = {2, 1};
  /* 1. one bone of two pieces */
  if (mesh(2.5, two, &m, &ctx)) {
    fprintf(stderr, "test_mesh_bridge: %s\n", ctx.err_msg);
    return 1;
  }
  const ff_hexmesh_stats *q = &m.stats;
  CHECK(q->bone_components[0] == 1 && q->bone_bridge[0] > 0, "two pieces: %d components, %d bridging voxels",
        q->bone_components[0], q->bone_bridge[0]);
  CHECK(q->nhex_art[0] > 0 && q->art_components[0] == 1, "the articulation: %d cartilage hex8 in %d pieces",
        q->nhex_art[0], q->art_components[0]);
  /* the bridge: bone voxels whose centre is in neither cube */
  int nbridge = 0, outside = 0, across[12][12] = {{0}};
  for (int e = 0; e < m.nhex; e++) {
    if (m.tissue[e] != FF_TISSUE_BONE || m.owner[e] != 0) continue;
    double c[3];
    for (int d = 0; d < 3; d++) c[d] = m.origin[d] + (m.ijk[3 * e + d] + 0.5) * m.h;
    const int in0 = c[0] < 2.25, in1 = c[0] > 4.75;
    if (in0 || in1) continue;
    nbridge++;
    if (!(fabs(c[1] + 0.25) < 6.0 && c[2] > 0.75 && c[2] < 12.75)) outside++;
    else if (fabs(c[1] + 0.25) < 5 && c[2] > 1.75 && c[2] < 11.75) across[(int)floor(c[1] + 5.25)][(int)floor(c[2] - 1.75)]++;
  }
  int holes = 0;
  for (int j = 1; j < 9; j++) /* the inner 8 x 8 columns of the face: each crossed by the bridge */
    for (int k = 1; k < 9; k++) holes += across[j][k] == 0;
  CHECK(nbridge == q->bone_bridge[0], "%d bone voxels between the cubes, %d counted as bridge", nbridge, q->bone_bridge[0]);
  CHECK(outside == 0, "%d bridging voxels outside the space between the cubes", outside);
  CHECK(holes == 0, "the bridge leaves %d of the face's inner 64 columns open", holes);
  /* bridge nodes flagged and not projected (with no smoothing, where the grid put them); the
   * other bone surface nodes projected */
  int nflag = 0, moved = 0, projected = 0;
  for (int n = 0; n < m.nnode; n++) {
    const double dx = fabs(m.x[3 * n] - m.x0[3 * n]) + fabs(m.x[3 * n + 1] - m.x0[3 * n + 1]) +
                      fabs(m.x[3 * n + 2] - m.x0[3 * n + 2]);
    if (m.node_flags[n] & FF_NODE_BRIDGE) nflag++, moved += dx > 0;
    else if (m.node_bone[n] == 0 && (m.node_flags[n] & FF_NODE_BONE_SURFACE)) projected += dx > 0;
  }
  CHECK(nflag > 0 && moved == 0 && projected > 0, "%d bridge nodes flagged, %d of them moved; %d other bone nodes projected",
        nflag, moved, projected);
  printf("two cubes 2.5 mm apart as one bone at h = 1: %d bridging hex8, %d bridge nodes, one body\n", nbridge, nflag);
  const int nart_two = q->nhex_art[0];
  ff_hexmesh_free(&m);

  /* 2. the same as a bone of one surface: the mesher keeps its largest piece */
  if (mesh(2.5, NULL, &m, &ctx)) {
    fprintf(stderr, "test_mesh_bridge: %s\n", ctx.err_msg);
    return 1;
  }
  CHECK(q->bone_fragments[0] == 2 && q->bone_bridge[0] == 0 && q->bone_components[0] == 1,
        "one surface in two pieces: %d fragments, %d bridging, %d components", q->bone_fragments[0], q->bone_bridge[0],
        q->bone_components[0]);
  CHECK(q->nhex_art[0] == nart_two, "the cartilage: %d hex8 with the bridge, %d without", nart_two, q->nhex_art[0]);
  ff_hexmesh_free(&m);

  /* 3. pieces 12 mm apart: beyond max_gap, not joined */
  if (mesh(12.0, two, &m, &ctx)) {
    fprintf(stderr, "test_mesh_bridge: %s\n", ctx.err_msg);
    return 1;
  }
  CHECK(q->bone_bridge[0] == 0 && q->bone_fragments[0] == 2 && q->bone_components[0] == 1,
        "pieces 12 mm apart: %d bridging, %d fragments, %d components", q->bone_bridge[0], q->bone_fragments[0],
        q->bone_components[0]);
  ff_hexmesh_free(&m);
  if (!fails) printf("test_mesh_bridge: ok\n");
  return fails ? 1 : 0;
}
