/* footfe check MODEL.yaml: every check of a foot model file and its surfaces before meshing, all
 * problems at once, each at its line of the model file (docs/foot_model.md, "Checking a model").
 * Exit code 0 if there is no error (warnings allowed), 1 otherwise. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "footfe/foot.h"

static void on_problem(void *data, int error, const char *line) {
  (void)data;
  (void)error;
  printf("%s\n", line);
  fflush(stdout);
}

static void on_progress(void *data, const char *line) {
  const int *quiet = data;
  if (!*quiet) fprintf(stderr, "check: %s\n", line);
}

int ff_cli_check(int argc, char **argv) {
  const char *model = NULL;
  ff_cli_common cc = {0};
  double h = FF_MESH_DEFAULT_H;
  int tolerate = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v;
    int k = ff_cli_common_option(argc, argv, &i, &cc);
    if (k < 0) return FF_EXIT_INPUT;
    if (k > 0) continue;
    if (!strcmp(a, "--h")) {
      if (!(v = ff_cli_value(argc, argv, &i)) || ff_cli_parse_double(a, v, 0.05, 50, 0, &h)) return FF_EXIT_INPUT;
    } else if (!strcmp(a, "--tolerate-self-crossing")) {
      tolerate = 1;
    } else if (ff_cli_positional("check", "model file", a, &model)) {
      return FF_EXIT_INPUT;
    }
  }
  if (!model || cc.outdir) {
    fprintf(stderr, "footfe: error: usage: footfe check MODEL.yaml [--h H] [--tolerate-self-crossing] [--quiet]\n");
    return FF_EXIT_INPUT;
  }
  int quiet = cc.quiet;
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &quiet, cc.nthreads);
  ff_foot f;
  ff_foot_init(&f);
  int err = ff_foot_read(model, &f, &ctx), code = FF_EXIT_OK;
  if (err) {
    code = ff_cli_report(&ctx, err);
    ff_foot_free(&f);
    return code;
  }
  ff_foot_check_opts o;
  ff_foot_check_opts_default(&o);
  o.h = h;
  o.tolerate_self_crossing = tolerate;
  o.problem = on_problem;
  o.progress = on_progress;
  o.data = &quiet;
  ff_foot_check_report rep;
  err = ff_foot_check(&f, &o, &rep, &ctx);
  if (err) code = ff_cli_report(&ctx, err);
  else {
    printf("%s: %d error%s, %d warning%s; %d bones (%ld triangles), %d joint spaces measured (narrowest %.2f mm), %d "
           "attachment points; %.2f s\n",
           model, rep.nerror, rep.nerror == 1 ? "" : "s", rep.nwarning, rep.nwarning == 1 ? "" : "s", f.nbone,
           rep.ntriangles, rep.nart_checked, rep.min_gap, rep.nparts_checked, rep.seconds);
    code = rep.nerror ? FF_EXIT_INPUT : FF_EXIT_OK;
  }
  ff_foot_free(&f);
  return code;
}
