/* Every footfe run writes its stress sites (docs/sites.md): the standing case at h = 4 leaves
 * model_labels.json, sites.csv, sites_table4.csv, sites.md and the bone pictures beside
 * result.vtu; footfe sites on that directory writes the same sites.csv (but for the comment
 * naming the directory), so the run's sites are what the command computes from the files; the
 * talus, under the ankle load, has an elevated site at the talar trochlea (AJL); standing has no
 * Table 4 rows; and footfe compare of the result with itself shows no change. Solves the foot
 * (a few minutes on 2 cores), hence slow.
 * ctest-label: slow
 * ctest-timeout: 3600 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* The text after the first line. */
static const char *after_first_line(const char *s) {
  const char *p = s ? strchr(s, '\n') : NULL;
  return p ? p + 1 : "";
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE"), *src = getenv("FF_SOURCE_DIR");
  if (!exe) {
    printf("skipped: FF_FOOTFE not set\n");
    return 77;
  }
  if (!src) src = FF_SOURCE_DIR;
  char cmd[8192], err[8192];
  tu_run("rm -rf run_sites_out");
  snprintf(cmd, sizeof(cmd), "'%s' run '%s/cases/standing.yaml' -o run_sites_out/run --h 4 --quiet", exe, src);
  int rc = tu_run_capture(cmd, "run_sites_err.txt", err, sizeof(err));
  if (rc != 0) {
    fprintf(stderr, "footfe run: exit %d: %s\n", rc, err);
    return 1;
  }
  static const char *const files[] = {"model_labels.json", "sites.csv", "sites_table4.csv", "sites.md",
                                      "sites_talus.png", "sites_calcaneus.png"};
  char path[512];
  for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
    snprintf(path, sizeof(path), "run_sites_out/run/%s", files[i]);
    CHECK(tu_exists(path), "footfe run did not write %s", files[i]);
  }
  snprintf(cmd, sizeof(cmd), "'%s' sites run_sites_out/run -o run_sites_out/again --quiet", exe);
  CHECK(tu_run_capture(cmd, "run_sites_err.txt", err, sizeof(err)) == 0, "footfe sites: %s", err);
  char *a = tu_slurp("run_sites_out/run/sites.csv", NULL), *b = tu_slurp("run_sites_out/again/sites.csv", NULL);
  CHECK(a && b && !strcmp(after_first_line(a), after_first_line(b)),
        "footfe sites gives another sites.csv than the run");
  CHECK(a && strstr(a, ",talus,") && strstr(a, "talar trochlea (AJL)"), "no talus site at the talar trochlea");
  /* an elevated talus site attached at the trochlea */
  int found = 0;
  for (const char *p = a; p && (p = strstr(p, ",talus,")) != NULL; p++) {
    const char *eol = strchr(p, '\n');
    char line[1024];
    size_t n = eol ? (size_t)(eol - p) : strlen(p);
    if (n >= sizeof(line)) n = sizeof(line) - 1;
    memcpy(line, p, n);
    line[n] = '\0';
    int elevated = -1;
    char aspect[32];
    if (sscanf(line, ",talus,%31[^,],%d,", aspect, &elevated) == 2 && elevated == 1 &&
        strstr(line, ",talar trochlea (AJL),"))
      found = 1;
  }
  CHECK(found, "no elevated talus site with the AJL attachment");
  free(a);
  free(b);
  char *md = tu_slurp("run_sites_out/run/sites.md", NULL);
  CHECK(md && strstr(md, "No Table 4 rows for this case"), "sites.md of standing lacks 'No Table 4 rows'");
  free(md);
  snprintf(cmd, sizeof(cmd), "'%s' compare run_sites_out/run run_sites_out/run -o run_sites_out/cmp --quiet", exe);
  CHECK(tu_run_capture(cmd, "run_sites_err.txt", err, sizeof(err)) == 0, "footfe compare: %s", err);
  md = tu_slurp("run_sites_out/cmp/compare.md", NULL);
  CHECK(md && strstr(md, "0 appear, 0 vanish, 0 move") && strstr(md, "bones 0.000 MPa"), "compare with itself changed");
  free(md);
  remove("run_sites_err.txt");
  if (!fails) tu_run("rm -rf run_sites_out");
  return fails ? 1 : 0;
}
