/* ctest-label: regression */
/* ctest-args: "--h 4" */
/* ctest-timeout: 2400 (the sanitizer build takes about 20 minutes under load) */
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
#define STAND_COARSE 1
#include "test_foot_stand.c"
