/* Automatic alignment of a scan into footfe's frame (include/footfe/foot.h, docs/foot_model.md,
 * "Bones in a scanner's frame"): the foot stands on its tripod, the plantar tuberosity of the
 * calcaneus and the heads of the first and fifth metatarsals. x runs from the heel to between the
 * heads, z up (the talus above the tripod's plane), y medial (towards the first metatarsal): for a
 * left foot that takes a mirror, which the transform then holds (det -1). The ground is set under
 * the lowest bone point by the heel pad's thickness. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "footfe/foot.h"

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
static int unit(double *a) {
  double n = sqrt(dot(a, a));
  if (!(n > 0) || !isfinite(n)) return 0;
  for (int i = 0; i < 3; i++) a[i] /= n;
  return 1;
}

/* Area-weighted centroid of a surface's triangles. */
static void centroid(const ff_surface *s, double c[3]) {
  double w = 0;
  c[0] = c[1] = c[2] = 0;
  for (int t = 0; t < s->ntri; t++) {
    const double *a = s->x + 3 * s->tri[3 * t], *b = s->x + 3 * s->tri[3 * t + 1], *d = s->x + 3 * s->tri[3 * t + 2];
    double e1[3], e2[3], n[3];
    for (int i = 0; i < 3; i++) e1[i] = b[i] - a[i], e2[i] = d[i] - a[i];
    cross(e1, e2, n);
    double ar = 0.5 * sqrt(dot(n, n));
    for (int i = 0; i < 3; i++) c[i] += ar * (a[i] + b[i] + d[i]) / 3;
    w += ar;
  }
  for (int i = 0; i < 3; i++) c[i] = w > 0 ? c[i] / w : 0;
}

/* The vertex of s that is extreme along dir (max dir . x). */
static void extreme(const ff_surface *s, const double dir[3], double p[3]) {
  double best = -HUGE_VAL;
  for (int v = 0; v < s->nvert; v++) {
    double d = dot(dir, s->x + 3 * v);
    if (d > best) best = d, memcpy(p, s->x + 3 * v, 3 * sizeof(double));
  }
}

/* The vertex of s farthest from q. */
static void farthest(const ff_surface *s, const double q[3], double p[3]) {
  double best = -1;
  for (int v = 0; v < s->nvert; v++) {
    const double *x = s->x + 3 * v;
    double d = (x[0] - q[0]) * (x[0] - q[0]) + (x[1] - q[1]) * (x[1] - q[1]) + (x[2] - q[2]) * (x[2] - q[2]);
    if (d > best) best = d, memcpy(p, x, 3 * sizeof(double));
  }
}

int ff_foot_align(const ff_foot *f, const ff_surface *surf, double T[12], ff_foot_alignment *info, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_foot_landmarks *L = &f->landmarks;
  const int cal = L->heel, tal = L->talus, m1 = L->metatarsal[0], m5 = L->metatarsal[4];
  FF_CHECK(ctx, cal >= 0 && tal >= 0 && m1 >= 0 && m5 >= 0, FF_ERR_INPUT,
           "%s: the automatic alignment needs the heel (calcaneus), the talus and the first and fifth metatarsals "
           "('landmarks:' names them; missing: %s%s%s%s)",
           f->path, cal < 0 ? "heel " : "", tal < 0 ? "talus " : "", m1 < 0 ? "metatarsal 1 " : "", m5 < 0 ? "metatarsal 5" : "");
  double ccal[3], ctal[3], h1[3], h5[3], heel[3];
  centroid(&surf[cal], ccal);
  centroid(&surf[tal], ctal);
  /* the metatarsal heads: the ends farthest from the calcaneus; the heel: the calcaneus' end
   * farthest from them */
  farthest(&surf[m1], ccal, h1);
  farthest(&surf[m5], ccal, h5);
  double mid[3] = {0.5 * (h1[0] + h5[0]), 0.5 * (h1[1] + h5[1]), 0.5 * (h1[2] + h5[2])};
  farthest(&surf[cal], mid, heel);
  double x[3], y[3], z[3], e1[3], e5[3];
  for (int i = 0; i < 3; i++) e1[i] = h1[i] - heel[i], e5[i] = h5[i] - heel[i];
  cross(e1, e5, z);
  FF_CHECK(ctx, unit(z), FF_ERR_INPUT, "%s: the automatic alignment found the heel and the metatarsal heads in a line",
           f->path);
  double up[3] = {ctal[0] - ccal[0], ctal[1] - ccal[1], ctal[2] - ccal[2]};
  if (dot(z, up) < 0)
    for (int i = 0; i < 3; i++) z[i] = -z[i];
  /* The tripod: the lowest points of the calcaneus and of the two heads in the frame found so
   * far, their plane the ground; twice, since the lowest points move with the plane. */
  double tub[3] = {heel[0], heel[1], heel[2]}, l1[3], l5[3];
  for (int it = 0; it < 4; it++) {
    double down[3] = {-z[0], -z[1], -z[2]};
    extreme(&surf[cal], down, tub);
    /* the heads' lowest points, within their distal third (not the bases) */
    double b1 = -HUGE_VAL, b5 = -HUGE_VAL;
    double ax1[3] = {h1[0] - ccal[0], h1[1] - ccal[1], h1[2] - ccal[2]}, ax5[3] = {h5[0] - ccal[0], h5[1] - ccal[1], h5[2] - ccal[2]};
    unit(ax1), unit(ax5);
    const ff_surface *S[2] = {&surf[m1], &surf[m5]};
    double *lo[2] = {l1, l5}, *bb[2] = {&b1, &b5}, *ax[2] = {ax1, ax5}, *hd[2] = {h1, h5};
    for (int k = 0; k < 2; k++) {
      double lmin = HUGE_VAL, lmax = -HUGE_VAL;
      for (int v = 0; v < S[k]->nvert; v++) {
        double t = dot(ax[k], S[k]->x + 3 * v);
        lmin = fmin(lmin, t), lmax = fmax(lmax, t);
      }
      memcpy(lo[k], hd[k], 3 * sizeof(double));
      for (int v = 0; v < S[k]->nvert; v++) {
        const double *p = S[k]->x + 3 * v;
        if (dot(ax[k], p) < lmax - (lmax - lmin) / 3) continue;
        double d = dot(down, p);
        if (d > *bb[k]) *bb[k] = d, memcpy(lo[k], p, 3 * sizeof(double));
      }
    }
    double a[3], b[3], n[3];
    for (int i = 0; i < 3; i++) a[i] = l1[i] - tub[i], b[i] = l5[i] - tub[i];
    cross(a, b, n);
    if (!unit(n)) break;
    if (dot(n, z) < 0)
      for (int i = 0; i < 3; i++) n[i] = -n[i];
    memcpy(z, n, sizeof(n));
  }
  /* x: heel to between the heads, in the ground plane; y = z x x, then towards the first ray */
  for (int i = 0; i < 3; i++) x[i] = 0.5 * (l1[i] + l5[i]) - tub[i];
  double xz = dot(x, z);
  for (int i = 0; i < 3; i++) x[i] -= xz * z[i];
  FF_CHECK(ctx, unit(x), FF_ERR_INPUT, "%s: the automatic alignment found no heel-to-toe direction", f->path);
  cross(z, x, y);
  int mirror = 0;
  if (dot(y, h1) - dot(y, h5) < 0) {
    mirror = 1; /* the first ray lies on the -y side: a left foot, mirrored into a right one */
    for (int i = 0; i < 3; i++) y[i] = -y[i];
  }
  /* the rows of the map are x, y, z; the heel's tuberosity goes to x = 0, y = 0, and the lowest
   * bone point to the ground plus the heel pad */
  double zmin = HUGE_VAL, xmin = HUGE_VAL;
  for (int b = 0; b < f->nbone; b++)
    for (int v = 0; v < surf[b].nvert; v++) {
      const double *p = surf[b].x + 3 * v;
      zmin = fmin(zmin, dot(z, p));
      if (b == cal) xmin = fmin(xmin, dot(x, p));
    }
  const double pad = f->fat.thickness_heel > 0 ? f->fat.thickness_heel : FF_ALIGN_HEEL_PAD;
  const double *rows[3] = {x, y, z};
  const double off[3] = {-xmin, -dot(y, tub), f->fat.ground_z + pad - zmin};
  for (int r = 0; r < 3; r++) {
    for (int c = 0; c < 3; c++) T[4 * r + c] = rows[r][c];
    T[4 * r + 3] = off[r];
  }
  if (info) {
    memset(info, 0, sizeof(*info));
    info->mirrored = mirror;
    info->pad = pad;
    /* angles to the ground of the calcaneus' and the first metatarsal's long axes */
    double ec[3], em[3];
    ff_surface_long_axis(&surf[cal], ec);
    ff_surface_long_axis(&surf[m1], em);
    double sc = fabs(dot(ec, z)), sm = fabs(dot(em, z));
    info->calcaneal_pitch_deg = asin(fmin(1.0, sc)) * 180 / M_PI;
    info->mt1_declination_deg = asin(fmin(1.0, sm)) * 180 / M_PI;
  }
cleanup:
  return err;
}

int ff_foot_bone_import(const ff_foot *f, int b, ff_surface *out, ff_ctx *ctx) {
  int err = FF_OK;
  const ff_foot_bone *B = &f->bone[b];
  const double s = B->scale * f->scan.scale, *T = B->has_transform ? B->transform : NULL;
  ff_surface piece;
  ff_surface_init(&piece);
  FF_TRY(ff_surface_import(B->file, s, T, out, ctx));
  const double v0 = ff_surface_volume(out);
  for (int k = 0; k < B->nmore; k++) {
    FF_TRY(ff_surface_import(B->more[k], s, T, &piece, ctx));
    /* each piece turned the way the first one is, so that the whole is outward or inward alike */
    if ((ff_surface_volume(&piece) < 0) != (v0 < 0)) ff_surface_flip(&piece);
    FF_TRY(ff_surface_append(out, &piece, ctx));
    ff_surface_free(&piece);
  }
cleanup:
  ff_surface_free(&piece);
  if (err) ff_surface_free(out);
  return err;
}

int ff_foot_import(const ff_foot *f, ff_surface *surf, double T[12], ff_foot_alignment *info, ff_ctx *ctx) {
  int err = FF_OK;
  for (int b = 0; b < f->nbone; b++) ff_surface_init(&surf[b]);
  for (int b = 0; b < f->nbone; b++) FF_TRY(ff_foot_bone_import(f, b, &surf[b], ctx));
  double I[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  if (info) memset(info, 0, sizeof(*info));
  if (f->scan.automatic) FF_TRY(ff_foot_align(f, surf, T, info, ctx));
  else memcpy(T, f->scan.has_transform ? f->scan.transform : I, 12 * sizeof(double));
  if (f->scan.automatic || f->scan.has_transform)
    for (int b = 0; b < f->nbone; b++) ff_surface_transform(&surf[b], 1.0, T);
cleanup:
  if (err)
    for (int b = 0; b < f->nbone; b++) ff_surface_free(&surf[b]);
  return err;
}
