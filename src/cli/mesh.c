/* footfe mesh: model file -> labelled hex8 + rod mesh (mesh.vtu), a deck (mesh.inp) and a report
 * (mesh_report.json); see docs/pipeline.md and the usage in main.c. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>
#include <omp.h>

#include "cli/cli.h"
#include "footfe/foot.h"
#include "footfe/io.h"

static void progress(void *data, const char *line) {
  const int *quiet = data;
  if (*quiet) return;
  printf("%s\n", line);
  fflush(stdout);
}

static cJSON *num_or_null(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static int write_report(const char *path, const ff_foot *f, const ff_foot_build_opts *o, const ff_foot_mesh *fm,
                        double t_write, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_model *m = &fm->model;
  const ff_hexmesh_stats *q = &fm->hm.stats;
  cJSON *root = cJSON_CreateObject();
  FF_CHECK(ctx, root != NULL, FF_ERR_MEMORY, "out of memory (report)");
  cJSON_AddStringToObject(root, "units", "mm, N, MPa, s");
  cJSON_AddStringToObject(root, "footfe_version", FF_VERSION);
  cJSON_AddStringToObject(root, "model", f->path);
  cJSON_AddNumberToObject(root, "h", fm->hm.h);
  cJSON *pos = cJSON_AddObjectToObject(root, "positioning");
  static const char *const pv[] = {"heel_pivot", "ankle", "forefoot_pivot"};
  cJSON_AddNumberToObject(pos, "incline_deg", o->incline_deg);
  cJSON_AddStringToObject(pos, "pivot", pv[o->pivot]);
  cJSON_AddBoolToObject(pos, "toes_flat", o->toes_flat);
  cJSON_AddNumberToObject(root, "nodes", m->nnode);
  cJSON_AddNumberToObject(root, "hex8_elements", m->nhex);
  cJSON_AddNumberToObject(root, "rod_elements", m->nrod);
  cJSON *tis = cJSON_AddObjectToObject(root, "hex8_per_tissue");
  cJSON_AddNumberToObject(tis, "bone", q->nhex_tissue[FF_TISSUE_BONE]);
  cJSON_AddNumberToObject(tis, "cartilage", q->nhex_tissue[FF_TISSUE_CARTILAGE]);
  cJSON_AddNumberToObject(tis, "fat_pad", q->nhex_tissue[FF_TISSUE_FAT_PAD]);
  cJSON *bones = cJSON_AddArrayToObject(root, "bones");
  for (int b = 0; b < f->nbone; b++) {
    cJSON *e = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "id", b);
    cJSON_AddStringToObject(e, "name", f->bone[b].name);
    cJSON_AddNumberToObject(e, "hex8", q->nhex_bone[b]);
    cJSON_AddNumberToObject(e, "volume_surface", q->bone_volume_surface[b]);
    cJSON_AddNumberToObject(e, "volume_mesh", q->bone_volume_mesh[b]);
    cJSON_AddNumberToObject(e, "components", q->bone_components[b]);
    cJSON_AddNumberToObject(e, "surfaces", 1 + f->bone[b].nmore);
    cJSON_AddNumberToObject(e, "bridge_hex8", q->bone_bridge[b]);
    cJSON_AddItemToArray(bones, e);
  }
  cJSON *arts = cJSON_AddArrayToObject(root, "articulations");
  for (int a = 0; a < f->nart; a++) {
    cJSON *e = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "id", a);
    cJSON_AddStringToObject(e, "a", f->bone[f->art[2 * a]].name);
    cJSON_AddStringToObject(e, "b", f->bone[f->art[2 * a + 1]].name);
    cJSON_AddNumberToObject(e, "cartilage_hex8", q->nhex_art[a]);
    cJSON_AddNumberToObject(e, "components", q->art_components[a]);
    cJSON_AddNumberToObject(e, "narrowest_gap_voxels", q->art_gap_vox[a]);
    cJSON_AddItemToArray(arts, e);
  }
  cJSON *ligs = cJSON_AddArrayToObject(root, "ligaments");
  for (int i = 0; i < f->nlig; i++) {
    int n = 0;
    for (int r = 0; r < m->nrod; r++) n += fm->rod_bundle[r] == i;
    cJSON *e = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "id", i);
    cJSON_AddStringToObject(e, "name", f->lig[i].name);
    cJSON_AddNumberToObject(e, "rods", n);
    cJSON_AddStringToObject(e, "law", f->lig[i].law == FF_LAW_PLANTAR_FASCIA ? "plantar_fascia" : "ligament");
    cJSON_AddItemToArray(ligs, e);
  }
  cJSON_AddNumberToObject(root, "ligament_ends_beyond_radius", fm->nrod_fallback);
  cJSON *nsets = cJSON_AddObjectToObject(root, "node_sets");
  for (int s = 0; s < m->nnset; s++) cJSON_AddNumberToObject(nsets, m->nset[s].name, m->nset[s].n);
  cJSON *regs = cJSON_AddArrayToObject(root, "region_ids");
  for (int g = 0; g < f->nregion; g++) cJSON_AddItemToArray(regs, cJSON_CreateString(f->region[g].name));
  cJSON *qual = cJSON_AddObjectToObject(root, "quality");
  cJSON_AddNumberToObject(qual, "min_scaled_jacobian", q->min_scaled_jacobian);
  cJSON *mt = cJSON_AddObjectToObject(qual, "min_scaled_jacobian_per_tissue");
  cJSON_AddNumberToObject(mt, "bone", q->min_scaled_jacobian_tissue[0]);
  cJSON_AddNumberToObject(mt, "cartilage", q->min_scaled_jacobian_tissue[1]);
  cJSON_AddNumberToObject(mt, "fat_pad", q->min_scaled_jacobian_tissue[2]);
  cJSON *hist = cJSON_AddArrayToObject(qual, "scaled_jacobian_histogram");
  for (int i = 0; i < 10; i++) cJSON_AddItemToArray(hist, cJSON_CreateNumber(q->sj_hist[i]));
  cJSON_AddNumberToObject(qual, "inverted_elements", q->nsj_negative);
  cJSON_AddNumberToObject(qual, "body_components", q->nbody_components);
  cJSON_AddNumberToObject(qual, "overlap_voxels", q->noverlap_voxels);
  double worst = 0;
  for (int b = 0; b < f->nbone; b++) {
    double rel = q->bone_volume_mesh[b] / q->bone_volume_surface[b] - 1.0;
    if (fabs(rel) > fabs(worst)) worst = rel;
  }
  cJSON_AddNumberToObject(qual, "worst_bone_volume_error", worst);
  cJSON *dim = cJSON_AddObjectToObject(root, "dimensions_mm");
  const ff_foot_dims *d = &fm->dims;
  cJSON_AddItemToObject(dim, "heel_to_hallux_length", num_or_null(d->length));
  cJSON_AddItemToObject(dim, "forefoot_width", num_or_null(d->forefoot_width));
  cJSON_AddItemToObject(dim, "heel_width", num_or_null(d->heel_width));
  cJSON_AddItemToObject(dim, "talar_dome_height", num_or_null(d->talar_dome));
  cJSON_AddItemToObject(dim, "navicular_height", num_or_null(d->navicular_height));
  cJSON_AddItemToObject(dim, "soft_tissue_under_calcaneus", num_or_null(d->pad_heel));
  cJSON *pm = cJSON_AddArrayToObject(dim, "soft_tissue_under_metatarsal_heads");
  for (int i = 0; i < 5; i++) cJSON_AddItemToArray(pm, num_or_null(d->pad_mth[i]));
  cJSON *t = cJSON_AddObjectToObject(root, "wall_time_s");
  cJSON_AddNumberToObject(t, "import", fm->time_import);
  cJSON_AddNumberToObject(t, "voxelise", q->time_voxelise);
  cJSON_AddNumberToObject(t, "cartilage", q->time_cartilage);
  cJSON_AddNumberToObject(t, "fat_pad", q->time_fatpad);
  cJSON_AddNumberToObject(t, "extract", q->time_extract);
  cJSON_AddNumberToObject(t, "smooth", q->time_smooth);
  cJSON_AddNumberToObject(t, "mesh_total", q->time_total);
  cJSON_AddNumberToObject(t, "label", fm->time_label);
  cJSON_AddNumberToObject(t, "write", t_write);
  cJSON_AddNumberToObject(t, "total", fm->time_total + t_write);
  cJSON_AddNumberToObject(root, "peak_memory_bytes", (double)ff_peak_rss());
  if (m->nstep > 0) {
    cJSON *st = cJSON_AddObjectToObject(root, "stand");
    double fz = 0;
    for (int k = 0; k < m->step[0].nload; k++) fz += m->step[0].load[k].value;
    cJSON_AddNumberToObject(st, "load_N", -fz);
    cJSON_AddNumberToObject(st, "loaded_nodes", m->step[0].nload);
    cJSON_AddNumberToObject(st, "fixed_dofs", m->step[0].nbc);
    /* Nodes held in x off the ground plane: the trochlea in the ankle mortise (docs/pipeline.md). */
    int held = 0;
    for (int k = 0; k < m->step[0].nbc; k++)
      held += m->step[0].bc[k].dof == 0 && m->x[3 * m->step[0].bc[k].node + 2] > 0;
    cJSON_AddNumberToObject(st, "mortise_nodes", held);
  }
  FF_TRY(ff_cli_write_json(path, root, ctx));
cleanup:
  cJSON_Delete(root);
  return err;
}

/* mesh.vtu with the labels as cell and point arrays. */
static int write_vtu(const char *path, const ff_foot *f, const ff_foot_mesh *fm, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_model *m = &fm->model;
  int nc = m->nhex + m->nrod;
  int32_t *tissue = NULL, *bone = NULL, *art = NULL, *lig = NULL, *nbone = NULL, *nreg = NULL, *nlab = NULL,
          *nasp = NULL;
  FF_CALLOC(ctx, tissue, nc);
  FF_CALLOC(ctx, bone, nc);
  FF_CALLOC(ctx, art, nc);
  FF_CALLOC(ctx, lig, nc);
  for (int e = 0; e < m->nhex; e++) {
    int ts = fm->hm.tissue[e];
    tissue[e] = ts;
    bone[e] = ts == FF_TISSUE_BONE ? fm->hm.owner[e] : -1;
    art[e] = ts == FF_TISSUE_CARTILAGE ? fm->hm.owner[e] : -1;
    lig[e] = -1;
  }
  for (int r = 0; r < m->nrod; r++) {
    int e = m->nhex + r;
    /* 3 ligament, 4 plantar fascia: by the bundle's law (not the material's name, which the
     * model file may choose) */
    tissue[e] = f->lig[fm->rod_bundle[r]].law == FF_LAW_PLANTAR_FASCIA ? 4 : 3;
    bone[e] = art[e] = -1;
    lig[e] = fm->rod_bundle[r];
  }
  FF_CALLOC(ctx, nbone, m->nnode);
  FF_CALLOC(ctx, nreg, m->nnode);
  FF_CALLOC(ctx, nlab, m->nnode);
  FF_CALLOC(ctx, nasp, m->nnode);
  for (int v = 0; v < m->nnode; v++) {
    nbone[v] = fm->hm.node_bone[v];
    nreg[v] = fm->node_region[v];
    nlab[v] = (int32_t)fm->node_label[v];
    nasp[v] = fm->node_aspect[v];
  }
  ff_field fields[] = {{"tissue", 1, 1, 1, tissue}, {"bone", 1, 1, 1, bone},          {"articulation", 1, 1, 1, art},
                       {"ligament", 1, 1, 1, lig},  {"node_bone", 0, 1, 1, nbone},    {"region", 0, 1, 1, nreg},
                       {"labels", 0, 1, 1, nlab},   {"bone_aspect", 0, 1, 1, nasp}};
  FF_TRY(ff_vtu_write(path, m, NULL, fields, (int)(sizeof(fields) / sizeof(fields[0])), ctx));
cleanup:
  free(tissue);
  free(bone);
  free(art);
  free(lig);
  free(nbone);
  free(nreg);
  free(nlab);
  free(nasp);
  return err;
}

int ff_cli_mesh(int argc, char **argv) {
  const char *model = NULL, *tissues = NULL;
  ff_cli_common c = {0};
  ff_foot_build_opts o;
  ff_foot_build_opts_default(&o);
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v;
    int k = ff_cli_common_option(argc, argv, &i, &c);
    if (k < 0) return FF_EXIT_INPUT;
    if (k > 0) continue;
    if (!strcmp(a, "--h")) {
      if (!(v = ff_cli_value(argc, argv, &i)) || ff_cli_parse_double(a, v, 0.05, INFINITY, 0, &o.mesh.h))
        return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--stand")) {
      if (!(v = ff_cli_value(argc, argv, &i)) || ff_cli_parse_double(a, v, 0, INFINITY, 0, &o.stand_load))
        return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--tissues")) {
      if (!(tissues = ff_cli_value(argc, argv, &i))) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--incline")) {
      if (!(v = ff_cli_value(argc, argv, &i)) || ff_cli_parse_double(a, v, -90, 90, 0, &o.incline_deg))
        return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--pivot")) {
      const char *p = ff_cli_value(argc, argv, &i);
      if (!p) return FF_EXIT_INPUT;
      if (!strcmp(p, "heel")) o.pivot = FF_PIVOT_HEEL;
      else if (!strcmp(p, "ankle")) o.pivot = FF_PIVOT_ANKLE;
      else if (!strcmp(p, "forefoot")) o.pivot = FF_PIVOT_FOREFOOT;
      else {
        fprintf(stderr, "footfe: error: --pivot expects heel, ankle or forefoot, got '%s'\n", p);
        return FF_EXIT_INPUT;
      }
    } else if (!strcmp(a, "--toes-flat")) o.toes_flat = 1;
    else if (!strcmp(a, "--tolerate-self-crossing")) o.tolerate_self_crossing = 1;
    else if (ff_cli_positional("mesh", "model file", a, &model)) return FF_EXIT_INPUT;
  }
  const char *outdir = c.outdir;
  int quiet = c.quiet, nthreads = c.nthreads;
  if (!model || !outdir) {
    fprintf(stderr, "footfe: error: usage: footfe mesh MODEL.yaml -o DIR [--h H] [--threads N] [--stand N]\n");
    return FF_EXIT_INPUT;
  }
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &quiet, nthreads);
  o.progress = progress;
  o.progress_data = &quiet;

  int err = FF_OK;
  ff_foot f;
  ff_tissues t;
  ff_foot_mesh fm;
  ff_foot_init(&f);
  ff_tissues_init(&t);
  ff_foot_mesh_init(&fm);
  char path[4096], tpath[4096];
  FF_TRY(ff_foot_read(model, &f, &ctx));
  if (!tissues) {
    char other[4096] = "";
    FF_CHECK(&ctx, ff_cli_default_tissues(model, tpath, sizeof(tpath), other, sizeof(other)), FF_ERR_INPUT,
             "no tissue set at '%s' or '%s'; give one with --tissues FILE", tpath, other);
    tissues = tpath;
  }
  FF_TRY(ff_tissues_read(tissues, &t, &ctx));
  FF_TRY(ff_foot_build(&f, &t, &o, &fm, &ctx));
  double t0 = ff_wtime();
  FF_TRY(ff_cli_mkdirs(outdir, &ctx));
  snprintf(path, sizeof(path), "%s/mesh.inp", outdir);
  FF_TRY(ff_inp_write(path, &fm.model, &ctx));
  snprintf(path, sizeof(path), "%s/mesh.vtu", outdir);
  FF_TRY(write_vtu(path, &f, &fm, &ctx));
  double t_write = ff_wtime() - t0;
  snprintf(path, sizeof(path), "%s/mesh_report.json", outdir);
  FF_TRY(write_report(path, &f, &o, &fm, t_write, &ctx));
  if (!quiet) {
    printf("written: %s/mesh.inp, mesh.vtu, mesh_report.json: %d nodes, %d hex8 (bone %d, cartilage %d, fat pad %d), "
           "%d rods%s (%.2f s, peak %.0f MB)\n",
           outdir, fm.model.nnode, fm.model.nhex, fm.hm.stats.nhex_tissue[0], fm.hm.stats.nhex_tissue[1],
           fm.hm.stats.nhex_tissue[2], fm.model.nrod, fm.model.nstep ? ", standing step" : "",
           fm.time_total + t_write, ff_peak_rss() / 1048576.0);
  }
cleanup:
  ff_foot_mesh_free(&fm);
  ff_tissues_free(&t);
  ff_foot_free(&f);
  return err ? ff_cli_report(&ctx, err) : FF_EXIT_OK;
}
