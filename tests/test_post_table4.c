/* Table 4 of seed 001 against footfe's sites (docs/sites.md, "Table 4"): the shipped copy reads
 * (24 rows, six subphases); bone groups and aspect codes expand as documented; on a synthetic
 * foot whose calcaneus, talus and metatarsal_3 carry known hot aspects every forefoot_contact row
 * matches with the known ratio, a hot spot moved to the talus' plantar side unmatches its row,
 * a composite aspect (Ps-M) matches on either part, and a case without a subphase has no rows.
 * Malformed tables are errors at their line.
 * ctest-label: unit */
#include <math.h>
#include <stdio.h>

#include "ff_test_sites.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Where each bone is hot: aspect code per bone index (-1 none) and the value. */
typedef struct hotspec {
  int aspect[4];
  double value[4];
  double lo[4][3], hi[4][3]; /* the bones' boxes (foot frame) */
} hotspec;

static double field(const double c[3], int bone, void *data) {
  const hotspec *h = data;
  if (bone < 0 || h->aspect[bone] < 0) return 0.5;
  const double *lo = h->lo[bone], *hi = h->hi[bone];
  int hot = 0;
  switch (h->aspect[bone]) {
    case FF_BONE_ASPECT_DORSAL: hot = c[2] > hi[2] - 2; break;
    case FF_BONE_ASPECT_PLANTAR: hot = c[2] < lo[2] + 2; break;
    case FF_BONE_ASPECT_MEDIAL: hot = c[1] > hi[1] - 2; break;
    case FF_BONE_ASPECT_POSTERIOR: hot = c[0] < lo[0] + 4; break;
  }
  return hot ? h->value[bone] : 0.5;
}

static void setup(ts_spec *sp, hotspec *h, const char *subphase) {
  ts_spec_default(sp);
  sp->subphase = subphase;
  sp->name = subphase ? subphase : "standing";
  sp->nbox = 4;
  static const char *const names[4] = {"calcaneus", "talus", "metatarsal_2", "metatarsal_3"};
  for (int b = 0; b < 4; b++) {
    sp->box[b] = (ts_box){names[b], {60.0 * b, 0, 0}, {15, 8, 5}};
    for (int i = 0; i < 3; i++) h->lo[b][i] = sp->box[b].lo[i], h->hi[b][i] = sp->box[b].lo[i] + sp->box[b].n[i] * 2.0;
  }
  sp->vm = field;
  sp->vm_data = h;
}

static void run(const ts_spec *sp, const ff_table4 *t, ff_table4_match **m, int *nm, int *nmatched, ff_sites *s,
                ff_result_dir *r) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  *m = NULL, *nm = *nmatched = 0;
  if (ts_build(sp, r) || ff_sites_compute(r, NULL, s, &ctx) ||
      ff_table4_compare(t, r->subphase, r, s, m, nm, nmatched, &ctx))
    CHECK(0, "failed: %s", ctx.err_msg);
}

static void bad_table(const char *text, const char *want) {
  const char *path = "test_post_table4_bad.csv";
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_table4 t;
  int e = ff_table4_read(path, &t, &ctx);
  CHECK(e == FF_ERR_INPUT && strstr(ctx.err_msg, want), "bad table: error %d '%s', expected '%s'", e, ctx.err_msg,
        want);
  remove(path);
}

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char path[4200];
  snprintf(path, sizeof(path), "%.4000s/cases/reference/elevated_stress_sites.csv", src);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_table4 t;
  if (ff_table4_read(path, &t, &ctx)) {
    fprintf(stderr, "%s\n", ctx.err_msg);
    return 1;
  }
  CHECK(t.n == 24, "%d rows, expected 24", t.n);
  int per[6] = {0};
  static const char *const sub[6] = {"initial_contact", "heel_strike", "midstance", "forefoot_contact", "push_off",
                                     "toe_off"};
  for (int i = 0; i < t.n; i++)
    for (int k = 0; k < 6; k++) per[k] += !strcmp(t.row[i].subphase, sub[k]);
  CHECK(per[0] == 6 && per[1] == 5 && per[2] == 4 && per[3] == 3 && per[4] == 3 && per[5] == 3,
        "rows per subphase %d %d %d %d %d %d", per[0], per[1], per[2], per[3], per[4], per[5]);
  /* Groups and codes. */
  char *names[6] = {"talus", "cuneiform_medial", "cuneiform_intermediate", "metatarsal_1", "metatarsal_2",
                    "metatarsal_3"};
  int out[16];
  CHECK(ff_table4_bones("cuneiforms", 6, names, out, 16) == 2 && out[0] == 1 && out[1] == 2, "cuneiforms");
  CHECK(ff_table4_bones("metatarsals_1_3", 6, names, out, 16) == 3 && out[0] == 3 && out[2] == 5, "metatarsals_1_3");
  CHECK(ff_table4_bones("metatarsals_2_3", 6, names, out, 16) == 2 && out[0] == 4, "metatarsals_2_3");
  CHECK(ff_table4_bones("talus", 6, names, out, 16) == 1 && out[0] == 0, "talus");
  CHECK(ff_table4_bones("calcaneus", 6, names, out, 16) == 0, "calcaneus is absent");
  CHECK(ff_table4_aspects("Ps-M") == ((1u << FF_BONE_ASPECT_POSTERIOR) | (1u << FF_BONE_ASPECT_MEDIAL)), "Ps-M");
  CHECK(ff_table4_aspects("Pl") == 1u << FF_BONE_ASPECT_PLANTAR, "Pl");
  CHECK(ff_table4_aspects("A-D") == ((1u << FF_BONE_ASPECT_ANTERIOR) | (1u << FF_BONE_ASPECT_DORSAL)), "A-D");
  CHECK(ff_table4_aspects("X") == 0 && ff_table4_aspects("D-") == 0 && ff_table4_aspects("") == 0, "bad codes");

  /* forefoot_contact: calcaneus Ps 3.18, talus D 3.37, metatarsals_2_3 D 4.17. */
  ts_spec sp;
  hotspec h = {{FF_BONE_ASPECT_POSTERIOR, FF_BONE_ASPECT_DORSAL, -1, FF_BONE_ASPECT_DORSAL},
               {3.18 * 1.1, 3.37 * 0.5, 0, 4.17},
               {{0}},
               {{0}}};
  setup(&sp, &h, "forefoot_contact");
  ff_table4_match *m;
  int nm, nmatched;
  ff_sites s;
  ff_result_dir r;
  run(&sp, &t, &m, &nm, &nmatched, &s, &r);
  CHECK(nm == 3 && nmatched == 3, "forefoot_contact: %d of %d matched, expected 3 of 3", nmatched, nm);
  const double ratio[3] = {1.1, 0.5, 1.0};
  for (int k = 0; k < nm && k < 3; k++)
    CHECK(m[k].matched && fabs(m[k].ratio - ratio[k]) < 1e-9, "row %d (%s %s): matched %d, ratio %.6f, expected %.3f",
          k, t.row[m[k].row].bone, t.row[m[k].row].aspect, m[k].matched, m[k].ratio, ratio[k]);
  if (nm == 3 && m[2].site >= 0)
    CHECK(!strcmp(r.labels.bone[s.site[m[2].site].bone], "metatarsal_3"), "metatarsals_2_3 D found on %s",
          r.labels.bone[s.site[m[2].site].bone]);
  free(m), ff_sites_free(&s), ff_result_dir_free(&r);

  /* The talus' hot spot on its plantar side: the talus D row is not matched. */
  h.aspect[1] = FF_BONE_ASPECT_PLANTAR;
  run(&sp, &t, &m, &nm, &nmatched, &s, &r);
  CHECK(nm == 3 && nmatched == 2 && !m[1].matched, "talus plantar: %d of %d matched, talus row matched %d", nmatched,
        nm, nm > 1 ? m[1].matched : -1);
  if (nm > 1)
    CHECK(fabs(m[1].ratio - 0.5 / 3.37) < 0.02, "talus D ratio %.4f, expected about %.4f", m[1].ratio, 0.5 / 3.37);
  free(m), ff_sites_free(&s), ff_result_dir_free(&r);

  /* initial_contact: calcaneus Ps-M matched by a medial hot side; rows on absent bones unmatched. */
  hotspec h2 = {
      {FF_BONE_ASPECT_MEDIAL, FF_BONE_ASPECT_DORSAL, -1, FF_BONE_ASPECT_DORSAL}, {1.21, 1.07, 0, 0.90}, {{0}}, {{0}}};
  setup(&sp, &h2, "initial_contact");
  run(&sp, &t, &m, &nm, &nmatched, &s, &r);
  /* rows: calcaneus Pl, calcaneus Ps-M, talus D, cuboid D, cuneiforms D, metatarsal_3 D */
  CHECK(nm == 6, "initial_contact: %d rows", nm);
  if (nm == 6) {
    CHECK(!m[0].matched && m[1].matched && fabs(m[1].ratio - 1) < 1e-9, "calcaneus Pl %d, Ps-M %d (ratio %g)",
          m[0].matched, m[1].matched, m[1].ratio);
    CHECK(m[2].matched && !m[3].matched && m[3].nbones == 0 && m[3].site < 0 && isnan(m[3].ratio),
          "talus D %d; cuboid D absent: matched %d, bones %d", m[2].matched, m[3].matched, m[3].nbones);
    CHECK(m[5].matched && fabs(m[5].ratio - 3) < 1e-9, "metatarsal_3 D matched %d ratio %g", m[5].matched, m[5].ratio);
    CHECK(nmatched == 3, "initial_contact: %d matched, expected 3", nmatched);
  }
  free(m), ff_sites_free(&s), ff_result_dir_free(&r);

  /* No subphase: no rows. */
  setup(&sp, &h2, NULL);
  run(&sp, &t, &m, &nm, &nmatched, &s, &r);
  CHECK(nm == 0 && nmatched == 0 && m == NULL, "standing: %d rows", nm);
  ff_sites_free(&s), ff_result_dir_free(&r);
  ff_table4_free(&t);

  bad_table("# c\nsubphase,bone,aspect,max\n", ":2: expected the header");
  bad_table("subphase,bone,aspect,max_von_mises_mpa\nmidstance,talus,D\n", ":2: expected 4 fields");
  bad_table("subphase,bone,aspect,max_von_mises_mpa\nmidstance,talus,D,abc\n", ":2: max_von_mises_mpa 'abc'");
  bad_table("subphase,bone,aspect,max_von_mises_mpa\nmidstance,talus,Q,1.0\n", ":2: aspect 'Q'");
  bad_table("subphase,bone,aspect,max_von_mises_mpa\n\nrunning,talus,D,1.0\n", ":3: unknown subphase 'running'");
  bad_table("# only a comment\n", "no header line");
  return fails ? 1 : 0;
}
