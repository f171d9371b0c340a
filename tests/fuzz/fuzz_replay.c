/* The default-suite side of a fuzz target (see fuzz_harness.h): every file in the directory
 * given as the argument (tests/fuzz/found/<target>/, the inputs the fuzzer once crashed on) is
 * read by the target and must give a clean FF_ERR_INPUT. Skipped (77) when the directory holds
 * no input. */
#include "fuzz_harness.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  DIR *d = opendir(argv[1]);
  if (!d) {
    printf("%s: no such directory: no inputs to replay, skipped\n", argv[1]);
    return 77;
  }
  int n = 0, fails = 0;
  struct dirent *de;
  while ((de = readdir(d))) {
    if (de->d_name[0] == '.') continue;
    char path[4096], why[2600];
    snprintf(path, sizeof(path), "%s/%s", argv[1], de->d_name);
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    int err = ff_fuzz_read(path, &ctx);
    n++;
    if (err != FF_ERR_INPUT) {
      fprintf(stderr, "%s: expected FF_ERR_INPUT, got %d: %s\n", de->d_name, err, ctx.err_msg);
      fails++;
    } else if (!ff_fuzz_outcome_ok(path, err, &ctx, why, sizeof(why))) {
      fprintf(stderr, "%s: %s\n", de->d_name, why);
      fails++;
    }
  }
  closedir(d);
  if (n == 0) {
    printf("%s: empty: no inputs to replay, skipped\n", argv[1]);
    return 77;
  }
  if (fails) fprintf(stderr, "%d of %d inputs failed\n", fails, n);
  return fails ? 1 : 0;
}
