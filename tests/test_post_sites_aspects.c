/* Aspects of bone elements (docs/sites.md, "Rules"): on a synthetic box bone (40 x 20 x 10 mm,
 * long along x) the element at the middle of each face falls in that face's aspect, also when the
 * result frame is the foot inclined by 20 deg (aspects are taken in the foot frame); a compact
 * bone wider than long keeps e1 = x; a bone running at 26.6 deg to x (a staircase of boxes)
 * gets that as its long axis.
 * ctest-label: unit */
#include <math.h>
#include <stdio.h>

#include "ff_test_sites.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* The element of box 0 (nx by ny by nz) at (i, j, k). */
static int elem(int nx, int ny, int i, int j, int k) { return i + nx * (j + ny * k); }

static void check_box(double incline) {
  ts_spec sp;
  ts_spec_default(&sp);
  sp.nbox = 1;
  sp.box[0] = (ts_box){"metatarsal_3", {100, -10, 20}, {20, 10, 5}};
  sp.incline_deg = incline;
  ff_result_dir r;
  ff_sites s;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ts_build(&sp, &r) || ff_sites_compute(&r, NULL, &s, &ctx)) {
    CHECK(0, "build or compute failed: %s", ctx.err_msg);
    return;
  }
  const struct {
    int i, j, k, aspect;
  } want[] = {{10, 5, 4, FF_BONE_ASPECT_DORSAL},  {10, 5, 0, FF_BONE_ASPECT_PLANTAR},
              {10, 9, 2, FF_BONE_ASPECT_MEDIAL},  {10, 0, 2, FF_BONE_ASPECT_LATERAL},
              {19, 5, 2, FF_BONE_ASPECT_ANTERIOR}, {0, 5, 2, FF_BONE_ASPECT_POSTERIOR}};
  for (int w = 0; w < 6; w++) {
    int e = elem(20, 10, want[w].i, want[w].j, want[w].k);
    CHECK(s.aspect[e] == want[w].aspect, "incline %g: element (%d, %d, %d) is %s, expected %s", incline, want[w].i,
          want[w].j, want[w].k, ff_bone_aspect_name[s.aspect[e]], ff_bone_aspect_name[want[w].aspect]);
  }
  const double *E = s.axes;
  CHECK(fabs(E[0] - 1) < 1e-9 && fabs(E[8] - 1) < 1e-9, "incline %g: axes e1 (%g, %g, %g), e3 (%g, %g, %g)", incline,
        E[0], E[1], E[2], E[6], E[7], E[8]);
  CHECK(s.nsite == 6, "%d sites", s.nsite);
  /* Every element has an aspect; each aspect holds some. */
  int count[6] = {0};
  for (int e = 0; e < r.nhex; e++) {
    CHECK(s.aspect[e] >= 0 && s.aspect[e] < 6, "element %d without an aspect", e);
    if (s.aspect[e] >= 0 && s.aspect[e] < 6) count[s.aspect[e]]++;
  }
  for (int a = 0; a < 6; a++) CHECK(count[a] > 0, "no element in aspect %s", ff_bone_aspect_name[a]);
  /* The thirds along the long axis. */
  ff_result_dir_free(&r);
  ff_sites_free(&s);
}

int main(void) {
  check_box(0);
  check_box(20);
  check_box(-15);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  {
    /* Compact bone, 20 x 40 x 12 mm: wider than long, e1 stays x. */
    ts_spec sp;
    ts_spec_default(&sp);
    sp.nbox = 1;
    sp.box[0] = (ts_box){"navicular", {0, 0, 0}, {10, 20, 6}};
    ff_result_dir r;
    ff_sites s;
    if (ts_build(&sp, &r) || ff_sites_compute(&r, NULL, &s, &ctx)) return 1;
    CHECK(fabs(s.axes[0] - 1) < 1e-12, "compact bone: e1 (%g, %g, %g), expected x", s.axes[0], s.axes[1], s.axes[2]);
    CHECK(s.aspect[elem(10, 20, 5, 19, 3)] == FF_BONE_ASPECT_MEDIAL, "compact bone: +y end is %s",
          ff_bone_aspect_name[s.aspect[elem(10, 20, 5, 19, 3)]]);
    CHECK(s.aspect[elem(10, 20, 9, 10, 3)] == FF_BONE_ASPECT_ANTERIOR, "compact bone: +x face is %s",
          ff_bone_aspect_name[s.aspect[elem(10, 20, 9, 10, 3)]]);
    ff_result_dir_free(&r);
    ff_sites_free(&s);
  }
  {
    /* A staircase of six boxes (4 x 2 x 2 elements) stepping (8, 4, 0) mm: long axis (2, 1, 0)/sqrt 5. */
    ts_spec sp;
    ts_spec_default(&sp);
    sp.nbox = 6;
    for (int b = 0; b < 6; b++) sp.box[b] = (ts_box){"metatarsal_1", {8.0 * b, 4.0 * b, 0}, {4, 2, 2}};
    ff_result_dir r;
    ff_sites s;
    if (ts_build(&sp, &r) || ff_sites_compute(&r, NULL, &s, &ctx)) return 1;
    const double *e1 = s.axes;
    double want[3] = {2 / sqrt(5.0), 1 / sqrt(5.0), 0};
    CHECK(fabs(e1[0] - want[0]) < 0.02 && fabs(e1[1] - want[1]) < 0.02 && fabs(e1[2]) < 1e-9,
          "staircase: e1 (%.4f, %.4f, %.4f), expected (%.4f, %.4f, 0)", e1[0], e1[1], e1[2], want[0], want[1]);
    /* The last box is anterior, the first posterior (their middle elements). */
    int last = 5 * 16 + 1 + 4 * (1 + 2 * 1), first = 1 + 4 * (0 + 2 * 1);
    CHECK(s.aspect[last] == FF_BONE_ASPECT_ANTERIOR, "staircase: far end is %s", ff_bone_aspect_name[s.aspect[last]]);
    CHECK(s.aspect[first] == FF_BONE_ASPECT_POSTERIOR, "staircase: near end is %s",
          ff_bone_aspect_name[s.aspect[first]]);
    /* Thirds: the site of the anterior aspect is in the anterior third. */
    const ff_site *A = ff_sites_find(&s, 0, FF_BONE_ASPECT_ANTERIOR);
    CHECK(A && A->third == FF_THIRD_ANTERIOR, "staircase: anterior site in third %d", A ? A->third : -1);
    ff_result_dir_free(&r);
    ff_sites_free(&s);
  }
  return fails ? 1 : 0;
}
