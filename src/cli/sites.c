/* footfe sites RESULT_DIR: the sites of elevated stress of a footfe run's results, by bone and
 * aspect, compared with Table 4 of seed 001 (docs/sites.md); and the part of footfe run that
 * writes the labels of its model and the same sites into every result directory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/run_sites.h"
#include "footfe/sites.h"

/* Table 4's copy shipped with footfe (the source tree, as footfe stance finds its cases). */
static const char *default_table4(void) { return FF_SOURCE_DIR "/cases/reference/elevated_stress_sites.csv"; }

/* Read dir back, compute its sites, compare with Table 4 and write into outdir. table4 NULL:
 * the shipped copy, and without it (or when it is unreadable and !strict) a note instead. */
static int sites_dir(const char *dir, const char *outdir, int make_outdir, const char *table4, int strict,
                     int pictures, ff_ctx *ctx) {
  int err = FF_OK;
  ff_result_dir r;
  ff_sites s;
  ff_table4 t;
  ff_table4_match *m = NULL;
  int nm = 0, nmatched = 0, have_t4 = 0, warned = 0;
  char why[2200] = "";
  ff_result_dir_init(&r);
  ff_sites_init(&s);
  ff_table4_init(&t);
  const char *tpath = table4 ? table4 : default_table4();
  FF_TRY(ff_result_dir_read(dir, &r, ctx));
  if (strict || access(tpath, R_OK) == 0) {
    int e = ff_table4_read(tpath, &t, ctx);
    if (e && strict) FF_TRY(e);
    if (e) {
      snprintf(why, sizeof(why), "%s", ctx->err_msg);
      ff_log(ctx, FF_LOG_WARN, "sites: Table 4 not compared: %s", why);
      warned = 1;
      ff_error_clear(ctx);
    } else {
      have_t4 = 1;
    }
  } else {
    snprintf(why, sizeof(why), "Table 4 not found at %s (footfe sites --table4 FILE names it)", tpath);
  }
  FF_TRY(ff_sites_compute(&r, NULL, &s, ctx));
  if (have_t4) FF_TRY(ff_table4_compare(&t, r.subphase, &r, &s, &m, &nm, &nmatched, ctx));
  ff_sites_report rep = {.r = &r, .s = &s, .table4 = have_t4 ? &t : NULL, .table4_why = why, .match = m,
                         .nmatch = nm, .nmatched = nmatched, .pictures = pictures};
  if (make_outdir) FF_TRY(ff_cli_mkdirs(outdir, ctx));
  FF_TRY(ff_sites_write(outdir, &rep, ctx));
  if (s.nsite) {
    int nel = 0;
    for (int k = 0; k < s.nsite; k++) nel += s.site[k].elevated;
    const ff_site *top = &s.site[0];
    ff_log(ctx, FF_LOG_INFO, "sites: %d of %d elevated; top: %s %s, %.2f MPa robust (%.2f max); in %s/sites.md", nel,
           s.nsite, r.labels.bone[top->bone], ff_bone_aspect_name[top->aspect], top->robust_vm, top->max_vm, outdir);
  }
  if (!have_t4 && !warned) ff_log(ctx, FF_LOG_INFO, "sites: Table 4 not compared: %s", why);
  else if (!nm) ff_log(ctx, FF_LOG_INFO, "sites: no Table 4 rows for this case (%s)", r.subphase ? r.subphase : r.name);
  else ff_log(ctx, FF_LOG_INFO, "sites: Table 4 (%s): %d of %d rows matched", r.subphase, nmatched, nm);
cleanup:
  free(m);
  ff_table4_free(&t);
  ff_sites_free(&s);
  ff_result_dir_free(&r);
  return err;
}

/* ---- labels of a run's model -------------------------------------------------------------- */

/* Anatomical names of the default model's load regions (docs/sites.md); others keep their name. */
static const char *region_description(const char *region) {
  static const char *const d[][2] = {
      {"TA", "tibialis anterior insertion (TA)"},       {"EHL", "extensor hallucis longus insertion (EHL)"},
      {"EDL", "extensor digitorum longus insertion (EDL)"}, {"PT", "peroneus tertius insertion (PT)"},
      {"TS", "Achilles tendon insertion (TS)"},          {"TP", "tibialis posterior insertion (TP)"},
      {"FHL", "flexor hallucis longus insertion (FHL)"}, {"FDL", "flexor digitorum longus insertion (FDL)"},
      {"PL", "peroneus longus insertion (PL)"},          {"PB", "peroneus brevis insertion (PB)"},
      {"AH_origin", "abductor hallucis origin (AH)"},    {"AH_insertion", "abductor hallucis insertion (AH)"},
      {"AJL", "talar trochlea (AJL)"},                   {"medial_pulley", "sustentaculum tali (medial pulley)"},
      {"lateral_pulley", "peroneal tubercle (lateral pulley)"}};
  for (size_t k = 0; k < sizeof(d) / sizeof(d[0]); k++)
    if (!strcmp(region, d[k][0])) return d[k][1];
  return region;
}

static int add_landmark(ff_result_labels *L, int *cap, const char *name, const char *source, int kind, int bone,
                        int active, const int *nodes, int n, const double *x, ff_ctx *ctx) {
  int err = FF_OK;
  if (!n) return FF_OK;
  if (L->nlandmark == *cap) {
    int c = *cap ? 2 * *cap : 64;
    ff_landmark *p = realloc(L->landmark, sizeof(*p) * (size_t)c);
    FF_CHECK(ctx, p != NULL, FF_ERR_MEMORY, "out of memory (landmarks)");
    L->landmark = p, *cap = c;
  }
  ff_landmark *m = &L->landmark[L->nlandmark++];
  memset(m, 0, sizeof(*m));
  m->kind = kind, m->bone = bone, m->active = active, m->nnode = n;
  FF_TRY(ff_strdup(name, &m->name, ctx));
  FF_TRY(ff_strdup(source, &m->source, ctx));
  FF_CALLOC(ctx, m->node, n);
  memcpy(m->node, nodes, sizeof(int) * (size_t)n);
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) m->at[d] += x[3 * (size_t)nodes[i] + d] / n;
cleanup:
  return err;
}

static int region_loaded(const ff_case_model *cm, const char *region) {
  for (int i = 0; i < cm->napplied; i++) {
    const ff_case_load *l = cm->applied[i].load;
    if (!strcmp(l->region, region) || (l->region_to && !strcmp(l->region_to, region))) return 1;
  }
  return 0;
}

/* Load regions (each part of a region with several), then each bundle's ends grouped by bone. */
static int landmarks(const ff_run_job *job, ff_result_labels *L, ff_ctx *ctx) {
  int err = FF_OK, cap = 0, *buf = NULL;
  const ff_foot *f = &job->f;
  const ff_model *m = &job->cm.fm.model;
  const int *node_bone = job->cm.fm.hm.node_bone;
  char set[256], name[512];
  for (int g = 0; g < f->nregion; g++) {
    const ff_foot_region *R = &f->region[g];
    int active = region_loaded(&job->cm, R->name);
    for (int k = 0; k < R->npart; k++) {
      if (R->npart == 1) snprintf(set, sizeof(set), "REG_%s", R->name);
      else snprintf(set, sizeof(set), "REG_%s_%d", R->name, k + 1);
      int s = ff_model_find_nset(m, set);
      if (s < 0) continue;
      int b = R->part[k].bone;
      if (R->npart == 1) snprintf(name, sizeof(name), "%s", region_description(R->name));
      else snprintf(name, sizeof(name), "%s on %s", region_description(R->name), f->bone[b].name);
      FF_TRY(add_landmark(L, &cap, name, R->name, FF_LANDMARK_LOAD, b, active, m->nset[s].item, m->nset[s].n, m->x,
                          ctx));
    }
  }
  FF_CALLOC(ctx, buf, 2 * (size_t)m->nrod + 1);
  for (int i = 0; i < f->nlig; i++)
    for (int b = 0; b < f->nbone; b++) {
      int n = 0;
      for (int q = 0; q < m->nrod; q++) {
        if (job->cm.fm.rod_bundle[q] != i) continue;
        for (int k = 0; k < 2; k++)
          if (node_bone[m->rod[2 * q + k]] == b) buf[n++] = m->rod[2 * q + k];
      }
      snprintf(name, sizeof(name), "%s on %s", f->lig[i].name, f->bone[b].name);
      FF_TRY(add_landmark(L, &cap, name, f->lig[i].name, FF_LANDMARK_ROD, b, 1, buf, n, m->x, ctx));
    }
cleanup:
  free(buf);
  return err;
}

static int labels_of(const ff_run_job *job, ff_result_labels *L, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_foot *f = &job->f;
  const ff_model *m = &job->cm.fm.model;
  ff_result_labels_init(L);
  L->nnode = m->nnode, L->nhex = m->nhex, L->nrod = m->nrod;
  memcpy(L->R, job->cm.R, sizeof(L->R));
  memcpy(L->t, job->cm.t, sizeof(L->t));
  FF_CALLOC(ctx, L->bone, f->nbone);
  for (int b = 0; b < f->nbone; b++, L->nbone++) FF_TRY(ff_strdup(f->bone[b].name, &L->bone[b], ctx));
  FF_CALLOC(ctx, L->bundle, f->nlig);
  FF_CALLOC(ctx, L->fascia, f->nlig);
  for (int i = 0; i < f->nlig; i++, L->nbundle++) {
    FF_TRY(ff_strdup(f->lig[i].name, &L->bundle[i], ctx));
    L->fascia[i] = f->lig[i].fascia;
  }
  FF_CALLOC(ctx, L->rod_bundle, m->nrod);
  memcpy(L->rod_bundle, job->cm.fm.rod_bundle, sizeof(int) * (size_t)m->nrod);
  FF_TRY(landmarks(job, L, ctx));
cleanup:
  return err;
}

int ff_run_sites(const ff_run_job *job, const char *outdir, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096];
  ff_result_labels L;
  ff_result_labels_init(&L);
  FF_TRY(labels_of(job, &L, ctx));
  snprintf(path, sizeof(path), "%s/model_labels.json", outdir);
  FF_TRY(ff_result_labels_write(path, &L, ctx));
  FF_TRY(sites_dir(outdir, outdir, 0, NULL, 0, 1, ctx));
cleanup:
  ff_result_labels_free(&L);
  return err;
}

/* ---- footfe sites ------------------------------------------------------------------------- */

static void usage_error(void) {
  fprintf(stderr, "footfe: error: usage: footfe sites RESULT_DIR [-o DIR] [--table4 FILE] [--no-pictures] [--quiet]\n");
}

int ff_cli_sites(int argc, char **argv) {
  const char *dir = NULL, *table4 = NULL;
  ff_cli_common cc = {0};
  int pictures = 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = ff_cli_common_option(argc, argv, &i, &cc);
    if (k < 0) return FF_EXIT_INPUT;
    if (k > 0) continue;
    if (!strcmp(a, "--table4")) {
      if (!(table4 = ff_cli_value(argc, argv, &i))) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--no-pictures")) pictures = 0;
    else if (ff_cli_positional("sites", "result directory", a, &dir)) return FF_EXIT_INPUT;
  }
  if (!dir) {
    usage_error();
    return FF_EXIT_INPUT;
  }
  int quiet = cc.quiet;
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &quiet, cc.nthreads);
  int err = FF_OK;
  /* Everything is read and checked before the output directory is made. */
  FF_TRY(sites_dir(dir, cc.outdir ? cc.outdir : dir, cc.outdir != NULL, table4, table4 != NULL, pictures, &ctx));
cleanup:
  return err ? ff_cli_report(&ctx, err) : FF_EXIT_OK;
}
