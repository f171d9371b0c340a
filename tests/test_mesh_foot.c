/* The default foot (meshes/<bone>.obj from tools/footgen) at the default h: 20 000 - 80 000
 * hex8; each of the 17 bones in one piece with its smoothed volume within 3 % of its surface's;
 * each of the 22 cartilage layers in one piece; one body; no inverted element; a fat pad.
 * Skipped (77) while meshes/ has no bones. FF_VERBOSE=1 prints the figures of docs/mesher.md.
 * ctest-label: verification */
#include "footfe/mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define FAIL(...) do { fprintf(stderr, "test_mesh_foot: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

static const char *B[17] = {"calcaneus", "talus", "navicular", "cuboid", "cuneiform_medial", "cuneiform_intermediate",
                            "cuneiform_lateral", "metatarsal_1", "metatarsal_2", "metatarsal_3", "metatarsal_4",
                            "metatarsal_5", "toe_1", "toe_2", "toe_3", "toe_4", "toe_5"};
/* talocalcaneal, talonavicular, calcaneocuboid, naviculocuneiform (3), intercuneiform (2),
 * lateral cuneiform - cuboid, cuneometatarsal (3), cubometatarsal (2), intermetatarsal (3),
 * metatarsophalangeal (5): the list of meshes/foot.yaml */
#define NART 22
static const int A[NART][2] = {{1, 0},  {1, 2},   {0, 3},  {2, 4},   {2, 5},   {2, 6},   {4, 5},   {5, 6},
                               {6, 3},  {4, 7},   {5, 8},  {6, 9},   {3, 10},  {3, 11},  {8, 9},   {9, 10},
                               {10, 11}, {7, 12}, {8, 13}, {9, 14},  {10, 15}, {11, 16}};

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[1200];
  struct stat st;
  snprintf(path, sizeof(path), "%s/meshes/%s.obj", src, B[0]);
  if (stat(path, &st) != 0) {
    printf("test_mesh_foot: skipped: no %s (run tools/footgen)\n", path);
    return 77;
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_surface s[17];
  for (int b = 0; b < 17; b++) {
    snprintf(path, sizeof(path), "%s/meshes/%s.obj", src, B[b]);
    if (ff_surface_import(path, 1.0, NULL, &s[b], &ctx)) FAIL("%s", ctx.err_msg);
  }
  if (ff_surfaces_validate(17, s, &ctx)) FAIL("%s", ctx.err_msg);
  int art[2 * NART];
  for (int a = 0; a < NART; a++) art[2 * a] = A[a][0], art[2 * a + 1] = A[a][1];
  const ff_fatpad_part fp[6] = {{0, 0.0, 1.0, FF_FATPAD_FILL, 0, 0},  {10, 0.0, 1.0, FF_FATPAD_FILL, 0, 0},
                                {11, 0.0, 1.0, FF_FATPAD_FILL, 0, 0}, {7, 0.75, 1.0, FF_FATPAD_FILL, 0, 0},
                                {8, 0.75, 1.0, FF_FATPAD_FILL, 0, 0}, {9, 0.75, 1.0, FF_FATPAD_FILL, 0, 0}};
  ff_mesh_input in = {.nbone = 17, .bone = s, .bone_name = B, .nart = NART, .art = art, .nfat = 6, .fat = fp};
  ff_mesh_opts o;
  ff_mesh_opts_default(&o);
  ff_hexmesh m;
  if (ff_hexmesh_build(&in, &o, &m, &ctx)) FAIL("%s", ctx.err_msg);
  const ff_hexmesh_stats *q = &m.stats;
  if (m.nhex < 20000 || m.nhex > 80000) FAIL("%d hex8 at the default h = %g mm", m.nhex, o.h);
  if (q->nsj_negative || q->min_scaled_jacobian <= 0.0) FAIL("inverted elements (min SJ %g)", q->min_scaled_jacobian);
  for (int b = 0; b < 17; b++) {
    if (q->bone_components[b] != 1) FAIL("%s in %d pieces", B[b], q->bone_components[b]);
    double rel = q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0;
    if (fabs(rel) > 0.03) FAIL("%s: meshed volume off by %.1f %%", B[b], 100.0 * rel);
  }
  for (int a = 0; a < NART; a++)
    if (q->art_components[a] != 1 || q->nhex_art[a] <= 0)
      FAIL("cartilage %s - %s: %d elements in %d pieces", B[A[a][0]], B[A[a][1]], q->nhex_art[a], q->art_components[a]);
  if (q->nbody_components != 1) FAIL("%d bodies", q->nbody_components);
  if (q->nhex_tissue[FF_TISSUE_FAT_PAD] <= 0) FAIL("no fat pad");
  if (getenv("FF_VERBOSE")) {
    printf("h = %g mm: %d nodes, %d hex8 (bone %d, cartilage %d, fat pad %d); min scaled Jacobian %.3f (bone %.3f, "
           "cartilage %.3f, fat pad %.3f); %.2f s, peak RSS %.0f MB\n",
           o.h, m.nnode, m.nhex, q->nhex_tissue[0], q->nhex_tissue[1], q->nhex_tissue[2], q->min_scaled_jacobian,
           q->min_scaled_jacobian_tissue[0], q->min_scaled_jacobian_tissue[1], q->min_scaled_jacobian_tissue[2],
           q->time_total, q->peak_rss / 1048576.0);
    printf("stages: voxelise %.2f s, cartilage %.2f s, fat pad %.2f s, extract %.2f s, smooth+project %.2f s\n",
           q->time_voxelise, q->time_cartilage, q->time_fatpad, q->time_extract, q->time_smooth);
    printf("scaled Jacobian histogram (0.0-0.1 ... 0.9-1.0):");
    for (int i = 0; i < 10; i++) printf(" %d", q->sj_hist[i]);
    printf("\nsmoothing: %d moves, %d undone; projection: %d moved (%d part way), %d left\n", q->smooth_moved,
           q->smooth_rejected, q->project_moved, q->project_partial, q->project_rejected);
    printf("| bone | hex8 | surface volume (mm³) | voxel volume | smoothed volume |\n|---|---:|---:|---:|---:|\n");
    for (int b = 0; b < 17; b++)
      printf("| %s | %d | %.0f | %+.1f %% | %+.1f %% |\n", B[b], q->nhex_bone[b], q->bone_volume_surface[b],
             100.0 * (q->nhex_bone[b] * o.h * o.h * o.h / q->bone_volume_surface[b] - 1.0),
             100.0 * (q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0));
    printf("| articulation | cartilage hex8 | narrowest gap (voxels) |\n|---|---:|---:|\n");
    for (int a = 0; a < NART; a++) printf("| %s - %s | %d | %d |\n", B[A[a][0]], B[A[a][1]], q->nhex_art[a], q->art_gap_vox[a]);
  }
  ff_hexmesh_free(&m);
  for (int b = 0; b < 17; b++) ff_surface_free(&s[b]);
  return 0;
}
