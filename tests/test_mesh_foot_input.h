/* The default foot as the mesher gets it from the foot pipeline: meshes/foot.yaml read, its bones
 * placed (ff_foot_place_bones, no positioning), the fat_pad covers mapped onto ff_fatpad_part as
 * src/foot/foot_build.c maps them, and the mesher options the build takes from the file
 * (ground, side margin as fatpad_margin, x range). Toes realigned relative to the metatarsals
 * two ways: toe_deg != 0 turns every toe by toe_deg about its MTP axis in the neutral frame (+
 * lowers the tip), as the stance subphases do before meshing; incline_deg != 0 places the bones
 * as ff_foot_build's toes_flat option does, the whole foot turned by incline_deg about the
 * forefoot pivot and each toe by -incline_deg about its MTP axis first. Header-only, for
 * test_mesh_foot and test_mesh_skin. */
#ifndef TEST_MESH_FOOT_INPUT_H
#define TEST_MESH_FOOT_INPUT_H

#include "footfe/foot.h"
#include "footfe/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  ff_foot foot;
  ff_surface *surf;
  const char **names;
  ff_fatpad_part *fat;
  ff_mesh_input in;
  ff_mesh_opts o;
} tmf_setup;

static int tmf_load(const char *path, double toe_deg, double incline_deg, tmf_setup *S, ff_ctx *ctx) {
  memset(S, 0, sizeof(*S));
  ff_foot_init(&S->foot);
  if (ff_foot_read(path, &S->foot, ctx)) return 1;
  ff_foot *f = &S->foot;
  ff_foot_build_opts bo;
  ff_foot_build_opts_default(&bo);
  bo.incline_deg = incline_deg;
  bo.pivot = FF_PIVOT_FOREFOOT;
  bo.toes_flat = 1;
  S->surf = calloc(f->nbone, sizeof(*S->surf));
  S->names = calloc(f->nbone, sizeof(*S->names));
  S->fat = calloc(f->fat.ncover, sizeof(*S->fat));
  if (ff_foot_place_bones(f, &bo, S->surf, NULL, ctx)) return 1;
  for (int k = 0; k < f->pos.nmtp && toe_deg != 0.0; k++) {
    ff_surface *s = &S->surf[f->pos.mtp_toe[k]];
    const double *c = f->pos.mtp[k].point, *a = f->pos.mtp[k].axis;
    double th = toe_deg * 3.14159265358979323846 / 180.0, co = cos(th), si = sin(th);
    for (int v = 0; v < s->nvert; v++) { /* Rodrigues about the axis through c */
      double p[3] = {s->x[3 * v] - c[0], s->x[3 * v + 1] - c[1], s->x[3 * v + 2] - c[2]}, ad = 0.0;
      double axp[3] = {a[1] * p[2] - a[2] * p[1], a[2] * p[0] - a[0] * p[2], a[0] * p[1] - a[1] * p[0]};
      for (int d = 0; d < 3; d++) ad += a[d] * p[d];
      for (int d = 0; d < 3; d++) s->x[3 * v + d] = c[d] + p[d] * co + axp[d] * si + a[d] * ad * (1.0 - co);
    }
  }
  if (toe_deg != 0.0 && ff_surfaces_validate(f->nbone, S->surf, ctx)) return 1;
  for (int b = 0; b < f->nbone; b++) S->names[b] = f->bone[b].name;
  for (int k = 0; k < f->fat.ncover; k++) {
    const ff_foot_cover *cv = &f->fat.cover[k];
    S->fat[k] = (ff_fatpad_part){cv->bone, cv->aspect == FF_ASPECT_PLANTAR_HEAD ? 0.75 : 0.0, 1.0,
                                 cv->aspect == FF_ASPECT_PLANTAR_LAYER ? FF_FATPAD_LAYER : FF_FATPAD_FILL,
                                 cv->thickness, 0.0};
  }
  S->in = (ff_mesh_input){.nbone = f->nbone, .bone = S->surf, .bone_name = S->names, .nart = f->nart,
                          .art = f->art, .nfat = f->fat.ncover, .fat = S->fat};
  ff_mesh_opts_default(&S->o);
  S->o.z_ground = f->fat.ground_z;
  S->o.fatpad_margin = f->fat.side_margin;
  if (f->fat.has_x_range) S->o.fatpad_xrange[0] = f->fat.x_range[0], S->o.fatpad_xrange[1] = f->fat.x_range[1];
  return 0;
}

static void tmf_unload(tmf_setup *S) {
  for (int b = 0; b < S->foot.nbone && S->surf; b++) ff_surface_free(&S->surf[b]);
  free(S->surf);
  free(S->names);
  free(S->fat);
  ff_foot_free(&S->foot);
}

#endif
