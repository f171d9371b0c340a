/* footfe compare BEFORE AFTER -o DIR: two footfe run results side by side (before and after a
 * surgery, or two resolutions): stresses and sites per bone, forces, plantar pressure, the
 * ground reaction and a difference field over the matched elements (docs/sites.md). Both inputs
 * are read and checked in full before DIR is made, so bad input writes nothing. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "footfe/sites.h"

static void usage_error(void) {
  fprintf(stderr, "footfe: error: usage: footfe compare BEFORE_DIR AFTER_DIR -o DIR [--quiet]\n");
}

int ff_cli_compare(int argc, char **argv) {
  const char *dirs[2] = {NULL, NULL};
  ff_cli_common cc = {0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = ff_cli_common_option(argc, argv, &i, &cc);
    if (k < 0) return FF_EXIT_INPUT;
    if (k > 0) continue;
    if (ff_cli_positional("compare", dirs[0] ? "AFTER directory" : "BEFORE directory", a,
                          dirs[0] ? &dirs[1] : &dirs[0]))
      return FF_EXIT_INPUT;
  }
  if (!dirs[0] || !dirs[1] || !cc.outdir) {
    usage_error();
    return FF_EXIT_INPUT;
  }
  int quiet = cc.quiet;
  ff_ctx ctx;
  ff_cli_ctx_init(&ctx, &quiet, cc.nthreads);
  int err = FF_OK;
  ff_result_dir r[2];
  ff_sites s[2];
  ff_compare c;
  ff_compare_init(&c);
  for (int k = 0; k < 2; k++) ff_result_dir_init(&r[k]), ff_sites_init(&s[k]);
  for (int k = 0; k < 2; k++) {
    FF_TRY(ff_result_dir_read(dirs[k], &r[k], &ctx));
    FF_TRY(ff_sites_compute(&r[k], NULL, &s[k], &ctx));
  }
  FF_TRY(ff_compare_compute(&r[0], &s[0], &r[1], &s[1], &c, &ctx));
  FF_TRY(ff_cli_mkdirs(cc.outdir, &ctx));
  FF_TRY(ff_compare_write(cc.outdir, &r[0], &s[0], &r[1], &s[1], &c, &ctx));
  {
    int n[4] = {0};
    for (int i = 0; i < c.nsite; i++) n[c.site[i].change]++;
    ff_log(
        &ctx, FF_LOG_INFO,
        "compare: %d of %d elements matched (tolerance %.2f mm), largest |change| of bone von Mises %.3f MPa; sites: "
        "%d appear, %d vanish, %d move; in %s/compare.md",
        c.nmatched, r[1].nhex, c.tol, c.max_abs_delta, n[FF_SITE_APPEARS], n[FF_SITE_VANISHES], n[FF_SITE_MOVES],
        cc.outdir);
  }
cleanup:
  ff_compare_free(&c);
  for (int k = 0; k < 2; k++) ff_sites_free(&s[k]), ff_result_dir_free(&r[k]);
  return err ? ff_cli_report(&ctx, err) : FF_EXIT_OK;
}
