/* ctest-label: unit */
/* The model-file and tissue readers (src/foot/foot_file.c): the shipped meshes/foot.yaml parses
 * with 17 bones, 22 articulations, 43 bundles, 240 rods, the 15 load regions and 12 plantar
 * regions, bone files resolved against the yaml's directory; materials/tissues.yaml gives the
 * five tissues with their laws, the default materials and landmarks; a small valid file checks
 * every optional field (a material renamed, landmarks given and absent); each malformed
 * file of tests/data/model/bad_*.yaml and tissues_*.yaml is FF_ERR_INPUT with the message
 * "<file>:<line>:<col>: <text>" given on its first line ("# expect: LINE:COL: TEXT"). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/foot.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static int cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void check_shipped(const char *src) {
  char path[2100];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot f;
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", src);
  int err = ff_foot_read(path, &f, &ctx);
  CHECK(err == FF_OK, "%s: %s", path, ctx.err_msg);
  if (err) return;
  CHECK(f.nbone == 17, "%d bones", f.nbone);
  CHECK(f.nart == 22, "%d articulations", f.nart);
  CHECK(f.nlig == 43, "%d ligament bundles", f.nlig);
  CHECK(ff_foot_nrods(&f) == 240, "%d rods", ff_foot_nrods(&f));
  CHECK(f.nregion == 15, "%d load regions", f.nregion);
  CHECK(f.nplantar == 12, "%d plantar regions", f.nplantar);
  CHECK(f.fat.ncover == 13 && f.fat.has_x_range && fabs(f.fat.side_margin - 10.0) < 1e-12, "fat pad");
  CHECK(f.pos.nmtp == 5 && f.pos.ankle.set && f.pos.heel_pivot.set && f.pos.forefoot_pivot.set, "positioning");
  int c = ff_foot_find_bone(&f, "calcaneus");
  char want[1100];
  snprintf(want, sizeof(want), "%s/meshes/calcaneus.obj", src);
  CHECK(c == 0 && !strcmp(f.bone[c].file, want), "calcaneus file '%s'", c >= 0 ? f.bone[c].file : "?");
  int nf = 0, lps = -1;
  for (int i = 0; i < f.nlig; i++) {
    nf += f.lig[i].fascia;
    if (f.lig[i].fascia) CHECK(f.lig[i].law == FF_LAW_PLANTAR_FASCIA, "%s: fascia without the fascia law", f.lig[i].name);
    if (!strcmp(f.lig[i].name, "long_plantar_superficial")) lps = i;
  }
  CHECK(nf == 5, "%d fascia bundles", nf);
  CHECK(lps >= 0 && f.lig[lps].to.npart == 3 && f.lig[lps].rods == 12, "long_plantar_superficial");
  int tp = ff_foot_find_region(&f, "TP");
  CHECK(tp >= 0 && f.region[tp].npart == 7, "TP region");
  if (tp >= 0) {
    double w = 0;
    for (int k = 0; k < f.region[tp].npart; k++) w += f.region[tp].part[k].weight;
    CHECK(fabs(w - 1.0) < 1e-9, "TP weights sum to %.12g", w);
  }
  for (int k = 0; k < FF_FOOT_NMAT; k++)
    CHECK(f.material[k].name && !strcmp(f.material[k].name, ff_foot_material_key[k]), "material of %s: %s",
          ff_foot_material_key[k], f.material[k].name ? f.material[k].name : "(none)");
  const ff_foot_landmarks *L = &f.landmarks;
  CHECK(L->heel == ff_foot_find_bone(&f, "calcaneus") && L->talus == ff_foot_find_bone(&f, "talus") &&
            L->navicular == ff_foot_find_bone(&f, "navicular") && L->hallux == ff_foot_find_bone(&f, "toe_1") &&
            L->metatarsal[0] == ff_foot_find_bone(&f, "metatarsal_1") &&
            L->metatarsal[4] == ff_foot_find_bone(&f, "metatarsal_5") && L->heel >= 0,
        "landmarks");
  int ajl = ff_foot_find_region(&f, "AJL");
  CHECK(ajl >= 0 && f.region[ajl].part[0].bone == ff_foot_find_bone(&f, "talus") &&
            fabs(f.region[ajl].part[0].radius - 14.0) < 1e-12,
        "AJL region");
  ff_foot_free(&f);

  ff_tissues t;
  snprintf(path, sizeof(path), "%s/materials/tissues.yaml", src);
  err = ff_tissues_read(path, &t, &ctx);
  CHECK(err == FF_OK, "%s: %s", path, ctx.err_msg);
  if (err) return;
  CHECK(t.n == 5, "%d tissues", t.n);
  const char *names[] = {"bone", "cartilage", "fat_pad", "ligament", "plantar_fascia"};
  const char *laws[] = {"neo_hookean", "neo_hookean", "fat_pad", "ligament_cubic", "ligament_cubic"};
  for (int i = 0; i < 5; i++) {
    int k = ff_tissues_find(&t, names[i]);
    CHECK(k >= 0 && !strcmp(t.item[k].law, laws[i]), "tissue %s", names[i]);
  }
  int pf = ff_tissues_find(&t, "plantar_fascia");
  CHECK(pf >= 0 && fabs(t.item[pf].scale - 0.70) < 1e-12, "plantar fascia scale");
  double E = 0;
  int b = ff_tissues_find(&t, "bone");
  CHECK(b >= 0 && ff_params_find(&t.item[b].params, "E", &E) && E == 7300, "bone E = %g", E);
  ff_tissues_free(&t);
}

static void check_small(const char *dir) {
  char path[2100];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot f;
  snprintf(path, sizeof(path), "%s/good_small.yaml", dir);
  int err = ff_foot_read(path, &f, &ctx);
  CHECK(err == FF_OK, "%s: %s", path, ctx.err_msg);
  if (err) return;
  char want[1100];
  snprintf(want, sizeof(want), "%s/sub/a.obj", dir);
  CHECK(f.nbone == 2 && !strcmp(f.bone[0].file, want) && !strcmp(f.bone[1].file, "/abs/b.stl"), "files %s %s",
        f.bone[0].file, f.bone[1].file);
  snprintf(want, sizeof(want), "%s/b_distal.stl", dir);
  CHECK(f.bone[0].nmore == 0 && f.bone[1].nmore == 1 && !strcmp(f.bone[1].more[0], want),
        "bone b of two files: %d more, '%s'", f.bone[1].nmore, f.bone[1].nmore ? f.bone[1].more[0] : "");
  CHECK(f.bone[0].scale == 1000 && f.bone[0].has_transform && f.bone[0].transform[3] == 5 && !f.bone[1].has_transform,
        "scale / transform");
  CHECK(f.nart == 1 && f.art[0] == 0 && f.art[1] == 1, "articulation");
  CHECK(f.fat.ncover == 1 && f.fat.cover[0].aspect == FF_ASPECT_PLANTAR_HEAD && f.fat.x_range[1] == 10 &&
            f.fat.side_margin == 10.0 && f.fat.ground_z == 0.0,
        "fat pad");
  CHECK(f.nlig == 1 && f.lig[0].to.npart == 2 && f.lig[0].to.part[1].weight == 3 && f.lig[0].to.part[0].weight == 1 &&
            f.lig[0].law == FF_LAW_PLANTAR_FASCIA && f.lig[0].fascia && f.lig[0].rods == 4,
        "ligament");
  CHECK(f.nregion == 1 && f.region[0].npart == 2 && f.region[0].part[1].bone == 0 && f.region[0].part[0].radius == 4.5,
        "region");
  CHECK(f.nplantar == 1 && f.plantar[0].y[0] == -5, "plantar region");
  CHECK(f.pos.nmtp == 1 && f.pos.mtp_toe[0] == 1 && fabs(f.pos.mtp[0].axis[1] - 1.0) < 1e-15 && f.pos.ankle.set &&
            !f.pos.heel_pivot.set,
        "positioning (axis normalised)");
  /* materials: cartilage renamed at its line and column, the others by default; landmarks: those
   * given by name, the rest absent (no bone of the default foot's names). */
  CHECK(!strcmp(f.material[FF_FOOT_MAT_CARTILAGE].name, "soft_cartilage") && f.material[FF_FOOT_MAT_CARTILAGE].line == 32 &&
            f.material[FF_FOOT_MAT_CARTILAGE].col == 24 && !strcmp(f.material[FF_FOOT_MAT_BONE].name, "bone") &&
            f.material[FF_FOOT_MAT_BONE].line == 0,
        "materials: %s at %d:%d", f.material[FF_FOOT_MAT_CARTILAGE].name, f.material[FF_FOOT_MAT_CARTILAGE].line,
        f.material[FF_FOOT_MAT_CARTILAGE].col);
  const ff_foot_landmarks *L = &f.landmarks;
  CHECK(L->hallux == 1 && L->heel == -1 && L->talus == -1 && L->navicular == -1 && L->metatarsal[0] == 0 &&
            L->metatarsal[1] == 1 && L->metatarsal[4] == 0,
        "landmarks");
  ff_foot_free(&f);
}

/* Every bad_* / tissues_* file: FF_ERR_INPUT with "<path>:<expected>". */
static void check_bad(const char *dir) {
  DIR *d = opendir(dir);
  CHECK(d != NULL, "cannot open %s", dir);
  if (!d) return;
  char *names[256];
  int n = 0;
  for (struct dirent *e; (e = readdir(d)) && n < 256;)
    if ((!strncmp(e->d_name, "bad_", 4) || !strncmp(e->d_name, "tissues_", 8)) && strstr(e->d_name, ".yaml"))
      names[n++] = strdup(e->d_name);
  closedir(d);
  qsort(names, (size_t)n, sizeof(char *), cmp);
  CHECK(n >= 20, "only %d malformed files", n);
  for (int i = 0; i < n; i++) {
    char path[2100], line[512] = "";
    snprintf(path, sizeof(path), "%s/%s", dir, names[i]);
    FILE *fp = fopen(path, "r");
    if (!fp || !fgets(line, sizeof(line), fp) || strncmp(line, "# expect: ", 10)) {
      CHECK(0, "%s: no '# expect: ' first line", path);
      if (fp) fclose(fp);
      continue;
    }
    fclose(fp);
    line[strcspn(line, "\r\n")] = '\0';
    char want[2800];
    snprintf(want, sizeof(want), "%s:%s", path, line + 10);
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    int err;
    if (!strncmp(names[i], "tissues_", 8)) {
      ff_tissues t;
      err = ff_tissues_read(path, &t, &ctx);
      if (!err) ff_tissues_free(&t);
    } else {
      ff_foot f;
      err = ff_foot_read(path, &f, &ctx);
      if (!err) ff_foot_free(&f);
    }
    CHECK(err == FF_ERR_INPUT, "%s: error code %d (expected FF_ERR_INPUT)", names[i], err);
    CHECK(strstr(ctx.err_msg, want) != NULL, "%s:\n  got      '%s'\n  expected '%s'", names[i], ctx.err_msg, want);
    free(names[i]);
  }
  /* A missing file is an I/O error naming it. */
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot f;
  char path[2100];
  snprintf(path, sizeof(path), "%s/no_such_file.yaml", dir);
  CHECK(ff_foot_read(path, &f, &ctx) == FF_ERR_IO && strstr(ctx.err_msg, "no_such_file.yaml"), "missing file: %s",
        ctx.err_msg);
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char dir[1024];
  snprintf(dir, sizeof(dir), "%s/tests/data/model", src);
  check_shipped(src);
  check_small(dir);
  check_bad(dir);
  return fails ? 1 : 0;
}
