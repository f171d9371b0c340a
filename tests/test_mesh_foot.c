/* The default foot as the foot pipeline meshes it (meshes/foot.yaml: its 17 bones, 22
 * articulations and fat_pad covers, test_mesh_foot_input.h) at the default h: 20 000 - 100 000
 * hex8; each of the 17 bones in one piece with its smoothed volume within 3 % of its surface's;
 * each of the 22 cartilage layers in one piece; one body; no inverted element; a fat pad.
 * Skipped (77) while meshes/ has no model file. FF_VERBOSE=1 prints the figures of
 * docs/mesher.md, FF_H=<mm> meshes at another h (for the resolution sweep there).
 * ctest-label: verification */
#include "footfe/mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "test_mesh_foot_input.h"

#define FAIL(...) do { fprintf(stderr, "test_mesh_foot: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[1200];
  struct stat st;
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", src);
  if (stat(path, &st) != 0) {
    printf("test_mesh_foot: skipped: no %s (run tools/footgen)\n", path);
    return 77;
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  tmf_setup S;
  if (tmf_load(path, 0.0, 0.0, &S, &ctx)) FAIL("%s", ctx.err_msg);
  const char *const *B = S.names;
  if (S.in.nbone != 17 || S.in.nart != 22) FAIL("%d bones, %d articulations", S.in.nbone, S.in.nart);
  ff_mesh_opts o = S.o;
  if (getenv("FF_H")) o.h = atof(getenv("FF_H"));
  ff_hexmesh m;
  if (ff_hexmesh_build(&S.in, &o, &m, &ctx)) FAIL("%s", ctx.err_msg);
  const ff_hexmesh_stats *q = &m.stats;
  if (!getenv("FF_H") && (m.nhex < 20000 || m.nhex > 100000)) FAIL("%d hex8 at the default h = %g mm", m.nhex, o.h);
  if (q->nsj_negative || q->min_scaled_jacobian <= 0.0) FAIL("inverted elements (min SJ %g)", q->min_scaled_jacobian);
  for (int b = 0; b < 17; b++) {
    if (q->bone_components[b] != 1) FAIL("%s in %d pieces", B[b], q->bone_components[b]);
    double rel = q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0;
    if (!getenv("FF_H") && fabs(rel) > 0.03) FAIL("%s: meshed volume off by %.1f %%", B[b], 100.0 * rel);
  }
  for (int a = 0; a < S.in.nart; a++)
    if (q->art_components[a] != 1 || q->nhex_art[a] <= 0)
      FAIL("cartilage %s - %s: %d elements in %d pieces", B[S.in.art[2 * a]], B[S.in.art[2 * a + 1]], q->nhex_art[a],
           q->art_components[a]);
  if (q->nbody_components != 1) FAIL("%d bodies", q->nbody_components);
  if (q->nhex_tissue[FF_TISSUE_FAT_PAD] <= 0) FAIL("no fat pad");
  if (getenv("FF_VERBOSE")) {
    double worst = 0.0;
    for (int b = 0; b < 17; b++) {
      double rel = q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0;
      if (fabs(rel) > fabs(worst)) worst = rel;
    }
    printf("h = %g mm: %d nodes, %d hex8 (bone %d, cartilage %d, fat pad %d); min scaled Jacobian %.3f (bone %.3f, "
           "cartilage %.3f, fat pad %.3f); worst bone volume %+.1f %%; %.2f s, peak RSS %.0f MB\n",
           o.h, m.nnode, m.nhex, q->nhex_tissue[0], q->nhex_tissue[1], q->nhex_tissue[2], q->min_scaled_jacobian,
           q->min_scaled_jacobian_tissue[0], q->min_scaled_jacobian_tissue[1], q->min_scaled_jacobian_tissue[2],
           100.0 * worst, q->time_total, q->peak_rss / 1048576.0);
    printf("stages: voxelise %.2f s, cartilage %.2f s, fat pad %.2f s, extract %.2f s, smooth+project %.2f s\n",
           q->time_voxelise, q->time_cartilage, q->time_fatpad, q->time_extract, q->time_smooth);
    printf("scaled Jacobian histogram (0.0-0.1 ... 0.9-1.0):");
    for (int i = 0; i < 10; i++) printf(" %d", q->sj_hist[i]);
    printf("\nsmoothing: %d moves, %d undone; projection: %d moved (%d part way), %d left; skin: %d moved (%d part "
           "way), %d left, largest offset %.2f mm\n", q->smooth_moved, q->smooth_rejected, q->project_moved,
           q->project_partial, q->project_rejected, q->skin_moved, q->skin_partial, q->skin_rejected, q->skin_max_off);
    printf("| bone | hex8 | surface volume (mm³) | voxel volume | smoothed volume |\n|---|---:|---:|---:|---:|\n");
    for (int b = 0; b < 17; b++)
      printf("| %s | %d | %.0f | %+.1f %% | %+.1f %% |\n", B[b], q->nhex_bone[b], q->bone_volume_surface[b],
             100.0 * (q->nhex_bone[b] * o.h * o.h * o.h / q->bone_volume_surface[b] - 1.0),
             100.0 * (q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0));
    printf("| articulation | cartilage hex8 | narrowest gap (voxels) |\n|---|---:|---:|\n");
    for (int a = 0; a < S.in.nart; a++)
      printf("| %s - %s | %d | %d |\n", B[S.in.art[2 * a]], B[S.in.art[2 * a + 1]], q->nhex_art[a], q->art_gap_vox[a]);
  }
  ff_hexmesh_free(&m);
  tmf_unload(&S);
  return 0;
}
