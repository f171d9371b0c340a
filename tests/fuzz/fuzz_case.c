/* Fuzz target: the case-file reader ff_case_read (footfe-case-1, libyaml) and, for a case that
 * reads, its check against the default foot's model and tendon files (ff_case_check: regions,
 * tendons and pulleys named by the loads), with its surgery applied first (ff_surgery_apply edits
 * a fresh copy of the model, read again for each case that has one). The model and tendon files are read once, from
 * $FF_SOURCE_DIR (the ctest runs set it); without it only the reader is fuzzed. The case's own
 * 'model:' and 'tendons:' paths are never opened: the fuzzer would go looking for files. */
// fuzz-seeds: cases/*.yaml tests/data/case/*.yaml cases/surgery/*.yaml tests/data/surgery/*.yaml
// fuzz-dict: case.dict
#include <stdio.h>
#include <stdlib.h>

#include "footfe/case.h"
#include "fuzz_harness.h"

static ff_foot foot;
static ff_tendons tendons;
static int have_model = -1; /* -1 not tried, 0 absent, 1 read */

static void free_model(void) {
  ff_tendons_free(&tendons);
  ff_foot_free(&foot);
}

/* The default foot and its tendons, read on the first call; 0 if they cannot be had. */
static int load_model(void) {
  if (have_model >= 0) return have_model;
  have_model = 0;
  ff_foot_init(&foot);
  ff_tendons_init(&tendons);
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) return 0;
  char path[4096];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", src);
  int err = ff_foot_read(path, &foot, &ctx);
  snprintf(path, sizeof(path), "%s/meshes/tendons.yaml", src);
  if (!err) err = ff_tendons_read(path, &foot, &tendons, &ctx);
  if (err) {
    fprintf(stderr, "fuzz_case: the default model cannot be read (%s); fuzzing the reader alone\n", ctx.err_msg);
    free_model();
    return 0;
  }
  atexit(free_model);
  have_model = 1;
  return 1;
}

int ff_fuzz_read(const char *path, ff_ctx *ctx) {
  ff_case c;
  int err = ff_case_read(path, &c, ctx);
  if (!err && load_model()) {
    if (c.surgery.nop == 0) {
      err = ff_case_check(&c, &foot, &tendons, ctx);
    } else {
      ff_foot f;
      ff_tendons t;
      ff_foot_init(&f);
      ff_tendons_init(&t);
      err = ff_foot_read(foot.path, &f, ctx);
      if (!err) err = ff_tendons_read(tendons.path, &f, &t, ctx);
      if (!err) err = ff_surgery_apply(&c.surgery, &f, &t, &c, ctx);
      if (!err) err = ff_case_check(&c, &f, &t, ctx);
      ff_tendons_free(&t);
      ff_foot_free(&f);
    }
  }
  ff_case_free(&c);
  return err;
}
