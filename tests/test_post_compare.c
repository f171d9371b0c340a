/* footfe compare's figures (docs/sites.md, "Comparison") on synthetic results (a calcaneus and a
 * talus as boxes, a fat-pad box, a rod bundle between them):
 *  - a result against itself: every element matched at distance 0, no change anywhere;
 *  - a known perturbation (talus von Mises x 1.1, bundle force x 2): +10 % on the talus exactly,
 *    0 on the calcaneus, the difference field 0.1 x before on the talus, the bundle's change;
 *  - two resolutions (h = 2 and 1 mm, a linear field): every element matched within the larger
 *    h, differences within slope x distance;
 *  - a surgery variant without the talus: the bone and its sites reported gone, nothing matched
 *    to it; a hot spot shifted by 10 mm moves its site, by 2 mm it does not;
 *  - the files: difference.vtu reads back with the matched elements and the difference field.
 * ctest-label: verification */
#include <math.h>
#include <stdio.h>
#include <sys/stat.h>

#include "ff_test_sites.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

typedef struct field {
  double scale_talus;
  double hot_x;       /* calcaneus hot spot centre x (mm), < 0: none */
} field;

static double vm_of(const double c[3], int bone, void *data) {
  const field *f = data;
  double v = 0.5 + 0.02 * c[0] + 0.01 * c[2];
  if (bone == 0 && f->hot_x >= 0 && fabs(c[0] - f->hot_x) < 5 && c[2] > 6) v += 2.0;
  if (bone == 1) v *= f->scale_talus;
  if (bone < 0) v = 0.01;
  return v;
}

static void spec(ts_spec *sp, double h, field *f, int with_talus) {
  ts_spec_default(sp);
  sp->h = h;
  int k = (int)lround(2.0 / h);
  sp->nbox = with_talus ? 3 : 2;
  sp->box[0] = (ts_box){"calcaneus", {0, 0, 0}, {20 * k, 10 * k, 4 * k}};
  sp->box[1] = (ts_box){NULL, {0, 0, -6}, {20 * k, 10 * k, 3 * k}};
  if (with_talus) sp->box[2] = (ts_box){"talus", {10, 2, 10}, {8 * k, 6 * k, 4 * k}};
  sp->vm = vm_of;
  sp->vm_data = f;
  sp->rod = with_talus;
  sp->rod_force = 5.0;
}

/* Build, compute sites and compare; 0 on success. */
static int compare(const ts_spec *a, const ts_spec *b, ff_result_dir r[2], ff_sites s[2], ff_compare *c) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ts_build(a, &r[0]) || ts_build(b, &r[1])) return 1;
  for (int k = 0; k < 2; k++)
    if (ff_sites_compute(&r[k], NULL, &s[k], &ctx)) return fprintf(stderr, "%s\n", ctx.err_msg), 1;
  if (ff_compare_compute(&r[0], &s[0], &r[1], &s[1], c, &ctx)) return fprintf(stderr, "%s\n", ctx.err_msg), 1;
  return 0;
}

static void release(ff_result_dir r[2], ff_sites s[2], ff_compare *c) {
  for (int k = 0; k < 2; k++) ff_result_dir_free(&r[k]), ff_sites_free(&s[k]);
  ff_compare_free(c);
}

static const ff_compare_bone *bone(const ff_compare *c, const char *name) {
  for (int i = 0; i < c->nbone; i++)
    if (!strcmp(c->bone[i].name, name)) return &c->bone[i];
  return NULL;
}

int main(void) {
  ff_result_dir r[2];
  ff_sites s[2];
  ff_compare c;
  ts_spec a, b;
  field fa = {1.0, 8.0}, fb = {1.0, 8.0};

  /* 1. Itself. */
  spec(&a, 2.0, &fa, 1);
  spec(&b, 2.0, &fa, 1);
  if (compare(&a, &b, r, s, &c)) return 1;
  CHECK(c.nmatched == r[1].nhex && c.max_abs_delta == 0, "itself: %d of %d matched, max |delta| %g", c.nmatched,
        r[1].nhex, c.max_abs_delta);
  for (int e = 0; e < r[1].nhex; e++)
    if (c.match[e] != e || c.match_dist[e] != 0) {
      CHECK(0, "itself: element %d matched to %d at %g mm", e, c.match[e], c.match_dist[e]);
      break;
    }
  for (int i = 0; i < c.nbone; i++)
    CHECK(c.bone[i].max[0] == c.bone[i].max[1] && c.bone[i].robust[0] == c.bone[i].robust[1], "itself: %s changed",
          c.bone[i].name);
  for (int i = 0; i < c.nsite; i++)
    CHECK(c.site[i].change == FF_SITE_SAME && c.site[i].dist == 0, "itself: site %s %s: change %d, %g mm",
          c.site[i].bone, ff_bone_aspect_name[c.site[i].aspect], c.site[i].change, c.site[i].dist);
  CHECK(c.nbundle == 1 && c.bundle[0].v[0] == c.bundle[0].v[1], "itself: bundle");
  release(r, s, &c);

  /* 2. Known perturbation. */
  fb.scale_talus = 1.1;
  spec(&b, 2.0, &fb, 1);
  b.rod_force = 10.0;
  if (compare(&a, &b, r, s, &c)) return 1;
  const ff_compare_bone *t = bone(&c, "talus"), *k = bone(&c, "calcaneus");
  CHECK(t && fabs(t->robust[1] / t->robust[0] - 1.1) < 1e-12 && fabs(t->max[1] / t->max[0] - 1.1) < 1e-12,
        "perturbed: talus robust %g -> %g, max %g -> %g (expected x 1.1)", t ? t->robust[0] : 0, t ? t->robust[1] : 0,
        t ? t->max[0] : 0, t ? t->max[1] : 0);
  CHECK(k && k->robust[0] == k->robust[1] && k->max[0] == k->max[1], "perturbed: the calcaneus changed");
  double want = 0.1 * (t ? t->max[0] : 0);
  CHECK(fabs(c.max_abs_delta - want) < 1e-12, "perturbed: max |delta| %g, expected 0.1 x talus max = %g",
        c.max_abs_delta, want);
  for (int e = 0; e < r[1].nhex; e++) {
    double d = r[1].vm[e] - r[0].vm[c.match[e]], w = r[1].bone[e] == 1 ? 0.1 * r[0].vm[e] : 0;
    if (fabs(d - w) > 1e-12) {
      CHECK(0, "perturbed: element %d: delta %g, expected %g", e, d, w);
      break;
    }
  }
  CHECK(c.bundle[0].v[0] == 15 && c.bundle[0].v[1] == 30, "perturbed: bundle %g -> %g N, expected 15 -> 30",
        c.bundle[0].v[0], c.bundle[0].v[1]);
  /* Write it and read the difference field back. */
  const char *dir = "test_post_compare_out";
  mkdir(dir, 0777);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  r[0].dir[0] = r[1].dir[0] = '.', r[0].dir[1] = r[1].dir[1] = '\0';
  if (ff_compare_write(dir, &r[0], &s[0], &r[1], &s[1], &c, &ctx)) {
    CHECK(0, "ff_compare_write: %s", ctx.err_msg);
  } else {
    ff_vtu_data v;
    char p[256];
    snprintf(p, sizeof(p), "%s/difference.vtu", dir);
    if (ff_vtu_read(p, &v, &ctx)) CHECK(0, "difference.vtu: %s", ctx.err_msg);
    else {
      const ff_vtu_array *dv = ff_vtu_find(&v, FF_VTU_CELL_DATA, "delta_von_mises"),
                         *bn = ff_vtu_find(&v, FF_VTU_CELL_DATA, "bone");
      CHECK(v.ncell == (size_t)c.nmatched && dv && bn, "difference.vtu: %zu cells, %d matched", v.ncell, c.nmatched);
      double mx = 0;
      for (size_t i = 0; dv && bn && i < v.ncell; i++)
        if (bn->i[i] >= 0) mx = fmax(mx, fabs(dv->d[i]));
      CHECK(fabs(mx - want) < 1e-12, "difference.vtu: max |delta| on bone %g, expected %g", mx, want);
      ff_vtu_data_free(&v);
    }
    static const char *const files[] = {"compare.md", "compare_bones.csv", "compare_sites.csv", "compare_forces.csv",
                                        "compare_delta_medial.png", "compare_delta_plantar.png"};
    for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
      snprintf(p, sizeof(p), "%s/%s", dir, files[i]);
      CHECK(tu_exists(p), "%s not written", p);
    }
    snprintf(p, sizeof(p), "%s/compare_bones.csv", dir);
    char *txt = tu_slurp(p, NULL);
    CHECK(txt && strstr(txt, "talus,1,1,") && strstr(txt, ",10.00\n"), "compare_bones.csv lacks the talus' +10 %%");
    free(txt);
  }
  tu_run("rm -rf test_post_compare_out");
  release(r, s, &c);

  /* 3. Two resolutions, both ways. */
  field fl = {1.0, -1};
  for (int way = 0; way < 2; way++) {
    spec(&a, way ? 1.0 : 2.0, &fl, 1);
    spec(&b, way ? 2.0 : 1.0, &fl, 1);
    if (compare(&a, &b, r, s, &c)) return 1;
    CHECK(fabs(c.tol - 2.0) < 1e-12, "resolutions: tolerance %g, expected the larger h 2", c.tol);
    CHECK(c.nmatched == r[1].nhex, "resolutions %d: %d of %d matched", way, c.nmatched, r[1].nhex);
    double worst = 0;
    for (int e = 0; e < r[1].nhex; e++) worst = fmax(worst, c.match_dist[e]);
    CHECK(worst <= (way ? 1.5 : 0.87), "resolutions %d: farthest match %g mm", way, worst);
    /* slope 0.02 in x and 0.01 in z over at most 0.5 (fine -> coarse) or 1 mm per axis */
    CHECK(c.max_abs_delta <= 0.03 * (way ? 1.0 : 0.5) + 1e-12, "resolutions %d: max |delta| %g", way, c.max_abs_delta);
    release(r, s, &c);
  }

  /* 4. Without the talus. */
  spec(&a, 2.0, &fa, 1);
  spec(&b, 2.0, &fa, 0);
  if (compare(&a, &b, r, s, &c)) return 1;
  t = bone(&c, "talus");
  CHECK(t && t->in[0] && !t->in[1], "surgery: talus in before %d, after %d", t ? t->in[0] : -1, t ? t->in[1] : -1);
  int vanished = 0;
  for (int i = 0; i < c.nsite; i++)
    if (!strcmp(c.site[i].bone, "talus")) {
      CHECK(!c.site[i].in[1], "surgery: a talus site after");
      vanished += c.site[i].change == FF_SITE_VANISHES;
      CHECK(c.site[i].change == (c.site[i].elevated[0] ? FF_SITE_VANISHES : FF_SITE_SAME), "surgery: talus %s: %d",
            ff_bone_aspect_name[c.site[i].aspect], c.site[i].change);
    }
  CHECK(vanished >= 1, "surgery: no talus site vanished");
  CHECK(c.nmatched == r[1].nhex, "surgery: %d of %d matched", c.nmatched, r[1].nhex);
  CHECK(c.bundle[0].in[0] && !c.bundle[0].in[1], "surgery: bundle before %d after %d", c.bundle[0].in[0],
        c.bundle[0].in[1]);
  release(r, s, &c);

  /* 5. A hot spot moved by 10 mm (site moves) and by 2 mm (it does not). */
  const double shift[2] = {10, 2};
  for (int i = 0; i < 2; i++) {
    field f1 = {1.0, 8.0}, f2 = {1.0, 8.0 + shift[i]};
    spec(&a, 2.0, &f1, 1);
    spec(&b, 2.0, &f2, 1);
    if (compare(&a, &b, r, s, &c)) return 1;
    const ff_compare_site *d = NULL;
    for (int q = 0; q < c.nsite; q++)
      if (!strcmp(c.site[q].bone, "calcaneus") && c.site[q].aspect == FF_BONE_ASPECT_DORSAL) d = &c.site[q];
    CHECK(d && d->elevated[0] && d->elevated[1], "shift %g: calcaneus dorsal not elevated", shift[i]);
    if (d)
      CHECK(d->change == (i == 0 ? FF_SITE_MOVES : FF_SITE_SAME) && fabs(d->dist - shift[i]) < 1e-9,
            "shift %g: change %d, distance %g", shift[i], d->change, d->dist);
    release(r, s, &c);
  }
  return fails ? 1 : 0;
}
