/* footfe sites and footfe compare on bad input (docs/sites.md, "Bad input"): a missing directory
 * or file, garbled or truncated files, a result of an older layout or another run's labels, a
 * bad Table 4, bad options: each exit code 1 with a message naming the problem, and nothing
 * written (no sites or compare files, no temporaries, no output directory). The good path on the
 * same synthetic result writes the files, and a result compared with itself shows no change.
 * ctest-label: unit */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ff_test_sites.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const char *exe;

/* Files in dir whose name starts with one of the output prefixes or holds ".tmp-". */
static int outputs_in(const char *dir) {
  char cmd[1024], buf[4096];
  snprintf(cmd, sizeof(cmd),
           "ls -a '%s' 2>/dev/null | grep -E '^(sites|compare|difference|before_|after_)|\\.tmp-' > bad_ls.txt", dir);
  tu_run(cmd);
  size_t n = tu_read_text("bad_ls.txt", buf, sizeof(buf));
  remove("bad_ls.txt");
  return n > 0;
}

static void expect_fail(const char *what, const char *args, const char *want, const char *clean_dir) {
  char cmd[4096], err[8192];
  snprintf(cmd, sizeof(cmd), "'%s' %s", exe, args);
  int rc = tu_run_capture(cmd, "bad_err.txt", err, sizeof(err));
  CHECK(rc == 1, "%s: exit %d, expected 1 (%s)", what, rc, err);
  CHECK(strstr(err, want) != NULL, "%s: message '%s' lacks '%s'", what, err, want);
  if (clean_dir) CHECK(!outputs_in(clean_dir), "%s: output left in %s", what, clean_dir);
  remove("bad_err.txt");
}

static void copy_dir(const char *from, const char *to) {
  char cmd[1024];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s' && cp -r '%s' '%s'", to, from, to);
  tu_run(cmd);
}

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

/* Replace the first `from` in a file by `to`. */
static void edit(const char *path, const char *from, const char *to) {
  size_t n;
  char *t = tu_slurp(path, &n);
  char *p = t ? strstr(t, from) : NULL;
  if (!p) {
    CHECK(0, "edit %s: '%s' not found", path, from);
    free(t);
    return;
  }
  FILE *f = fopen(path, "wb");
  fwrite(t, 1, (size_t)(p - t), f);
  fputs(to, f);
  fputs(p + strlen(from), f);
  fclose(f);
  free(t);
}

int main(void) {
  exe = getenv("FF_FOOTFE");
  if (!exe) {
    printf("skipped: FF_FOOTFE (the footfe program) not set\n");
    return 77;
  }
  tu_run("rm -rf bad_sites && mkdir -p bad_sites/good");
  ts_spec sp;
  ts_spec_default(&sp);
  sp.nbox = 3;
  sp.box[0] = (ts_box){"calcaneus", {0, 0, 0}, {20, 10, 4}};
  sp.box[1] = (ts_box){NULL, {0, 0, -6}, {20, 10, 3}};
  sp.box[2] = (ts_box){"talus", {10, 2, 10}, {8, 6, 4}};
  sp.rod = 1, sp.rod_force = 5;
  sp.name = "standing";
  ff_result_dir r;
  if (ts_build(&sp, &r) || ts_write("bad_sites/good", &r)) return 1;
  ff_result_dir_free(&r);

  /* The good path first. */
  char cmd[4096], err[8192];
  snprintf(cmd, sizeof(cmd), "'%s' sites bad_sites/good -o bad_sites/out --quiet", exe);
  CHECK(tu_run_capture(cmd, "bad_err.txt", err, sizeof(err)) == 0, "good sites: %s", err);
  char *csv = tu_slurp("bad_sites/out/sites.csv", NULL), *md = tu_slurp("bad_sites/out/sites.md", NULL);
  CHECK(csv && strstr(csv, "rank,bone,aspect,elevated,robust_von_mises_mpa,max_von_mises_mpa,x_mm"),
        "sites.csv header");
  CHECK(md && strstr(md, "No Table 4 rows for this case"), "sites.md of a standing case lacks 'No Table 4 rows'");
  CHECK(tu_exists("bad_sites/out/sites_calcaneus.png") && tu_exists("bad_sites/out/sites_table4.csv"),
        "sites pictures or sites_table4.csv missing");
  free(csv);
  free(md);
  snprintf(cmd, sizeof(cmd), "'%s' compare bad_sites/good bad_sites/good -o bad_sites/cmp --quiet", exe);
  CHECK(tu_run_capture(cmd, "bad_err.txt", err, sizeof(err)) == 0, "good compare: %s", err);
  md = tu_slurp("bad_sites/cmp/compare.md", NULL);
  CHECK(md && strstr(md, "0 appear, 0 vanish, 0 move") && strstr(md, "largest |change| of element von Mises on the "
                                                                      "bones 0.000 MPa"),
        "compare of a result with itself shows changes");
  free(md);

  /* Bad input. */
  expect_fail("no arguments", "sites", "usage: footfe sites", NULL);
  expect_fail("unknown option", "sites bad_sites/good --frobnicate", "unknown option '--frobnicate'", "bad_sites/good");
  expect_fail("missing directory", "sites bad_sites/nothing -o bad_sites/o1", "no such result directory", NULL);
  CHECK(!tu_exists("bad_sites/o1"), "missing directory: the output directory was made");
  expect_fail("a file, not a directory", "sites bad_sites/good/summary.json", "not a directory", NULL);
  static const char *const need[3] = {"summary.json", "model_labels.json", "result.vtu"};
  for (int k = 0; k < 3; k++) {
    copy_dir("bad_sites/good", "bad_sites/d");
    char p[256], want[128], args[512];
    snprintf(p, sizeof(p), "bad_sites/d/%s", need[k]);
    remove(p);
    snprintf(want, sizeof(want), "no %s", need[k]);
    snprintf(args, sizeof(args), "sites bad_sites/d");
    expect_fail(need[k], args, want, "bad_sites/d");
  }
  copy_dir("bad_sites/good", "bad_sites/d");
  put("bad_sites/d/summary.json", "{\"footfe_version\": \"0.1.0\", \"name\": ");
  expect_fail("garbled summary", "sites bad_sites/d", "summary.json: not a JSON object", "bad_sites/d");
  put("bad_sites/d/summary.json", "{\"converged\": true, \"footfe_version\": \"0.1.0\"}");
  expect_fail("a solve summary", "sites bad_sites/d", "no case 'name'", "bad_sites/d");
  copy_dir("bad_sites/good", "bad_sites/d");
  edit("bad_sites/d/model_labels.json", "footfe-labels-1", "footfe-labels-0");
  expect_fail("older labels", "sites bad_sites/d", "format 'footfe-labels-0'", "bad_sites/d");
  copy_dir("bad_sites/good", "bad_sites/d");
  edit("bad_sites/d/model_labels.json", "\"nodes\":", "\"nodes\":1");
  expect_fail("labels of another run", "sites bad_sites/d", "files of different runs", "bad_sites/d");
  copy_dir("bad_sites/good", "bad_sites/d");
  put("bad_sites/d/model_labels.json", "[1, 2");
  expect_fail("garbled labels", "sites bad_sites/d", "model_labels.json: not a JSON object", "bad_sites/d");
  copy_dir("bad_sites/good", "bad_sites/d");
  tu_run("head -c 3000 bad_sites/good/result.vtu > bad_sites/d/result.vtu");
  expect_fail("truncated result.vtu", "sites bad_sites/d", "result.vtu", "bad_sites/d");
  copy_dir("bad_sites/good", "bad_sites/d");
  edit("bad_sites/d/result.vtu", "Name=\"bone\"", "Name=\"bones\"");
  expect_fail("result.vtu without bone labels", "sites bad_sites/d", "no cell array 'bone'", "bad_sites/d");
  copy_dir("bad_sites/good", "bad_sites/d");
  put("bad_sites/t4.csv", "subphase,bone,aspect,max_von_mises_mpa\nmidstance,talus,Q,1\n");
  expect_fail("bad Table 4", "sites bad_sites/d --table4 bad_sites/t4.csv", "t4.csv:2: aspect 'Q'", "bad_sites/d");
  expect_fail("missing Table 4", "sites bad_sites/d --table4 bad_sites/none.csv", "none.csv: cannot open",
              "bad_sites/d");
  expect_fail("compare without -o", "compare bad_sites/good bad_sites/good", "usage: footfe compare", NULL);
  expect_fail("compare, one directory", "compare bad_sites/good -o bad_sites/c1", "usage: footfe compare", NULL);
  expect_fail("compare, missing AFTER", "compare bad_sites/good bad_sites/nothing -o bad_sites/c2",
              "no such result directory", NULL);
  CHECK(!tu_exists("bad_sites/c2"), "compare, missing AFTER: the output directory was made");
  edit("bad_sites/d/model_labels.json", "footfe-labels-1", "footfe-labels-9");
  expect_fail("compare, incompatible version", "compare bad_sites/good bad_sites/d -o bad_sites/c3",
              "format 'footfe-labels-9'", NULL);
  CHECK(!tu_exists("bad_sites/c3"), "compare, incompatible: the output directory was made");
  /* Two results of different models (no bone in common). */
  ts_spec other;
  ts_spec_default(&other);
  other.nbox = 1;
  other.box[0] = (ts_box){"femur", {0, 0, 0}, {4, 4, 4}};
  tu_run("mkdir -p bad_sites/other");
  if (ts_build(&other, &r) || ts_write("bad_sites/other", &r)) return 1;
  ff_result_dir_free(&r);
  expect_fail("compare, unrelated models", "compare bad_sites/good bad_sites/other -o bad_sites/c4", "share no bone",
              NULL);
  CHECK(!tu_exists("bad_sites/c4"), "compare, unrelated: the output directory was made");
  expect_fail("compare, an existing file as -o", "compare bad_sites/good bad_sites/good -o bad_sites/t4.csv",
              "is not a directory", NULL);
  if (!fails) tu_run("rm -rf bad_sites");
  return fails ? 1 : 0;
}
