/* footfe model BONES_DIR -o MODEL.yaml: a complete model file for a folder of a user's bone
 * surfaces, from the bundled template (docs/foot_model.md, "A model for your own bones"), then
 * checked as footfe check would. Exit 0 if the written model has no error. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <math.h>
#include <stdlib.h>

#include "cli/cli.h"
#include "footfe/foot.h"
#include "footfe/plot.h"

static void on_problem(void *data, int error, const char *line) {
  (void)data;
  (void)error;
  printf("%s\n", line);
}

/* The model's bones (in its frame) coloured by bone, with an arrow out of every attachment point
 * (ligament ends short, load regions long and named), from above and from the medial side, into
 * <model>_dorsal.png and <model>_medial.png. */
static int picture(const ff_foot *m, const char *model_path, ff_ctx *ctx) {
  int err = FF_OK, nv = 0, nt = 0, na = 0;
  ff_surface *s = NULL;
  double *xyz = NULL, *val = NULL, *cen = NULL, T[12];
  int *face = NULL;
  ff_view_arrow *arrows = NULL;
  FF_CALLOC(ctx, s, m->nbone + 1);
  FF_TRY(ff_foot_import(m, s, T, NULL, ctx));
  FF_CALLOC(ctx, cen, 3 * (size_t)m->nbone + 1);
  for (int b = 0; b < m->nbone; b++) {
    nv += s[b].nvert, nt += s[b].ntri;
    for (int v = 0; v < s[b].nvert; v++)
      for (int i = 0; i < 3; i++) cen[3 * b + i] += s[b].x[3 * v + i] / s[b].nvert;
  }
  FF_CALLOC(ctx, xyz, 3 * (size_t)nv);
  FF_CALLOC(ctx, face, 4 * (size_t)nt);
  FF_CALLOC(ctx, val, nt);
  for (int b = 0, ov = 0, of = 0; b < m->nbone; b++) {
    memcpy(xyz + 3 * ov, s[b].x, 3 * sizeof(double) * (size_t)s[b].nvert);
    for (int t = 0; t < s[b].ntri; t++, of++) {
      for (int k = 0; k < 3; k++) face[4 * of + k] = ov + s[b].tri[3 * t + k];
      face[4 * of + 3] = -1;
      val[of] = b;
    }
    ov += s[b].nvert;
  }
  int npart = 0;
  for (int i = 0; i < m->nlig; i++) npart += m->lig[i].from.npart + m->lig[i].to.npart;
  for (int g = 0; g < m->nregion; g++) npart += m->region[g].npart;
  FF_CALLOC(ctx, arrows, npart + 1);
  for (int i = 0; i < m->nlig + m->nregion; i++) {
    const ff_foot_region *ends[2];
    int nend = 1;
    if (i < m->nlig) ends[0] = &m->lig[i].from, ends[1] = &m->lig[i].to, nend = 2;
    else ends[0] = &m->region[i - m->nlig];
    for (int e = 0; e < nend; e++)
      for (int k = 0; k < ends[e]->npart; k++) {
        const ff_foot_part *pt = &ends[e]->part[k];
        ff_view_arrow *A = &arrows[na++];
        double d[3], len = 0, want = i < m->nlig ? 5.0 : 14.0;
        for (int j = 0; j < 3; j++) d[j] = pt->at[j] - cen[3 * pt->bone + j], len += d[j] * d[j];
        len = sqrt(len) + 1e-12;
        for (int j = 0; j < 3; j++) A->origin[j] = pt->at[j], A->vector[j] = want * d[j] / len;
        A->label = i >= m->nlig && k == 0 ? m->region[i - m->nlig].name : NULL;
      }
  }
  ff_view_surface vs = {.nnode = nv, .xyz = xyz, .nface = nt, .face = face, .value = val};
  const ff_view views[2] = {FF_VIEW_DORSAL, FF_VIEW_MEDIAL};
  const char *vname[2] = {"dorsal", "medial"};
  size_t n = strlen(model_path);
  const char *dot = strrchr(model_path, '.');
  if (dot && strchr(dot, '/')) dot = NULL;
  for (int v = 0; v < 2; v++) {
    char png[4200], title[512];
    snprintf(png, sizeof(png), "%.*s_%s.png", (int)(dot ? (size_t)(dot - model_path) : n), model_path, vname[v]);
    snprintf(title, sizeof(title), "%s: %d bones, %d attachment points (short: ligament ends; long: load regions)",
             model_path, m->nbone, na);
    ff_view_opts o;
    ff_view_opts_default(&o);
    o.view = views[v];
    o.title = title;
    o.value_label = "bone (model order)";
    o.arrows = arrows;
    o.narrow = na;
    o.arrow_scale = 1.0;
    FF_TRY(ff_view_write_png(png, &vs, &o, NULL, ctx));
  }
cleanup:
  if (s)
    for (int b = 0; b < m->nbone; b++) ff_surface_free(&s[b]);
  free(s);
  free(xyz);
  free(face);
  free(val);
  free(cen);
  free(arrows);
  return err;
}

int ff_cli_model(int argc, char **argv) {
  const char *dir = NULL, *out = NULL, *tmpl = NULL;
  ff_foot_map_opts mo;
  ff_foot_map_opts_default(&mo);
  int quiet = 0, tolerate = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v;
    if (!strcmp(a, "-o") || !strcmp(a, "--template") || !strcmp(a, "--scale")) {
      if (!(v = ff_cli_value(argc, argv, &i))) return FF_EXIT_INPUT;
      if (!strcmp(a, "-o")) out = v;
      else if (!strcmp(a, "--template")) tmpl = v;
      else if (ff_cli_parse_double(a, v, 1e-9, 1e9, 1, &mo.scale)) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      quiet = 1;
    } else if (!strcmp(a, "--tolerate-self-crossing")) {
      tolerate = 1;
    } else if (!strcmp(a, "--affine")) {
      mo.affine_only = 1;
    } else if (ff_cli_positional("model", "bone folder", a, &dir)) {
      return FF_EXIT_INPUT;
    }
  }
  if (!dir || !out) {
    fprintf(stderr, "footfe: error: usage: footfe model BONES_DIR -o MODEL.yaml [--template meshes/foot.yaml] [--scale S] "
                    "[--affine] [--tolerate-self-crossing] [--quiet]\n");
    return FF_EXIT_INPUT;
  }
  char tpath[4096];
  if (!tmpl) {
    snprintf(tpath, sizeof(tpath), "%s/meshes/foot.yaml", FF_SOURCE_DIR);
    tmpl = tpath;
  }
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &quiet, 0);
  ff_foot t, m, back;
  ff_foot_init(&t);
  ff_foot_init(&m);
  ff_foot_init(&back);
  ff_foot_map_report rep;
  int err = ff_foot_read(tmpl, &t, &ctx), code = FF_EXIT_OK;
  if (!err) err = ff_foot_map(&t, dir, &mo, &m, &rep, &ctx);
  if (!err) {
    char comment[12000];
    snprintf(comment, sizeof(comment),
             "# footfe foot model for the bones in %s, written by footfe model from the template %s.\n"
             "# %d bones found%s%s%s; %d attachment points moved onto them (mean %.2f mm, at most %.2f mm by the last\n"
             "# step onto the bone); the foot %.3f times the template's size%s. Schema: docs/foot_model.md.\n",
             dir, tmpl, rep.nbone, rep.nmissing ? " (missing, with what hung on them: " : "", rep.nmissing ? rep.missing : "",
             rep.nmissing ? ")" : "", rep.npoints, rep.mean_move, rep.max_move, rep.foot_scale,
             rep.alignment.mirrored ? "; a left foot, mirrored into a right one" : "");
    /* The model file's directory is made if it does not exist (as -o DIR is for the other commands). */
    const char *slash = strrchr(out, '/');
    if (slash && slash != out) {
      char dirbuf[4096];
      snprintf(dirbuf, sizeof(dirbuf), "%.*s", (int)(slash - out), out);
      err = ff_cli_mkdirs(dirbuf, &ctx);
    }
    if (!err) err = ff_foot_write(&m, out, comment, &ctx);
  }
  if (!err && !quiet)
    printf("model: %s: %d bones%s%s%s, %d attachment points moved onto them (mean %.2f mm, at most %.2f mm: %s), foot %.3f x "
           "the template%s; calcaneus %.1f deg, first metatarsal declination %.1f deg\n",
           out, rep.nbone, rep.nmissing ? " (no file for " : "", rep.nmissing ? rep.missing : "", rep.nmissing ? ")" : "",
           rep.npoints, rep.mean_move, rep.max_move, rep.worst[0] ? rep.worst : "-", rep.foot_scale,
           rep.alignment.mirrored ? ", a left foot mirrored" : "", rep.alignment.calcaneal_pitch_deg,
           rep.alignment.mt1_declination_deg);
  if (!err && rep.deformable && !quiet)
    printf("model: the template's bones warped onto these: surface distance %.2f mm after the affine maps, %.2f mm after the "
           "warp (mean over the bones; at most %.2f mm, %s); without the warp the points would have stepped %.2f mm onto "
           "their bones\n",
           rep.reg_before_mean, rep.reg_after_mean, rep.reg_after_max, rep.reg_worst[0] ? rep.reg_worst : "-",
           rep.affine_mean_move);
  if (!err && rep.nphalanx_toes && !quiet)
    printf("model: %d toe%s made of %s phalanges' files (one bone each: the spaces between them meshed as bone, as the seed's "
           "toes)\n",
           rep.nphalanx_toes, rep.nphalanx_toes > 1 ? "s" : "", rep.nphalanx_toes > 1 ? "their" : "its");
  if (!err && rep.ndropped && !quiet)
    printf("model: warning: %d phalanx file%s left out: %s: the surface is open, not manifold, not consistently oriented or "
           "has degenerate triangles (footfe check on a model naming it shows where)\n",
           rep.ndropped, rep.ndropped > 1 ? "s" : "", rep.dropped);
  if (!err && rep.nrerouted && !quiet)
    printf("model: %d fascia ends and load-region parts moved from the missing toes to their metatarsal heads\n",
           rep.nrerouted);
  if (!err && rep.nignored && !quiet)
    printf("model: not used (no bone of the template has their names): %s\n", rep.ignored);
  /* the model as written, read back and checked */
  if (!err) err = ff_foot_read(out, &back, &ctx);
  if (!err) {
    ff_foot_check_opts o;
    ff_foot_check_opts_default(&o);
    o.tolerate_self_crossing = tolerate;
    o.problem = on_problem;
    ff_foot_check_report cr;
    err = ff_foot_check(&back, &o, &cr, &ctx);
    if (!err) {
      printf("%s: %d error%s, %d warning%s (footfe check)\n", out, cr.nerror, cr.nerror == 1 ? "" : "s", cr.nwarning,
             cr.nwarning == 1 ? "" : "s");
      if (cr.nerror) code = FF_EXIT_INPUT;
    }
  }
  if (!err) err = picture(&back, out, &ctx);
  if (err) code = ff_cli_report(&ctx, err);
  ff_foot_free(&t);
  ff_foot_free(&m);
  ff_foot_free(&back);
  return code;
}
