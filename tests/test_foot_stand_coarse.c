/* ctest-label: regression */
/* ctest-args: "--h 4" */
/* ctest-timeout: 1200 */
/* The standing example of test_foot_stand.c (same checks) on the coarse h = 4 mm mesh, so the
 * default suite covers the standing solve end to end (the default h = 2 mm run stays in the slow
 * label), and against golden figures: a changed answer fails.
 *
 * Where the golden figures come from: this test's own run (footfe mesh meshes/foot.yaml --stand
 * 600 --h 4, footfe solve) with the rods' and contact's active sets (commit "Golden figures for
 * the coarse standing solve") on Debian 12, 2 threads; FF_GOLDEN_PRINT=1 prints the figures of a run in this table's form, to refresh it
 * after a deliberate change of the model or the solver (say so in the commit).
 *
 * Tolerances. The solve converges to a force residual of 1e-6 of the load, so the figures repeat
 * to about 1e-6 relative across thread counts and machines; the bands below are wider than that
 * by two orders of magnitude and narrower than what a 10 % change of any one material constant
 * (bone, cartilage, fat pad, ligament) or of the load moves. Tried on 2026-12-17, each constant
 * of the deck's *MATERIAL card or every *CLOAD raised by 10 %, the figures beyond 0.2 % and the
 * largest change: bone E 12 of 37 (metatarsal_4 max +1.3 %), cartilage E 36 (toe_3 max +9.3 %),
 * fat pad a 36 (toe_5 p90 +7.1 %), ligament c 9 (toe_4 max +1.0 %), load 37 (talus p90 +15 %).
 *   GOLD_TOL    0.2 %  stresses, reactions, displacements, bundle force
 *   taut rods   +- 2    (a rod at its rest length may read either way)
 *   iterations and factorisations: within 30 % (solver changes may move them; a regression that
 *   doubles them should not pass silently). */
#define STAND_GOLDEN 1
static int check_golden(const char *dir);
#include "test_foot_stand.c"

#define GOLD_TOL 2e-3

static const struct {
  const char *bone;
  double max, p90; /* MPa */
} gold_bone[SF_MAX_BONES] = {
    {"calcaneus", 4.91214, 1.32698},
    {"talus", 2.64033, 1.44906},
    {"navicular", 1.76575, 0.525966},
    {"cuboid", 2.80236, 0.704838},
    {"cuneiform_medial", 0.394317, 0.252754},
    {"cuneiform_intermediate", 0.732089, 0.455049},
    {"cuneiform_lateral", 0.852896, 0.402593},
    {"metatarsal_1", 1.26762, 0.843179},
    {"metatarsal_2", 1.28964, 0.721304},
    {"metatarsal_3", 2.77026, 1.2644},
    {"metatarsal_4", 5.40398, 2.45281},
    {"metatarsal_5", 1.96896, 0.7397},
    {"toe_1", 1.31858, 0.291256},
    {"toe_2", 0.412696, 0.182443},
    {"toe_3", 0.462762, 0.149358},
    {"toe_4", 0.56289, 0.129988},
    {"toe_5", 0.622945, 0.231992},
};
static const stand_figures gold = {.peak_rz = 17.8209,
                                   .umax_bone = 11.3392,
                                   .taut = 58,
                                   .bundle_max = 83.482,
                                   .bundle_name = "long_plantar_superficial",
                                   .iterations = 171,
                                   .factorisations = 53};

static int near(const char *what, double got, double want, double rel) {
  if (fabs(got - want) <= rel * fabs(want)) return 1;
  fprintf(stderr, "test_foot_stand_coarse: %s = %.6g, golden %.6g (%+.3f %%, tolerance %.3g %%)\n", what, got, want,
          100.0 * (got - want) / want, 100.0 * rel);
  return 0;
}

static int check_golden(const char *dir) {
  stand_figures F;
  if (stand_figures_read(dir, &F)) return 1;
  if (getenv("FF_GOLDEN_PRINT")) stand_figures_print(&F);
  int ok = 1;
  ok &= near("peak plantar node reaction (N)", F.peak_rz, gold.peak_rz, GOLD_TOL);
  ok &= near("largest bone displacement (mm)", F.umax_bone, gold.umax_bone, GOLD_TOL);
  ok &= near("largest bundle force (N)", F.bundle_max, gold.bundle_max, GOLD_TOL);
  if (strcmp(F.bundle_name, gold.bundle_name)) {
    fprintf(stderr, "test_foot_stand_coarse: the largest bundle force is in %s, golden %s\n", F.bundle_name,
            gold.bundle_name);
    ok = 0;
  }
  if (abs(F.taut - gold.taut) > 2) {
    fprintf(stderr, "test_foot_stand_coarse: %d rods taut, golden %d (+- 2)\n", F.taut, gold.taut);
    ok = 0;
  }
  ok &= near("Newton iterations", F.iterations, gold.iterations, 0.3);
  ok &= near("factorisations", F.factorisations, gold.factorisations, 0.3);
  for (int b = 0; b < SF_MAX_BONES; b++) {
    char what[96];
    if (strcmp(F.bone[b], gold_bone[b].bone)) {
      fprintf(stderr, "test_foot_stand_coarse: bone %d is %s, golden %s\n", b, F.bone[b], gold_bone[b].bone);
      ok = 0;
      continue;
    }
    snprintf(what, sizeof(what), "%s: max von Mises (MPa)", F.bone[b]);
    ok &= near(what, F.bone_max[b], gold_bone[b].max, GOLD_TOL);
    snprintf(what, sizeof(what), "%s: 90th percentile von Mises (MPa)", F.bone[b]);
    ok &= near(what, F.bone_p90[b], gold_bone[b].p90, GOLD_TOL);
  }
  return ok ? 0 : 1;
}
