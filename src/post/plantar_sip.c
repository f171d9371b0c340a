/* The dynamic Stress Intensity Parameters of seed 001 (Gefen et al. 2000, eqs. 3-7 and Fig. 5)
 * from a sensor grid (see footfe/plantar.h; every choice is argued in docs/plantar.md):
 *   h    = sigma_sharp_h / sigma_avg   the maximal 2x2 block of heel contact sensors
 *   m    = sigma_min_m / sigma_avg     the minimally loaded transverse strip under the arch
 *                                      (or / peak pressure, eq. 4's literal sigma_max)
 *   f    = sigma_mh / sigma_avg        the two adjacent maximally loaded strips under the heads
 *   e_h  = 1/2 - d_h / w_h,  e_mh = 1/2 - d_mh / w_mh   COP eccentricity, + = medial (+y)
 * sigma_avg = load / contact area. A transverse strip is one sensor column (fixed x), its
 * pressure the mean of its contact sensors in the region. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "post/plantar_private.h"

static const char *const sip_names[FF_NSIP] = {"h", "m", "f", "e_h", "e_mh"};

const char *ff_sip_name(ff_sip_kind k) { return (k >= 0 && k < FF_NSIP) ? sip_names[k] : NULL; }

void ff_sip_opts_default(ff_sip_opts *o) {
  o->heel = "heel";
  o->arch = "midfoot";
  o->heads_prefix = "metatarsal_head_";
  o->m_denominator = FF_SIP_M_OVER_AVG;
  o->strip_by_load = 0;
  o->load = 0.0;
}

/* Sensor k belongs to the region set `in` (one flag per region) and is in contact. */
static int in_set(const ff_plantar_grid *g, const unsigned char *in, long k) {
  return g->contact[k] && g->region[k] >= 0 && in[g->region[k]];
}

/* First and last row of column i (and i + 1 when two) holding a sensor of the set; contact only
 * if contact_only. */
static void strip_rows(const ff_plantar_grid *g, const unsigned char *in, int i, int ncol, int contact_only, int rows[2]) {
  rows[0] = g->ny, rows[1] = -1;
  for (int c = i; c < i + ncol; c++)
    for (int j = 0; j < g->ny; j++) {
      long k = (long)j * g->nx + c;
      int r = g->region[k];
      if (r < 0 || !in[r] || (contact_only && !g->contact[k])) continue;
      if (j < rows[0]) rows[0] = j;
      if (j > rows[1]) rows[1] = j;
    }
}

/* Sum and count of the contact sensors of column i in the set. */
static int strip_sum(const ff_plantar_grid *g, const unsigned char *in, int i, double *sum) {
  int n = 0;
  *sum = 0.0;
  for (int j = 0; j < g->ny; j++) {
    long k = (long)j * g->nx + i;
    if (in_set(g, in, k)) *sum += g->pressure[k], n++;
  }
  return n;
}

static void sip_absent(ff_sip *s, ff_sip_kind k, const char *why) {
  s->value[k] = NAN;
  s->defined[k] = 0;
  s->why[k] = why;
}

static void sip_set(ff_sip *s, ff_sip_kind k, double v) {
  s->value[k] = v;
  s->defined[k] = 1;
  s->why[k] = NULL;
}

/* h: the 2x2 block of adjacent heel contact sensors with the largest mean. */
static void sip_heel_sharpness(const ff_plantar_grid *g, const unsigned char *heel, ff_sip *s) {
  double best = -1.0;
  for (int j = 0; j + 1 < g->ny; j++)
    for (int i = 0; i + 1 < g->nx; i++) {
      long k = (long)j * g->nx + i, kk[4] = {k, k + 1, k + g->nx, k + g->nx + 1};
      double sum = 0.0;
      int ok = 1;
      for (int a = 0; a < 4 && ok; a++) ok = in_set(g, heel, kk[a]), sum += g->pressure[kk[a]];
      if (ok && 0.25 * sum > best) best = 0.25 * sum, s->sharp_i = i, s->sharp_j = j;
    }
  if (best < 0) {
    sip_absent(s, FF_SIP_H, "no 2 x 2 block of heel sensors in contact");
    return;
  }
  s->sigma_sharp_h = best;
  sip_set(s, FF_SIP_H, best / s->sigma_avg);
}

/* m: the minimally loaded strip between the first and the last column with arch contact; a
 * column between them without arch contact is a strip of zero pressure (a broken footprint).
 * "Minimally loaded": the lowest mean pressure, or (by_load) the least force. */
static void sip_arch_minimum(const ff_plantar_grid *g, const unsigned char *arch, const ff_sip_opts *o, ff_sip *s) {
  int first = -1, last = -1;
  double sum;
  for (int i = 0; i < g->nx; i++)
    if (strip_sum(g, arch, i, &sum) > 0) {
      if (first < 0) first = i;
      last = i;
    }
  if (first < 0) {
    sip_absent(s, FF_SIP_M, "no arch sensor in contact");
    return;
  }
  double best = INFINITY;
  for (int i = first; i <= last; i++) {
    int n = strip_sum(g, arch, i, &sum);
    double mean = n > 0 ? sum / n : 0.0, score = o->strip_by_load ? sum : mean;
    if (score < best) best = score, s->min_strip_i = i, s->sigma_min_m = mean;
  }
  strip_rows(g, arch, s->min_strip_i, 1, 0, s->min_strip_j);
  sip_set(s, FF_SIP_M, s->sigma_min_m / (o->m_denominator == FF_SIP_M_OVER_PEAK ? g->peak : s->sigma_avg));
}

/* f: the pair of adjacent columns, each with head contact, whose contact sensors together have
 * the largest mean pressure, or (by_load) carry the most force. */
static void sip_heads_pressure(const ff_plantar_grid *g, const unsigned char *heads, int by_load, ff_sip *s) {
  double best = -1.0, sa, sb;
  for (int i = 0; i + 1 < g->nx; i++) {
    int na = strip_sum(g, heads, i, &sa), nb = strip_sum(g, heads, i + 1, &sb);
    if (na == 0 || nb == 0) continue;
    double mean = (sa + sb) / (na + nb), score = by_load ? sa + sb : mean;
    if (score > best) best = score, s->mh_strip_i = i, s->sigma_mh = mean;
  }
  if (best < 0) {
    sip_absent(s, FF_SIP_F, "no two adjacent transverse strips of metatarsal-head sensors in contact");
    return;
  }
  strip_rows(g, heads, s->mh_strip_i, 2, 1, s->mh_strip_j);
  sip_set(s, FF_SIP_F, s->sigma_mh / s->sigma_avg);
}

/* e = 1/2 - d / w over the contact sensors of a set: w their transverse extent (sensor edges),
 * d the distance of their centre of pressure from the medial (+y) edge. 0 if no contact. */
static int eccentricity(const ff_plantar_grid *g, const unsigned char *in, double *w, double *d, double cop[2]) {
  int jmin = g->ny, jmax = -1;
  double f = 0, mx = 0, my = 0, s2 = g->pitch * g->pitch;
  for (long k = 0; k < (long)g->nx * g->ny; k++) {
    if (!in_set(g, in, k)) continue;
    int j = (int)(k / g->nx);
    if (j < jmin) jmin = j;
    if (j > jmax) jmax = j;
    f += g->pressure[k] * s2, mx += g->moment[2 * k], my += g->moment[2 * k + 1];
  }
  if (jmax < 0 || !(f > 0)) return 0;
  cop[0] = mx / f, cop[1] = my / f;
  *w = (jmax - jmin + 1) * g->pitch;
  *d = g->y0 + (jmax + 1) * g->pitch - cop[1];
  return 1;
}

static void sip_eccentricities(const ff_plantar_grid *g, const unsigned char *heel, const unsigned char *heads, ff_sip *s) {
  if (eccentricity(g, heel, &s->w_h, &s->d_h, s->cop_h)) sip_set(s, FF_SIP_E_H, 0.5 - s->d_h / s->w_h);
  else sip_absent(s, FF_SIP_E_H, "no heel sensor in contact");
  if (eccentricity(g, heads, &s->w_mh, &s->d_mh, s->cop_mh)) sip_set(s, FF_SIP_E_MH, 0.5 - s->d_mh / s->w_mh);
  else sip_absent(s, FF_SIP_E_MH, "no metatarsal-head sensor in contact");
}

/* The region flags of heel, arch and heads; FF_ERR_INPUT naming a region the grid lacks. */
static int sip_regions(const ff_plantar_grid *g, const ff_sip_opts *o, unsigned char *heel, unsigned char *arch,
                       unsigned char *heads, ff_ctx *ctx) {
  int err = FF_OK;
  int h = ff_plantar_region_index(g, o->heel), a = ff_plantar_region_index(g, o->arch), nh = 0;
  FF_CHECK(ctx, h >= 0, FF_ERR_INPUT, "SIP: the grid has no region '%s' (the heel)", o->heel ? o->heel : "(null)");
  FF_CHECK(ctx, a >= 0, FF_ERR_INPUT, "SIP: the grid has no region '%s' (the arch)", o->arch ? o->arch : "(null)");
  FF_CHECK(ctx, o->heads_prefix && o->heads_prefix[0], FF_ERR_INPUT, "SIP: no metatarsal-head region prefix");
  size_t lp = strlen(o->heads_prefix);
  for (int r = 0; r < g->nregion; r++) {
    heel[r] = r == h, arch[r] = r == a;
    heads[r] = strncmp(g->regions[r].name, o->heads_prefix, lp) == 0;
    nh += heads[r];
  }
  FF_CHECK(ctx, nh > 0, FF_ERR_INPUT, "SIP: the grid has no region named '%s...' (the metatarsal heads)", o->heads_prefix);
cleanup:
  return err;
}

int ff_sip_compute(const ff_plantar_grid *g, const ff_sip_opts *o, ff_sip *sip, ff_ctx *ctx) {
  int err = FF_OK;
  ff_sip_opts def;
  unsigned char *flags = NULL;
  if (!o) ff_sip_opts_default(&def), o = &def;
  memset(sip, 0, sizeof(*sip));
  sip->sigma_avg = sip->sigma_sharp_h = sip->sigma_min_m = sip->sigma_mh = NAN;
  sip->sharp_i = sip->sharp_j = sip->min_strip_i = sip->mh_strip_i = -1;
  sip->min_strip_j[0] = sip->min_strip_j[1] = sip->mh_strip_j[0] = sip->mh_strip_j[1] = -1;
  sip->w_h = sip->d_h = sip->w_mh = sip->d_mh = NAN;
  for (int k = 0; k < FF_NSIP; k++) sip_absent(sip, (ff_sip_kind)k, "no sensor in contact");
  FF_CHECK(ctx, isfinite(o->load) && o->load >= 0, FF_ERR_INPUT, "SIP: load %g N (expected >= 0)", o->load);
  FF_CALLOC(ctx, flags, 3 * (g->nregion > 0 ? g->nregion : 1));
  unsigned char *heel = flags, *arch = flags + g->nregion, *heads = flags + 2 * g->nregion;
  FF_TRY(sip_regions(g, o, heel, arch, heads, ctx));
  if (g->ncontact == 0) goto cleanup;
  sip->sigma_avg = (o->load > 0 ? o->load : g->force) / g->contact_area;
  sip_heel_sharpness(g, heel, sip);
  sip_arch_minimum(g, arch, o, sip);
  sip_heads_pressure(g, heads, o->strip_by_load, sip);
  sip_eccentricities(g, heel, heads, sip);
cleanup:
  free(flags);
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Student's t and the one-sample comparison of Table 3                                       */

/* A(t|nu) = P(|T| <= t) with the sign of t (Abramowitz & Stegun 26.7.3 odd nu, 26.7.4 even nu),
 * theta = atan(t / sqrt(nu)). */
static double student_a(double t, int nu) {
  double th = atan(t / sqrt((double)nu)), c = cos(th), s = sin(th), c2 = c * c;
  if (nu % 2 == 0) {
    double term = 1.0, sum = 1.0;
    for (int k = 2; k <= nu - 2; k += 2) term *= c2 * (k - 1) / k, sum += term;
    return s * sum;
  }
  if (nu == 1) return 2.0 * th / M_PI;
  double term = c, sum = c;
  for (int k = 3; k <= nu - 2; k += 2) term *= c2 * (k - 1) / k, sum += term;
  return 2.0 / M_PI * (th + s * sum);
}

double ff_student_t_cdf(double t, int nu) {
  if (nu < 1 || isnan(t)) return NAN;
  if (isinf(t)) return t > 0 ? 1.0 : 0.0;
  return 0.5 + 0.5 * student_a(t, nu);
}

double ff_student_t_quantile(double p, int nu) {
  if (nu < 1 || !(p > 0 && p < 1)) return NAN;
  double lo = -1.0, hi = 1.0;
  while (ff_student_t_cdf(lo, nu) > p) lo *= 2.0;
  while (ff_student_t_cdf(hi, nu) < p) hi *= 2.0;
  for (int it = 0; it < 300 && hi - lo > 1e-13 * fmax(1.0, fabs(lo)); it++) {
    double mid = 0.5 * (lo + hi);
    if (ff_student_t_cdf(mid, nu) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

int ff_sip_compare(double model, double mean, double sd, int n, ff_sip_comparison *out, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, n >= 2 && n <= 1000000, FF_ERR_INPUT, "SIP comparison: %d measurements (expected 2 to 10^6)", n);
  FF_CHECK(ctx, isfinite(model) && isfinite(mean) && isfinite(sd) && sd > 0, FF_ERR_INPUT,
           "SIP comparison: model %g, mean %g, sd %g (expected finite numbers and sd > 0)", model, mean, sd);
  double se = sd / sqrt((double)n);
  out->diff_sd = (model - mean) / sd;
  out->t = (model - mean) / se;
  out->t_crit = ff_student_t_quantile(0.975, n - 1);
  out->p = 1.0 - student_a(fabs(out->t), n - 1);
  out->significant = fabs(model - mean) >= out->t_crit * se;
cleanup:
  return err;
}
