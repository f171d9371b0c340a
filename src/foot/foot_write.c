/* Writing a model file (footfe-foot-1, docs/foot_model.md) from an ff_foot: what ff_foot_read
 * reads back to the same struct (the numbers to 1e-6 mm), for footfe model's generated models. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "footfe/foot.h"
#include "footfe/io.h"

static void put_part(FILE *fp, const ff_foot *f, const ff_foot_part *p, int weight) {
  fprintf(fp, "{bone: %s, at: [%.6f, %.6f, %.6f], radius: %.4g", f->bone[p->bone].name, p->at[0], p->at[1], p->at[2],
          p->radius);
  if (weight) fprintf(fp, ", weight: %.6g", p->weight);
  fprintf(fp, "}");
}

static void put_region(FILE *fp, const ff_foot *f, const ff_foot_region *g, const char *indent) {
  if (g->npart == 1 && g->part[0].weight == 1.0) {
    put_part(fp, f, &g->part[0], 0);
    fprintf(fp, "\n");
    return;
  }
  fprintf(fp, "\n");
  for (int k = 0; k < g->npart; k++) {
    fprintf(fp, "%s- ", indent);
    put_part(fp, f, &g->part[k], 1);
    fprintf(fp, "\n");
  }
}

static void put_axis(FILE *fp, const char *key, const ff_foot_axis *a) {
  if (!a->set) return;
  fprintf(fp, "  %s: {point: [%.6f, %.6f, %.6f], axis: [%.6f, %.6f, %.6f]}\n", key, a->point[0], a->point[1], a->point[2],
          a->axis[0], a->axis[1], a->axis[2]);
}

int ff_foot_write(const ff_foot *f, const char *path, const char *comment, ff_ctx *ctx) {
  static const char *const aspect[] = {"plantar", "plantar_head", "plantar_layer"};
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *fp = out.fp;
  if (comment) fprintf(fp, "%s", comment);
  fprintf(fp, "format: footfe-foot-1\nunits: {length: mm, force: N, stress: MPa, time: s}\n");
  fprintf(fp, "frame: \"right foot; x heel->toes (anterior), y medial, z up; ground z = %g\"\n\n", f->fat.ground_z);
  if (f->scan.scale != 1.0 || f->scan.has_transform) {
    fprintf(fp, "scan: {scale: %.9g", f->scan.scale);
    if (f->scan.has_transform) {
      const double *T = f->scan.transform;
      fprintf(fp, ", transform: [[%.9f, %.9f, %.9f, %.6f], [%.9f, %.9f, %.9f, %.6f], [%.9f, %.9f, %.9f, %.6f]]", T[0], T[1],
              T[2], T[3], T[4], T[5], T[6], T[7], T[8], T[9], T[10], T[11]);
    }
    fprintf(fp, "}\n\n");
  }
  fprintf(fp, "bones:\n");
  for (int b = 0; b < f->nbone; b++) {
    const ff_foot_bone *B = &f->bone[b];
    fprintf(fp, "  - {name: %s, file: ", B->name);
    fprintf(fp, B->nmore ? "[\"%s\"" : "\"%s\"", B->file);
    for (int k = 0; k < B->nmore; k++) fprintf(fp, ", \"%s\"", B->more[k]);
    fprintf(fp, "%s, scale: %.9g", B->nmore ? "]" : "", B->scale);
    if (B->has_transform) {
      const double *T = B->transform;
      fprintf(fp, ", transform: [[%.9f, %.9f, %.9f, %.6f], [%.9f, %.9f, %.9f, %.6f], [%.9f, %.9f, %.9f, %.6f]]", T[0], T[1],
              T[2], T[3], T[4], T[5], T[6], T[7], T[8], T[9], T[10], T[11]);
    }
    fprintf(fp, "}\n");
  }
  fprintf(fp, "\narticulations:\n");
  for (int a = 0; a < f->nart; a++) {
    fprintf(fp, "  - [%s, %s", f->bone[f->art[2 * a]].name, f->bone[f->art[2 * a + 1]].name);
    int mg = f->art_max_gap && f->art_max_gap[a] > 0, sl = f->art_slack && f->art_slack[a] >= 0;
    if (mg || sl) {
      fprintf(fp, ", {");
      if (mg) fprintf(fp, "max_gap: %.6g", f->art_max_gap[a]);
      if (sl) fprintf(fp, "%sslack: %.6g", mg ? ", " : "", f->art_slack[a]);
      fprintf(fp, "}");
    }
    fprintf(fp, "]\n");
  }
  const ff_foot_fatpad *fat = &f->fat;
  fprintf(fp, "\nfat_pad:\n  covers:\n");
  for (int k = 0; k < fat->ncover; k++) {
    fprintf(fp, "    - {bone: %s, aspect: %s", f->bone[fat->cover[k].bone].name, aspect[fat->cover[k].aspect]);
    if (fat->cover[k].aspect == FF_ASPECT_PLANTAR_LAYER) fprintf(fp, ", thickness: %.6g", fat->cover[k].thickness);
    fprintf(fp, "}\n");
  }
  fprintf(fp, "  ground_z: %.6g\n", fat->ground_z);
  if (fat->has_x_range) fprintf(fp, "  x_range: [%.6f, %.6f]\n", fat->x_range[0], fat->x_range[1]);
  fprintf(fp, "  side_margin: %.6g\n", fat->side_margin);
  if (fat->thickness_heel > 0) fprintf(fp, "  thickness_heel: %.6g\n", fat->thickness_heel);
  if (fat->nthickness_mth == 5)
    fprintf(fp, "  thickness_metatarsal_heads: [%.4g, %.4g, %.4g, %.4g, %.4g]\n", fat->thickness_mth[0], fat->thickness_mth[1],
            fat->thickness_mth[2], fat->thickness_mth[3], fat->thickness_mth[4]);
  if (f->nlig) fprintf(fp, "\nligaments:\n");
  for (int i = 0; i < f->nlig; i++) {
    const ff_foot_ligament *L = &f->lig[i];
    fprintf(fp, "  - name: %s\n    from: ", L->name);
    put_region(fp, f, &L->from, "      ");
    fprintf(fp, "    to: ");
    put_region(fp, f, &L->to, "      ");
    fprintf(fp, "    rods: %d\n    law: %s\n", L->rods, L->law == FF_LAW_PLANTAR_FASCIA ? "plantar_fascia" : "ligament");
    if (L->fascia) fprintf(fp, "    fascia: true\n");
  }
  if (f->nregion) fprintf(fp, "\nregions:\n");
  for (int g = 0; g < f->nregion; g++) {
    const ff_foot_region *R = &f->region[g];
    fprintf(fp, "  %s:\n", R->name);
    for (int k = 0; k < R->npart; k++) {
      fprintf(fp, "    - ");
      put_part(fp, f, &R->part[k], 1);
      fprintf(fp, "\n");
    }
  }
  if (f->nplantar) fprintf(fp, "\nplantar_regions:\n");
  for (int p = 0; p < f->nplantar; p++)
    fprintf(fp, "  - {name: %s, x: [%.6f, %.6f], y: [%.6f, %.6f]}\n", f->plantar[p].name, f->plantar[p].x[0],
            f->plantar[p].x[1], f->plantar[p].y[0], f->plantar[p].y[1]);
  const ff_foot_positioning *P = &f->pos;
  if (P->nmtp || P->ankle.set || P->heel_pivot.set || P->forefoot_pivot.set) {
    fprintf(fp, "\npositioning:\n");
    if (P->nmtp) fprintf(fp, "  mtp:\n");
    for (int k = 0; k < P->nmtp; k++)
      fprintf(fp, "    - {toe: %s, point: [%.6f, %.6f, %.6f], axis: [%.6f, %.6f, %.6f]}\n", f->bone[P->mtp_toe[k]].name,
              P->mtp[k].point[0], P->mtp[k].point[1], P->mtp[k].point[2], P->mtp[k].axis[0], P->mtp[k].axis[1],
              P->mtp[k].axis[2]);
    put_axis(fp, "ankle", &P->ankle);
    put_axis(fp, "heel_pivot", &P->heel_pivot);
    put_axis(fp, "forefoot_pivot", &P->forefoot_pivot);
  }
  fprintf(fp, "\nmaterials: {");
  for (int k = 0; k < FF_FOOT_NMAT; k++)
    fprintf(fp, "%s%s: %s", k ? ", " : "", ff_foot_material_key[k],
            f->material[k].name ? f->material[k].name : ff_foot_material_key[k]);
  fprintf(fp, "}\n");
  const ff_foot_landmarks *L = &f->landmarks;
  fprintf(fp, "\nlandmarks:\n");
  if (L->heel >= 0) fprintf(fp, "  heel: %s\n", f->bone[L->heel].name);
  if (L->talus >= 0) fprintf(fp, "  talus: %s\n", f->bone[L->talus].name);
  if (L->navicular >= 0) fprintf(fp, "  navicular: %s\n", f->bone[L->navicular].name);
  if (L->hallux >= 0) fprintf(fp, "  hallux: %s\n", f->bone[L->hallux].name);
  int allm = 1;
  for (int i = 0; i < 5; i++) allm &= L->metatarsal[i] >= 0;
  if (allm)
    fprintf(fp, "  metatarsals: [%s, %s, %s, %s, %s]\n", f->bone[L->metatarsal[0]].name, f->bone[L->metatarsal[1]].name,
            f->bone[L->metatarsal[2]].name, f->bone[L->metatarsal[3]].name, f->bone[L->metatarsal[4]].name);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  ff_outfile_abort(&out);
  return err;
}
