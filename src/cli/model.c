/* footfe model BONES_DIR -o MODEL.yaml: a complete model file for a folder of a user's bone
 * surfaces, from the bundled template (docs/foot_model.md, "A model for your own bones"), then
 * checked as footfe check would. Exit 0 if the written model has no error. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli.h"
#include "footfe/foot.h"

static void on_problem(void *data, int error, const char *line) {
  (void)data;
  (void)error;
  printf("%s\n", line);
}

int ff_cli_model(int argc, char **argv) {
  const char *dir = NULL, *out = NULL, *tmpl = NULL;
  double scale = 1.0;
  int quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v;
    if (!strcmp(a, "-o") || !strcmp(a, "--template") || !strcmp(a, "--scale")) {
      if (!(v = ff_cli_value(argc, argv, &i))) return FF_EXIT_INPUT;
      if (!strcmp(a, "-o")) out = v;
      else if (!strcmp(a, "--template")) tmpl = v;
      else if (ff_cli_parse_double(a, v, 1e-9, 1e9, 1, &scale)) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      quiet = 1;
    } else if (ff_cli_positional("model", "bone folder", a, &dir)) {
      return FF_EXIT_INPUT;
    }
  }
  if (!dir || !out) {
    fprintf(stderr, "footfe: error: usage: footfe model BONES_DIR -o MODEL.yaml [--template meshes/foot.yaml] [--scale S] "
                    "[--quiet]\n");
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
  if (!err) err = ff_foot_map(&t, dir, scale, &m, &rep, &ctx);
  if (!err) {
    char comment[12000];
    snprintf(comment, sizeof(comment),
             "# footfe foot model for the bones in %s, written by footfe model from the template %s.\n"
             "# %d bones found%s%s%s; %d attachment points moved onto them (mean %.2f mm, at most %.2f mm by the last\n"
             "# step onto the bone); the foot %.3f times the template's size%s. Schema: docs/foot_model.md.\n",
             dir, tmpl, rep.nbone, rep.nmissing ? " (missing, with what hung on them: " : "", rep.nmissing ? rep.missing : "",
             rep.nmissing ? ")" : "", rep.npoints, rep.mean_move, rep.max_move, rep.foot_scale,
             rep.alignment.mirrored ? "; a left foot, mirrored into a right one" : "");
    err = ff_foot_write(&m, out, comment, &ctx);
  }
  if (!err && !quiet)
    printf("model: %s: %d bones%s%s%s, %d attachment points moved onto them (mean %.2f mm, at most %.2f mm: %s), foot %.3f x "
           "the template%s; calcaneus %.1f deg, first metatarsal declination %.1f deg\n",
           out, rep.nbone, rep.nmissing ? " (no file for " : "", rep.nmissing ? rep.missing : "", rep.nmissing ? ")" : "",
           rep.npoints, rep.mean_move, rep.max_move, rep.worst[0] ? rep.worst : "-", rep.foot_scale,
           rep.alignment.mirrored ? ", a left foot mirrored" : "", rep.alignment.calcaneal_pitch_deg,
           rep.alignment.mt1_declination_deg);
  if (!err && rep.nignored && !quiet)
    printf("model: not used (no bone of the template has their names): %s\n", rep.ignored);
  /* the model as written, read back and checked */
  if (!err) err = ff_foot_read(out, &back, &ctx);
  if (!err) {
    ff_foot_check_opts o;
    ff_foot_check_opts_default(&o);
    o.problem = on_problem;
    ff_foot_check_report cr;
    err = ff_foot_check(&back, &o, &cr, &ctx);
    if (!err) {
      printf("%s: %d error%s, %d warning%s (footfe check)\n", out, cr.nerror, cr.nerror == 1 ? "" : "s", cr.nwarning,
             cr.nwarning == 1 ? "" : "s");
      if (cr.nerror) code = FF_EXIT_INPUT;
    }
  }
  if (err) code = ff_cli_report(&ctx, err);
  ff_foot_free(&t);
  ff_foot_free(&m);
  ff_foot_free(&back);
  return code;
}
