/* footfe stance --jobs: the subphases in processes of their own give the report of a run one after
 * the other. A cases folder of six subphases, two of them the standing case (which converges at
 * h = 4) and four that cannot be built (a load on a region the model lacks): with --jobs 2 and
 * with --jobs 1 the same stance.csv, column by column except the wall times and peak memories; the two standing
 * rows converged and equal to each other, the four others not run, each with its reason in the
 * report, and progress lines of the running ones (FOOTFE_PROGRESS_S=5); --resume takes the converged
 * subphases from an earlier run and solves again the one whose case changed; --jobs 2 starts the
 * heaviest first (push-off's broken case, given 900 N, before the others' 600); --jobs 0 and
 * --jobs 7 are errors naming the option. Exit code 2 (not all converged).
 * ctest-label: slow
 * ctest-timeout: 1800 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const char *const names[6] = {"initial_contact", "heel_strike", "midstance", "forefoot_contact", "push_off",
                                     "toe_off"};

/* stance.csv's data rows with the columns of the process's own measures (wall_s, peak_mb)
 * blanked. */
static void rows(const char *path, char out[6][2048]) {
  char text[65536];
  tu_read_text(path, text, sizeof(text));
  int wall = -1, mem = -1, r = 0;
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    if (line[0] == '#') continue;
    if (wall < 0) { /* the header: which column is wall_s */
      int col = 0;
      for (const char *c = line; *c; c++) {
        if (!strncmp(c, "wall_s", 6) && (c == line || c[-1] == ',')) wall = col;
        if (!strncmp(c, "peak_mb", 7) && (c == line || c[-1] == ',')) mem = col;
        col += *c == ',';
      }
      continue;
    }
    if (r >= 6) break;
    int col = 0;
    size_t m = 0;
    for (const char *c = line; *c && m + 1 < 2048; c++) {
      if (*c == ',') col++;
      if ((col == wall || col == mem) && *c != ',') continue;
      out[r][m++] = *c;
    }
    out[r++][m] = '\0';
  }
  for (; r < 6; r++) out[r][0] = '\0';
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  char tmp[256], cmd[8192], path[1024], text[65536];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_stance_jobs")) return 1;
  /* the cases: standing as initial contact and midstance, the rest broken */
  char src[1024], base[65536];
  snprintf(src, sizeof(src), "%s/cases/standing.yaml", FF_SOURCE_DIR);
  tu_read_text(src, base, sizeof(base));
  snprintf(cmd, sizeof(cmd), "mkdir -p '%s/cases/reference' && cp '%s'/cases/reference/*.csv '%s/cases/reference/'", tmp,
           FF_SOURCE_DIR, tmp);
  CHECK(tu_run(cmd) == 0, "cannot copy the reference tables");
  for (int k = 0; k < 6; k++) {
    char body[70000], *p = body;
    const int good = k == 0 || k == 2;
    /* the model, tendons and tissues of the source tree, by absolute paths */
    for (const char *c = base; *c;) {
      if (!strncmp(c, "../", 3)) {
        p += sprintf(p, "%s/", FF_SOURCE_DIR);
        c += 3;
      } else if (k == 4 && !strncmp(c, "force: 600", 10)) {
        p += sprintf(p, "force: 900");
        c += 10;
      } else if (!good && !strncmp(c, "region: AJL", 11)) {
        p += sprintf(p, "region: NOSUCH");
        c += 11;
      } else {
        *p++ = *c++;
      }
    }
    *p = '\0';
    snprintf(path, sizeof(path), "%s/cases/%s.yaml", tmp, names[k]);
    tu_write_text(path, body);
  }
  char csv[2][6][2048];
  for (int j = 0; j < 2; j++) {
    /* --jobs 2 with a progress line every 5 s (the default is 5 min) */
    snprintf(cmd, sizeof(cmd), "%s'%s' stance -o '%s/out%d' --h 4 --cases '%s/cases' --jobs %d > '%s/log%d' 2>&1",
             j ? "" : "FOOTFE_PROGRESS_S=5 ", exe, tmp, j, tmp, j ? 1 : 2, tmp, j);
    int rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/log%d", tmp, j);
    tu_read_text(path, text, sizeof(text));
    CHECK(rc == 2, "stance --jobs %d: exit %d, expected 2 (four subphases do not run)\n%s", j ? 1 : 2, rc, text);
    snprintf(path, sizeof(path), "%s/out%d/stance.csv", tmp, j);
    rows(path, csv[j]);
    snprintf(path, sizeof(path), "%s/out%d/stance_report.md", tmp, j);
    tu_read_text(path, text, sizeof(text));
    if (!j) {
      snprintf(path, sizeof(path), "%s/log0", tmp);
      tu_read_text(path, text, sizeof(text));
      CHECK(strstr(text, "stance: after ") && strstr(text, "midstance at load "),
            "stance --jobs 2: no progress line of the running subphases\n%s", text);
      const char *po = strstr(text, "stance: push_off started"), *ic = strstr(text, "stance: initial_contact started");
      CHECK(po && ic && po < ic, "stance --jobs 2: push-off (the heaviest) did not start first\n%s", text);
      snprintf(path, sizeof(path), "%s/out%d/stance_report.md", tmp, j);
      tu_read_text(path, text, sizeof(text));
    }
    CHECK(strstr(text, "NOSUCH") != NULL, "stance --jobs %d: the report does not give the broken cases' reason",
          j ? 1 : 2);
  }
  for (int k = 0; k < 6; k++) {
    CHECK(!strcmp(csv[0][k], csv[1][k]), "%s: --jobs 2 and --jobs 1 differ:\n  %s\n  %s", names[k], csv[0][k], csv[1][k]);
    const int good = k == 0 || k == 2;
    char want[64];
    snprintf(want, sizeof(want), "%s,", names[k]);
    const char *conv = strchr(strchr(csv[0][k], ',') ? strchr(csv[0][k], ',') + 1 : csv[0][k], ',');
    CHECK(!strncmp(csv[0][k], want, strlen(want)) && conv && conv[1] == (good ? '1' : '0'),
          "%s: row %s, expected converged %d", names[k], csv[0][k], good);
  }
  /* the two standing rows are the same solve */
  const char *a = strchr(csv[0][0], ','), *b = strchr(csv[0][2], ',');
  CHECK(a && b && !strcmp(a, b), "the two standing rows differ:\n  %s\n  %s", csv[0][0], csv[0][2]);
  /* --resume on out1 (--jobs 1's): the two standing subphases taken from it as they were (their
   * rows whole, wall time and memory included), the broken ones tried again; then with midstance's
   * case changed (a comment), midstance solved again and initial contact still taken. */
  char full[6][2048];
  snprintf(path, sizeof(path), "%s/out1/stance.csv", tmp);
  tu_read_text(path, text, sizeof(text));
  {
    int r = 0;
    for (char *line = strtok(text, "\n"); line && r < 6; line = strtok(NULL, "\n"))
      if (!strncmp(line, names[r], strlen(names[r])) && line[strlen(names[r])] == ',')
        snprintf(full[r++], sizeof(full[0]), "%s", line);
    CHECK(r == 6, "out1/stance.csv: %d subphase rows", r);
  }
  for (int j = 0; j < 2; j++) {
    if (j) {
      snprintf(path, sizeof(path), "%s/cases/midstance.yaml", tmp);
      tu_read_text(path, text, sizeof(text));
      strcat(text, "# changed after the first run\n");
      tu_write_text(path, text);
    }
    snprintf(cmd, sizeof(cmd), "'%s' stance -o '%s/out1' --h 4 --cases '%s/cases' --jobs 2 --resume > '%s/resume%d' 2>&1",
             exe, tmp, tmp, tmp, j);
    const double t0 = tu_wtime();
    int rc = tu_run(cmd);
    const double dt = tu_wtime() - t0;
    char log[65536];
    snprintf(path, sizeof(path), "%s/resume%d", tmp, j);
    tu_read_text(path, log, sizeof(log));
    CHECK(rc == 2, "stance --resume (%d): exit %d, expected 2\n%s", j, rc, log);
    CHECK(strstr(log, "initial_contact converged in an earlier run") != NULL,
          "stance --resume (%d): initial contact was not taken from the earlier run\n%s", j, log);
    const int taken = strstr(log, "midstance converged in an earlier run") != NULL;
    CHECK(taken == !j, "stance --resume (%d): midstance %s\n%s", j, j ? "taken although its case changed" : "not taken",
          log);
    CHECK(!strstr(log, "heel_strike converged in an earlier run"), "stance --resume: a subphase that failed was taken");
    snprintf(path, sizeof(path), "%s/out1/stance.csv", tmp);
    tu_read_text(path, text, sizeof(text));
    for (int k = 0; k < 3; k += 2)
      if (!(j && k == 2))
        CHECK(strstr(text, full[k]) != NULL, "stance --resume (%d): %s's row is not the earlier run's:\n%s\n%s", j,
              names[k], full[k], text);
    if (!j) CHECK(dt < 30, "stance --resume with nothing to solve took %.1f s", dt);
    snprintf(path, sizeof(path), "%s/out1/stance_report.md", tmp);
    tu_read_text(path, text, sizeof(text));
    CHECK(strstr(text, "taken from an earlier run") != NULL, "stance --resume (%d): the report does not say so", j);
  }
  /* out1/stance.csv after midstance solved again: the same rows as --jobs 1's */
  snprintf(path, sizeof(path), "%s/out1/stance.csv", tmp);
  rows(path, csv[0]);
  for (int k = 0; k < 6; k++)
    CHECK(!strcmp(csv[0][k], csv[1][k]), "%s: after --resume the row differs:\n  %s\n  %s", names[k], csv[0][k],
          csv[1][k]);
  for (int j = 0; j < 2; j++) {
    snprintf(cmd, sizeof(cmd), "'%s' stance -o '%s/bad' --jobs %d > '%s/bad.log' 2>&1", exe, tmp, j ? 7 : 0, tmp);
    int rc = tu_run(cmd);
    snprintf(path, sizeof(path), "%s/bad.log", tmp);
    tu_read_text(path, text, sizeof(text));
    CHECK(rc == 1 && strstr(text, "--jobs"), "stance --jobs %d: exit %d, expected 1 naming the option\n%s", j ? 7 : 0,
          rc, text);
  }
  if (!fails)
    printf("stance --jobs 2 and --jobs 1: the same six rows; standing converged twice alike, four not run; --resume took "
           "the converged ones and solved the changed one again\n");
  if (!fails && !getenv("FF_TEST_KEEP")) tu_rmrf(tmp);
  else printf("kept %s\n", tmp);
  return fails ? 1 : 0;
}
