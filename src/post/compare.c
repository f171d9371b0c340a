/* Comparing two results (footfe/sites.h, docs/sites.md "Comparison"): per bone the change of
 * the peak and robust von Mises, the sites that appear, vanish or move, bundle forces, plantar
 * figures and the ground reaction, and an element-by-element matching by position -- for each
 * element of AFTER the element of BEFORE of the same tissue (and bone, by name) whose centroid
 * is nearest in the foot frame, if it lies within the larger of the two element sizes -- so that
 * models of different resolutions or a surgery variant can be compared. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/foot.h"
#include "footfe/mesh.h"
#include "footfe/sites.h"
#include "post/sites_private.h"

void ff_compare_init(ff_compare *c) { memset(c, 0, sizeof(*c)); }

void ff_compare_free(ff_compare *c) {
  if (!c) return;
  free(c->bone);
  free(c->site);
  free(c->bundle);
  free(c->bundle_fascia);
  free(c->region);
  free(c->match);
  free(c->match_dist);
  ff_compare_init(c);
}

static int find_name(char *const *names, int n, const char *name) {
  for (int i = 0; i < n; i++)
    if (!strcmp(names[i], name)) return i;
  return -1;
}

/* The union of two name lists, before's order first: into *out (pointers into the lists). */
static int name_union(char *const *a, int na, char *const *b, int nb, const char ***out, int *n, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, *out, na + nb);
  *n = 0;
  for (int i = 0; i < na; i++)
    if (find_name(a, i, a[i]) < 0) (*out)[(*n)++] = a[i];
  for (int i = 0; i < nb; i++)
    if (find_name(a, na, b[i]) < 0 && find_name(b, i, b[i]) < 0) (*out)[(*n)++] = b[i];
cleanup:
  return err;
}

static int bones(const ff_result_dir *r[2], const ff_sites *s[2], ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  const char **names = NULL;
  int n;
  FF_TRY(name_union(r[0]->labels.bone, r[0]->labels.nbone, r[1]->labels.bone, r[1]->labels.nbone, &names, &n, ctx));
  FF_CALLOC(ctx, c->bone, n);
  FF_CALLOC(ctx, c->site, FF_NBONE_ASPECT * (size_t)n);
  c->nbone = n;
  for (int i = 0; i < n; i++) {
    ff_compare_bone *B = &c->bone[i];
    B->name = names[i];
    for (int k = 0; k < 2; k++) {
      int b = find_name(r[k]->labels.bone, r[k]->labels.nbone, names[i]);
      B->in[k] = b >= 0 && s[k]->bone_nelem[b] > 0;
      if (!B->in[k]) continue;
      B->max[k] = s[k]->bone_max[b];
      B->robust[k] = s[k]->bone_robust[b];
    }
    for (int a = 0; a < FF_NBONE_ASPECT; a++) {
      ff_compare_site *S = &c->site[c->nsite];
      const ff_site *ss[2] = {NULL, NULL};
      for (int k = 0; k < 2; k++) {
        int b = find_name(r[k]->labels.bone, r[k]->labels.nbone, names[i]);
        ss[k] = b >= 0 ? ff_sites_find(s[k], b, a) : NULL;
      }
      if (!ss[0] && !ss[1]) continue;
      S->bone = names[i], S->aspect = a, S->dist = NAN;
      for (int k = 0; k < 2; k++) {
        if (!ss[k]) continue;
        S->in[k] = 1, S->elevated[k] = ss[k]->elevated;
        S->robust[k] = ss[k]->robust_vm, S->max[k] = ss[k]->max_vm;
      }
      if (ss[0] && ss[1]) {
        const double *p = ss[0]->at_foot, *q = ss[1]->at_foot;
        S->dist = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      }
      if (S->elevated[0] && S->elevated[1]) S->change = S->dist > FF_SITE_MOVE_MM ? FF_SITE_MOVES : FF_SITE_SAME;
      else if (S->elevated[1]) S->change = FF_SITE_APPEARS;
      else if (S->elevated[0]) S->change = FF_SITE_VANISHES;
      else S->change = FF_SITE_SAME;
      c->nsite++;
    }
  }
cleanup:
  free(names);
  return err;
}

static int bundles(const ff_result_dir *r[2], ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  const char **names = NULL;
  int n;
  FF_TRY(name_union(r[0]->labels.bundle, r[0]->labels.nbundle, r[1]->labels.bundle, r[1]->labels.nbundle, &names, &n,
                    ctx));
  FF_CALLOC(ctx, c->bundle, n);
  FF_CALLOC(ctx, c->bundle_fascia, n);
  c->nbundle = n;
  for (int i = 0; i < n; i++) {
    ff_compare_value *V = &c->bundle[i];
    V->name = names[i];
    for (int k = 0; k < 2; k++) {
      const ff_result_labels *L = &r[k]->labels;
      int b = find_name(L->bundle, L->nbundle, names[i]);
      if (b < 0) continue;
      c->bundle_fascia[i] |= L->fascia[b];
      for (int q = 0; q < r[k]->nrod; q++)
        if (L->rod_bundle[q] == b) V->in[k] = 1, V->v[k] += r[k]->rod_force[q];
    }
  }
cleanup:
  free(names);
  return err;
}

static int regions(const ff_result_dir *r[2], ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  const char **names = NULL;
  int n;
  FF_TRY(name_union(r[0]->region, r[0]->nregion, r[1]->region, r[1]->nregion, &names, &n, ctx));
  FF_CALLOC(ctx, c->region, n);
  c->nregion = n;
  for (int i = 0; i < n; i++) {
    c->region[i].name = names[i];
    for (int k = 0; k < 2; k++) {
      int g = find_name(r[k]->region, r[k]->nregion, names[i]);
      if (g >= 0) c->region[i].in[k] = 1, c->region[i].v[k] = r[k]->region_force[g];
    }
  }
  for (int k = 0; k < 2; k++) {
    c->has_grf[k] = r[k]->has_grf;
    memcpy(c->grf[k], r[k]->grf, sizeof(c->grf[k]));
    c->has_plantar[k] = r[k]->has_plantar;
    c->plantar_peak[k] = r[k]->plantar_peak;
    c->contact_area[k] = r[k]->contact_area;
  }
cleanup:
  free(names);
  return err;
}

/* Each element of AFTER to the nearest element of BEFORE of the same tissue and bone (foot
 * frame centroids) within c->tol. */
static int match_elements(const ff_result_dir *r[2], const ff_sites *s[2], ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK, *idx = NULL, *near = NULL, cap = 0, *bmap = NULL;
  ff_post_grid g = {0};
  const ff_result_dir *B = r[0], *A = r[1];
  FF_CALLOC(ctx, idx, B->nhex);
  for (int e = 0; e < B->nhex; e++) idx[e] = e;
  FF_TRY(ff_post_grid_build(s[0]->centroid_foot, idx, B->nhex, c->tol, &g, ctx));
  /* AFTER's bone index -> BEFORE's, by name (-2: absent before). */
  FF_CALLOC(ctx, bmap, A->labels.nbone + 1);
  for (int b = 0; b < A->labels.nbone; b++) {
    int k = find_name(B->labels.bone, B->labels.nbone, A->labels.bone[b]);
    bmap[b] = k >= 0 ? k : -2;
  }
  c->nhex = A->nhex;
  FF_CALLOC(ctx, c->match, A->nhex);
  FF_CALLOC(ctx, c->match_dist, A->nhex);
  for (int e = 0; e < A->nhex; e++) {
    c->match[e] = -1;
    c->match_dist[e] = NAN;
    const double *p = s[1]->centroid_foot + 3 * (size_t)e;
    int want_bone = A->bone[e] >= 0 ? bmap[A->bone[e]] : -1;
    if (want_bone == -2) continue;
    int m = ff_post_grid_near(&g, p, c->tol, &near, &cap, ctx);
    if (m < 0) {
      err = -m;
      goto cleanup;
    }
    double bd = INFINITY;
    for (int i = 0; i < m; i++) {
      int f = near[i];
      if (B->tissue[f] != A->tissue[e] || B->bone[f] != want_bone) continue;
      const double *q = s[0]->centroid_foot + 3 * (size_t)f;
      double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      if (d < bd || (d == bd && f < c->match[e])) bd = d, c->match[e] = f;
    }
    if (c->match[e] < 0) continue;
    c->match_dist[e] = bd;
    c->nmatched++;
    if (A->bone[e] >= 0) {
      c->nmatched_bone++;
      c->max_abs_delta = fmax(c->max_abs_delta, fabs(A->vm[e] - B->vm[c->match[e]]));
    }
  }
cleanup:
  ff_post_grid_free(&g);
  free(idx);
  free(near);
  free(bmap);
  return err;
}

int ff_compare_compute(const ff_result_dir *before, const ff_sites *sb, const ff_result_dir *after,
                       const ff_sites *sa, ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_result_dir *r[2] = {before, after};
  const ff_sites *s[2] = {sb, sa};
  ff_compare_init(c);
  int shared = 0;
  for (int b = 0; b < after->labels.nbone; b++)
    shared += find_name(before->labels.bone, before->labels.nbone, after->labels.bone[b]) >= 0;
  FF_CHECK(ctx, shared > 0, FF_ERR_INPUT, "%s and %s share no bone: not two results of one foot model", before->dir,
           after->dir);
  c->tol = fmax(sb->h, sa->h);
  if (!(c->tol > 0)) c->tol = 1.0;
  FF_TRY(bones(r, s, c, ctx));
  FF_TRY(bundles(r, c, ctx));
  FF_TRY(regions(r, c, ctx));
  FF_TRY(match_elements(r, s, c, ctx));
cleanup:
  if (err) ff_compare_free(c);
  return err;
}
