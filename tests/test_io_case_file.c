/* Case files (docs/cases.md): the shipped cases read and check against the model and tendon
 * files with the values of seed 001's Tables 1 and 2; every tests/data/case/bad_*.yaml fails
 * with FF_ERR_INPUT and "<path>:<line>:<col>: <text>", the text given on its first line
 * ("# expect: TEXT"); a missing file is FF_ERR_IO. */
/* ctest-label: unit */
#include <ctype.h>
#include <dirent.h>

#include "ff_test_util.h"
#include "footfe/case.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Read the case and, if that succeeds, its model and tendon files and check it against them. */
static int read_and_check(const char *path, ff_case *c, ff_ctx *ctx) {
  ff_foot f;
  ff_tendons t;
  ff_foot_init(&f);
  ff_tendons_init(&t);
  int err = ff_case_read(path, c, ctx);
  if (!err) err = ff_foot_read(c->model, &f, ctx);
  if (!err && c->tendons) err = ff_tendons_read(c->tendons, &f, &t, ctx);
  if (!err) err = ff_case_check(c, &f, c->tendons ? &t : NULL, ctx);
  ff_tendons_free(&t);
  ff_foot_free(&f);
  return err;
}

static const ff_case_load *find_load(const ff_case *c, const char *name) {
  for (int i = 0; i < c->nload; i++)
    if (!strcmp(c->load[i].name, name)) return &c->load[i];
  return NULL;
}

static void shipped(void) {
  static const struct {
    const char *name;
    double incl, ankle, ajl;
    int toes_flat, nload;
  } want[] = {{"initial_contact", 15, 1.72, 675, 0, 7}, {"heel_strike", 9.5, -1.01, 1350, 0, 7},
              {"midstance", 0, 9.16, 2100, 0, 9},      {"forefoot_contact", -5.5, 14.51, 2550, 1, 10},
              {"push_off", -9.5, 14.24, 3000, 1, 8},    {"toe_off", -18, -1.92, 300, 1, 8}};
  for (size_t k = 0; k < sizeof(want) / sizeof(want[0]); k++) {
    char path[1024];
    snprintf(path, sizeof(path), "%s/cases/%s.yaml", FF_SOURCE_DIR, want[k].name);
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_case c;
    int err = read_and_check(path, &c, &ctx);
    CHECK(err == FF_OK, "%s: %s", path, ctx.err_msg);
    if (err) continue;
    CHECK(!strcmp(c.name, want[k].name), "%s: name %s", path, c.name);
    CHECK(c.inclination_deg == want[k].incl, "%s: inclination %g, Table 1 mid-range %g", path, c.inclination_deg,
          want[k].incl);
    CHECK(c.ankle_deg == want[k].ankle, "%s: ankle %g, tendons.yaml %g", path, c.ankle_deg, want[k].ankle);
    CHECK(c.toes_flat == want[k].toes_flat, "%s: toes_flat %d", path, c.toes_flat);
    CHECK(c.nload == want[k].nload, "%s: %d loads, expected %d", path, c.nload, want[k].nload);
    const ff_case_load *ajl = find_load(&c, "AJL");
    CHECK(ajl && ajl->force == want[k].ajl && ajl->direction == FF_DIRECTION_TIBIAL_AXIS && ajl->split == FF_SPLIT_AREA,
          "%s: AJL", path);
    /* At toe-off the shank carries the foot (docs/cases.md, "Toe-off"). */
    const unsigned hold = FF_HOLD_ROTATION | FF_HOLD_HORIZONTAL | (!strcmp(want[k].name, "toe_off") ? FF_HOLD_VERTICAL : 0u);
    CHECK(c.mu == 0.6 && c.hold_ankle == hold && c.body_weight == 600 && c.friction_tol == 0,
          "%s: ground, ankle hold, body weight", path);
    for (int i = 0; i < c.nload; i++)
      CHECK(c.load[i].source != NULL, "%s: load %s has no source", path, c.load[i].name);
    ff_case_free(&c);
  }
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void bad_files(void) {
  char dir[1024], *names[128];
  int n = 0;
  snprintf(dir, sizeof(dir), "%s/tests/data/case", FF_SOURCE_DIR);
  DIR *d = opendir(dir);
  CHECK(d != NULL, "cannot open %s", dir);
  if (!d) return;
  for (struct dirent *e; (e = readdir(d)) && n < 128;)
    if (!strncmp(e->d_name, "bad_", 4)) names[n++] = strdup(e->d_name);
  closedir(d);
  qsort(names, (size_t)n, sizeof(char *), cmp_str);
  CHECK(n >= 15, "only %d malformed cases (the issue asks for at least 15)", n);
  for (int i = 0; i < n; i++) {
    char path[2048], line[1024] = "";
    snprintf(path, sizeof(path), "%s/%s", dir, names[i]);
    FILE *fp = fopen(path, "r");
    if (!fp || !fgets(line, sizeof(line), fp) || strncmp(line, "# expect: ", 10)) {
      CHECK(0, "%s: no '# expect: ' first line", path);
      if (fp) fclose(fp);
      continue;
    }
    fclose(fp);
    line[strcspn(line, "\n")] = '\0';
    const char *want = line + 10;
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_case c;
    int err = read_and_check(path, &c, &ctx);
    ff_case_free(&c); /* also when the case read but its check failed */
    CHECK(err == FF_ERR_INPUT, "%s: error code %d, expected FF_ERR_INPUT (%s)", names[i], err, ctx.err_msg);
    /* "<path>:<line>:<col>: " first, then the text. */
    size_t pl = strlen(path);
    int ok_prefix = !strncmp(ctx.err_msg, path, pl) && ctx.err_msg[pl] == ':';
    const char *q = ctx.err_msg + pl + 1;
    int digits = 0;
    while (ok_prefix && isdigit((unsigned char)*q)) q++, digits++;
    ok_prefix = ok_prefix && digits > 0 && *q == ':';
    if (ok_prefix) {
      q++, digits = 0;
      while (isdigit((unsigned char)*q)) q++, digits++;
      ok_prefix = digits > 0 && *q == ':';
    }
    CHECK(ok_prefix, "%s: message without file:line:col: %s", names[i], ctx.err_msg);
    CHECK(strstr(ctx.err_msg, want) != NULL, "%s:\n  got      '%s'\n  expected '%s'", names[i], ctx.err_msg, want);
    if (getenv("FF_TEST_VERBOSE")) printf("%s\n", ctx.err_msg);
    free(names[i]);
  }
}

/* ground: friction_tol reaches the case (ff_contact_plane.friction_tol; the shipped cases leave
 * the default, 0). */
static void friction_tol(void) {
  char path[] = "/tmp/ff_case_ftol_XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0, "mkstemp");
  if (fd < 0) return;
  FILE *fp = fdopen(fd, "w");
  fprintf(fp,
          "format: footfe-case-1\nname: t\nmodel: %s/meshes/foot.yaml\ntendons: %s/meshes/tendons.yaml\n"
          "position: {inclination_deg: 0}\nground: {friction: 0.6, friction_tol: 0.005}\n"
          "loads:\n  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}\n",
          FF_SOURCE_DIR, FF_SOURCE_DIR);
  fclose(fp);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_case c;
  int err = ff_case_read(path, &c, &ctx);
  CHECK(err == FF_OK && c.friction_tol == 0.005, "friction_tol: error %d (%s), read %g", err, ctx.err_msg,
        err == FF_OK ? c.friction_tol : 0.0);
  if (err == FF_OK) ff_case_free(&c);
  remove(path);
}

int main(void) {
  shipped();
  bad_files();
  friction_tol();
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_case c;
  int err = ff_case_read("/nonexistent/case.yaml", &c, &ctx);
  CHECK(err == FF_ERR_IO, "a missing case file: error %d, expected FF_ERR_IO", err);
  return fails ? 1 : 0;
}
