/* ctest-label: verification */
/* The one-sample comparison of seed 001's Table 3 (../shared/spec/sip_validation.csv, read here,
 * not in the repository; skipped, 77, without it): for each of the 14 criteria the verdict of
 * ff_sip_compare(gefen_model, measured_mean, measured_sd, 36) matches the seed's column
 * gefen_significance (NS = no significant difference at 5 %), 11 of 14 NS as the seed says, and
 * the three the seed reports as P<0.01 have a two-sided p below 0.01. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"
#include "footfe/plantar.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static FILE *open_table(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  char path[2][1200];
  snprintf(path[0], sizeof(path[0]), "%s/../shared/spec/sip_validation.csv", src ? src : FF_SOURCE_DIR);
  snprintf(path[1], sizeof(path[1]), "/work/shared/spec/sip_validation.csv");
  for (int k = 0; k < 2; k++) {
    FILE *f = fopen(path[k], "r");
    if (f) return f;
  }
  return NULL;
}

int main(void) {
  FILE *f = open_table();
  if (!f) {
    printf("test_post_sip_table3: skipped: no ../shared/spec/sip_validation.csv\n");
    return 77;
  }
  char line[512];
  int rows = 0, ns = 0;
  while (fgets(line, sizeof(line), f)) {
    if (line[0] == '#' || strncmp(line, "parameter,", 10) == 0) continue;
    char par[32], sub[64], sig[32];
    double mean, sd, model;
    if (sscanf(line, "%31[^,],%63[^,],%lf,%lf,%lf,%31[^,\r\n]", par, sub, &mean, &sd, &model, sig) != 6) {
      CHECK(0, "cannot read the row '%s'", line);
      continue;
    }
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_sip_comparison c;
    if (ff_sip_compare(model, mean, sd, 36, &c, &ctx)) {
      CHECK(0, "%s %s: %s", par, sub, ctx.err_msg);
      continue;
    }
    int seed_ns = strcmp(sig, "NS") == 0;
    rows++, ns += !c.significant;
    CHECK(c.significant == !seed_ns, "%s %s: model %g vs %g (sd %g): %s, the seed says %s (t = %.3f, p = %.4f)", par, sub, model,
          mean, sd, c.significant ? "significant" : "NS", sig, c.t, c.p);
    if (strcmp(sig, "P<0.01") == 0) CHECK(c.p < 0.01, "%s %s: p = %.4f, the seed says P<0.01", par, sub, c.p);
  }
  fclose(f);
  CHECK(rows == 14 && ns == 11, "%d criteria, %d NS (the seed: 14 and 11)", rows, ns);
  return fails ? 1 : 0;
}
