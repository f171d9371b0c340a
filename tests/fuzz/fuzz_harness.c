/* libFuzzer's entry point for every target (see fuzz_harness.h): the input goes to a temporary
 * file (on /dev/shm when there is one: the readers take a path, and a tmpfs write costs little
 * beside a parse), the target reads it, and any outcome but FF_OK or a clean FF_ERR_INPUT
 * aborts. */
#include "fuzz_harness.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char tmp_path[256];
static int tmp_fd = -1;

static void remove_tmp(void) {
  if (tmp_fd >= 0) unlink(tmp_path);
}

static void open_tmp(void) {
  const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  snprintf(tmp_path, sizeof(tmp_path), "%s/ff_fuzz_XXXXXX", dir);
  tmp_fd = mkstemp(tmp_path);
  if (tmp_fd < 0) {
    perror("ff_fuzz: mkstemp");
    abort();
  }
  atexit(remove_tmp);
}

int ff_fuzz_outcome_ok(const char *path, int err, const ff_ctx *ctx, char *why, size_t n) {
  if (err == FF_OK) return 1;
  if (err != FF_ERR_INPUT) {
    snprintf(why, n, "error code %d (not FF_OK or FF_ERR_INPUT) from %s:%d: %s", err, ctx->err_src ? ctx->err_src : "?",
             ctx->err_line, ctx->err_msg);
    return 0;
  }
  size_t len = strlen(path);
  if (strncmp(ctx->err_msg, path, len) != 0 || ctx->err_msg[len] != ':') {
    snprintf(why, n, "FF_ERR_INPUT whose message does not begin with '%s:' (from %s:%d): %s", path,
             ctx->err_src ? ctx->err_src : "?", ctx->err_line, ctx->err_msg);
    return 0;
  }
  return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (tmp_fd < 0) open_tmp();
  if (ftruncate(tmp_fd, 0) != 0 || pwrite(tmp_fd, data, size, 0) != (ssize_t)size) {
    perror("ff_fuzz: writing the input");
    abort();
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int err = ff_fuzz_read(tmp_path, &ctx);
  char why[2600];
  if (!ff_fuzz_outcome_ok(tmp_path, err, &ctx, why, sizeof(why))) {
    fprintf(stderr, "ff_fuzz: %s\n", why);
    abort();
  }
  return 0;
}
