/* The 26 real bones of the OpenSim gait2392 right foot (../shared/anatomy, not in the repo):
 * every file imports; the checks report what is wrong without crashing (every rejection is
 * FF_ERR_INPUT naming the file); the bones that are closed with every edge used as often both
 * ways (at least 25; all 26 today) are meshed with their articulations and a fat pad, giving every bone in one
 * piece, every cartilage layer in one piece, one body, no inverted element. Skipped (77) when
 * the folder is absent. Frame of the files: +x anterior, +y up, +z lateral, mm; turned here
 * into footfe's (x anterior, y medial, z up).
 * ctest-label: verification */
#include "footfe/mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define FAIL(...) do { fprintf(stderr, "test_mesh_opensim: " __VA_ARGS__); fprintf(stderr, "\n"); return 1; } while (0)

static const char *B[26] = {
    "calcaneous_rv", "talus_rv", "navicular_rv", "cuboid_rv", "first_cuneiform_rv", "second_cuneiform_rv",
    "third_cuneiform_rv", "metatarsal1_rv", "metatarsal2_rv", "metatarsal3_rv", "metatarsal4_rv", "metatarsal5_rv",
    "prox_phalanx1_rvs", "prox_phalanx2_rvs", "prox_phalanx3_rvs", "prox_phalanx4_rvs", "prox_phalanx5_rvs",
    "mid_phalanx2_rvs", "mid_phalanx3_rvs", "mid_phalanx4_rvs", "mid_phalanx5_rvs", "distal_phalanx1_rvs",
    "distal_phalanx2_rvs", "distal_phalanx3_rvs", "distal_phalanx4_rvs", "distal_phalanx5_rvs"};
/* articulations by index into B */
static const int A[][2] = {{1, 0},   {1, 2},   {0, 3},   {2, 4},   {2, 5},   {2, 6},   {4, 5},   {5, 6},
                           {6, 3},   {4, 7},   {5, 8},   {6, 9},   {3, 10},  {3, 11},  {7, 12},  {8, 13},
                           {9, 14},  {10, 15}, {11, 16}, {13, 17}, {14, 18}, {15, 19}, {16, 20}, {12, 21},
                           {17, 22}, {18, 23}, {19, 24}, {20, 25}};

int main(void) {
  char dir[1024];
  const char *src = getenv("FF_SOURCE_DIR");
  snprintf(dir, sizeof(dir), "%s/../shared/anatomy/opensim_gait2392_right", src ? src : FF_SOURCE_DIR);
  struct stat st;
  if (stat(dir, &st) != 0) {
    snprintf(dir, sizeof(dir), "/work/shared/anatomy/opensim_gait2392_right");
    if (stat(dir, &st) != 0) {
      printf("test_mesh_opensim: skipped: no folder %s/../shared/anatomy/opensim_gait2392_right\n", src ? src : FF_SOURCE_DIR);
      return 77;
    }
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  const double T[12] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0}; /* (x, y, z) -> (x, -z, y) */
  ff_surface s[26];
  const char *names[26];
  int map[26], nb = 0, nbad = 0;
  for (int i = 0; i < 26; i++) {
    char path[1200];
    snprintf(path, sizeof(path), "%s/%s.obj", dir, B[i]);
    ff_surface t;
    ff_error_clear(&ctx);
    if (ff_surface_import(path, 1.0, T, &t, &ctx)) FAIL("%s: import failed: %s", B[i], ctx.err_msg);
    ff_surface_report r;
    if (ff_surface_check(&t, &r, &ctx)) FAIL("%s: check failed: %s", B[i], ctx.err_msg);
    ff_surface tv;
    ff_surface_copy(&t, &tv, &ctx);
    int rc = ff_surface_validate(&tv, NULL, &ctx);
    ff_surface_free(&tv);
    if (rc != FF_OK) {
      nbad++;
      if (rc != FF_ERR_INPUT || !strstr(ctx.err_msg, B[i])) FAIL("%s: rejected with %d: %s", B[i], rc, ctx.err_msg);
      if (getenv("FF_VERBOSE")) printf("  rejected: %s\n", ctx.err_msg);
    }
    /* closed with every edge used as often both ways suffices for the voxeliser: its winding
     * number tolerates a few self-crossings and pieces that touch along edges */
    if (r.nboundary_edges || r.nunbalanced_edges || r.volume <= 0.0) {
      map[i] = -1;
      ff_surface_free(&t);
      continue;
    }
    map[i] = nb;
    names[nb] = B[i];
    s[nb++] = t;
  }
  ff_error_clear(&ctx);
  /* overlaps between bones are reported, not fatal: a shared voxel goes to the first bone */
  int noverlap = 0;
  for (int i = 0; i < nb; i++)
    for (int j = i + 1; j < nb; j++) {
      ff_overlap_report ov;
      if (ff_surface_overlap(&s[i], &s[j], &ov, &ctx)) FAIL("overlap check: %s", ctx.err_msg);
      if (ov.nverts_inside || ov.ncrossing) {
        noverlap++;
        if (getenv("FF_VERBOSE"))
          printf("  overlap %s / %s: %d vertices inside, %d crossing triangle pairs, first at (%.1f, %.1f, %.1f)\n",
                 names[i], names[j], ov.nverts_inside, ov.ncrossing, ov.ncrossing ? ov.crossing_at[0] : ov.vert_at[0],
                 ov.ncrossing ? ov.crossing_at[1] : ov.vert_at[1], ov.ncrossing ? ov.crossing_at[2] : ov.vert_at[2]);
      }
    }
  if (nb < 25) FAIL("only %d of 26 bones are closed", nb);
  int art[2 * 28], na = 0;
  for (int a = 0; a < 28; a++)
    if (map[A[a][0]] >= 0 && map[A[a][1]] >= 0) {
      art[2 * na] = map[A[a][0]];
      art[2 * na + 1] = map[A[a][1]];
      na++;
    }
  double zmin = 1e30;
  for (int b = 0; b < nb; b++) {
    double bb[6];
    ff_surface_bbox(&s[b], bb);
    zmin = fmin(zmin, bb[2]);
  }
  ff_fatpad_part fp[6] = {{map[0], 0, 1, FF_FATPAD_FILL, 0, 0},     {map[10], 0, 1, FF_FATPAD_FILL, 0, 0},
                          {map[11], 0, 1, FF_FATPAD_FILL, 0, 0},    {map[7], 0.75, 1.0, FF_FATPAD_FILL, 0, 0},
                          {map[8], 0.75, 1.0, FF_FATPAD_FILL, 0, 0}, {map[9], 0.75, 1.0, FF_FATPAD_FILL, 0, 0}};
  for (int f = 0; f < 6; f++)
    if (fp[f].bone < 0) FAIL("a fat-pad bone is not closed");
  ff_mesh_input in = {.nbone = nb, .bone = s, .bone_name = names, .nart = na, .art = art, .nfat = 6, .fat = fp};
  ff_mesh_opts o;
  ff_mesh_opts_default(&o);
  o.z_ground = floor(zmin) - 6.0; /* the files' frame does not stand the foot on z = 0 */
  ff_hexmesh m;
  if (ff_hexmesh_build(&in, &o, &m, &ctx)) FAIL("mesh: %s", ctx.err_msg);
  const ff_hexmesh_stats *q = &m.stats;
  if (q->nsj_negative || q->min_scaled_jacobian <= 0.0) FAIL("inverted elements (min SJ %g)", q->min_scaled_jacobian);
  for (int b = 0; b < nb; b++)
    if (q->bone_components[b] != 1 || q->nhex_bone[b] <= 0)
      FAIL("%s: %d elements in %d pieces", names[b], q->nhex_bone[b], q->bone_components[b]);
  for (int a = 0; a < na; a++)
    if (q->art_components[a] != 1)
      FAIL("cartilage %s - %s in %d pieces", names[art[2 * a]], names[art[2 * a + 1]], q->art_components[a]);
  if (q->nbody_components != 1) FAIL("%d separate bodies", q->nbody_components);
  if (getenv("FF_VERBOSE")) {
    printf("%d closed bones (%d rejected by validate), %d overlapping pairs, %d articulations; %d nodes, %d hex: bone %d, cartilage %d, "
           "fat pad %d; min scaled Jacobian %.3f; %.2f s, %.0f MB\n",
           nb, nbad, noverlap, na, m.nnode, m.nhex, q->nhex_tissue[0], q->nhex_tissue[1], q->nhex_tissue[2],
           q->min_scaled_jacobian, q->time_total, q->peak_rss / 1048576.0);
    printf("| bone | hex8 | surface volume (mm³) | voxel volume | meshed volume | voxels removed | fragments |\n"
           "|---|---:|---:|---:|---:|---:|---:|\n");
    for (int b = 0; b < nb; b++)
      printf("| %s | %d | %.0f | %+.1f %% | %+.1f %% | %d | %d |\n", names[b], q->nhex_bone[b],
             q->bone_volume_surface[b], 100.0 * (q->bone_volume_voxel[b] / q->bone_volume_surface[b] - 1.0),
             100.0 * (q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0), q->bone_demoted[b],
             q->bone_fragments[b]);
  }
  ff_hexmesh_free(&m);
  for (int b = 0; b < nb; b++) ff_surface_free(&s[b]);
  return 0;
}
