/* The robust figure of a site (docs/sites.md, "Rules"): one spiked element at a bone's peak
 * raises the max a hundredfold but moves the robust figure by less than 2 %, and no further than
 * between the two neighbouring order statistics of the smooth field; a genuine hot region of a
 * few elements does raise it; a spike on an element that stands alone in its aspect (a one-element
 * outcrop 6 mm beyond the bone's end: its ball widens until it holds three elements) does not
 * set the figure either. Synthetic box bone, 20 x 10 x 5 elements of 2 mm.
 * ctest-label: unit */
#include <math.h>
#include <stdio.h>

#include "ff_test_sites.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* Smooth: rising along x and towards the top. */
static double smooth(const double c[3], int bone, void *data) { return 1.0 + 0.02 * c[0] + 0.05 * c[2]; }

typedef struct hot {
  double at[3], radius, value;
} hot;

static double with_hot(const double c[3], int bone, void *data) {
  const hot *h = data;
  double d = sqrt((c[0] - h->at[0]) * (c[0] - h->at[0]) + (c[1] - h->at[1]) * (c[1] - h->at[1]) +
                  (c[2] - h->at[2]) * (c[2] - h->at[2]));
  return d <= h->radius ? h->value : smooth(c, bone, NULL);
}

static int compute(const ts_spec *sp, ff_result_dir *r, ff_sites *s, int spike_elem, double spike) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ts_build(sp, r)) return 1;
  if (spike_elem >= 0) r->vm[spike_elem] = spike;
  if (ff_sites_compute(r, NULL, s, &ctx)) {
    fprintf(stderr, "ff_sites_compute: %s\n", ctx.err_msg);
    return 1;
  }
  return 0;
}

int main(void) {
  ts_spec sp;
  ts_spec_default(&sp);
  sp.nbox = 1;
  sp.box[0] = (ts_box){"calcaneus", {0, 0, 0}, {20, 10, 5}};
  sp.vm = smooth;
  ff_result_dir r0, r1;
  ff_sites s0, s1;
  if (compute(&sp, &r0, &s0, -1, 0)) return 1;
  CHECK(fabs(s0.h - 2.0) < 1e-12, "element size %g, expected 2", s0.h);
  CHECK(fabs(s0.radius - 3.0) < 1e-12, "ball radius %g, expected max(3, 1.5 h) = 3", s0.radius);
  CHECK(s0.nsite == 6, "%d sites on a box bone, expected 6", s0.nsite);
  /* The peak element: the anterior top corner region; spike it. */
  const ff_site *top0 = &s0.site[0];
  int pe = top0->max_elem;
  double base_max = r0.vm[pe];
  if (compute(&sp, &r1, &s1, pe, 100 * base_max)) return 1;
  const ff_site *a = ff_sites_find(&s0, top0->bone, top0->aspect), *b = ff_sites_find(&s1, top0->bone, top0->aspect);
  CHECK(a && b, "the top site is missing");
  if (a && b) {
    CHECK(fabs(b->max_vm - 100 * base_max) < 1e-9, "max %g, expected the spike %g", b->max_vm, 100 * base_max);
    double rel = fabs(b->robust_vm - a->robust_vm) / a->robust_vm;
    CHECK(rel < 0.02, "the spike moved the robust figure by %.3f %% (%.4f -> %.4f MPa)", 100 * rel, a->robust_vm,
          b->robust_vm);
    /* Every site's robust figure stays below the smooth field's largest value. */
    double fmax_smooth = 0;
    for (int e = 0; e < r0.nhex; e++) fmax_smooth = fmax(fmax_smooth, r0.vm[e]);
    for (int k = 0; k < s1.nsite; k++)
      CHECK(s1.site[k].robust_vm <= fmax_smooth + 1e-12, "site %d: robust %g above the smooth field's max %g", k,
            s1.site[k].robust_vm, fmax_smooth);
  }
  /* Anywhere: a spike in the middle of the top face does not change any site's robust figure by
   * more than 2 %. */
  ff_result_dir r2;
  ff_sites s2;
  int mid = 10 + 20 * (5 + 10 * 4); /* element (10, 5, 4): top layer, middle */
  if (compute(&sp, &r2, &s2, mid, 1000.0)) return 1;
  for (int k = 0; k < s0.nsite; k++) {
    const ff_site *p = &s0.site[k], *q = ff_sites_find(&s2, p->bone, p->aspect);
    CHECK(q && fabs(q->robust_vm - p->robust_vm) <= 0.02 * p->robust_vm, "%s: robust %g -> %g with a spike at the top",
          ff_bone_aspect_name[p->aspect], p->robust_vm, q ? q->robust_vm : NAN);
  }
  /* A genuine hot region (all elements within 3 mm of a point on the top face): the robust
   * figure follows it. */
  hot h = {{21, 11, 9}, 3.1, 10.0};
  sp.vm = with_hot;
  sp.vm_data = &h;
  ff_result_dir r3;
  ff_sites s3;
  if (compute(&sp, &r3, &s3, -1, 0)) return 1;
  CHECK(fabs(s3.site[0].robust_vm - 10.0) < 1e-12 && s3.site[0].aspect == FF_BONE_ASPECT_DORSAL,
        "hot region: top site %s %g MPa, expected dorsal 10", ff_bone_aspect_name[s3.site[0].aspect],
        s3.site[0].robust_vm);
  CHECK(fabs(s3.site[0].at[0] - 21) < 2.01 && fabs(s3.site[0].at[2] - 9) < 2.01, "hot site at (%g, %g, %g)",
        s3.site[0].at[0], s3.site[0].at[1], s3.site[0].at[2]);
  /* An outcrop: one element of the same bone 6 mm beyond the anterior end. */
  sp.vm = smooth;
  sp.nbox = 2;
  sp.box[1] = (ts_box){"calcaneus", {46, 8, 4}, {1, 1, 1}};
  ff_result_dir r4, r5;
  ff_sites s4, s5;
  int out = 20 * 10 * 5; /* the outcrop's element */
  if (compute(&sp, &r4, &s4, -1, 0) || compute(&sp, &r5, &s5, out, 500.0)) return 1;
  CHECK(s4.aspect[out] == FF_BONE_ASPECT_ANTERIOR, "outcrop in aspect %d", s4.aspect[out]);
  const ff_site *o4 = ff_sites_find(&s4, 0, FF_BONE_ASPECT_ANTERIOR),
                *o5 = ff_sites_find(&s5, 0, FF_BONE_ASPECT_ANTERIOR);
  CHECK(o4 && o5 && o5->max_vm == 500.0 && fabs(o5->robust_vm - o4->robust_vm) <= 0.02 * o4->robust_vm,
        "outcrop spike: robust %g -> %g (max %g)", o4 ? o4->robust_vm : 0, o5 ? o5->robust_vm : 0, o5 ? o5->max_vm : 0);
  CHECK(s5.robust[out] < 500.0, "outcrop: its own ball figure is the spike");
  ff_sites_free(&s4), ff_sites_free(&s5), ff_result_dir_free(&r4), ff_result_dir_free(&r5);
  ff_sites_free(&s0), ff_sites_free(&s1), ff_sites_free(&s2), ff_sites_free(&s3);
  ff_result_dir_free(&r0), ff_result_dir_free(&r1), ff_result_dir_free(&r2), ff_result_dir_free(&r3);
  return fails ? 1 : 0;
}
