/* Writing a comparison of two results (footfe/sites.h, docs/sites.md "Comparison"):
 * compare_bones.csv, compare_sites.csv, compare_forces.csv, difference.vtu (AFTER's matched
 * elements with both von Mises and their difference), pictures of the difference on the bones,
 * and compare.md, written last. On an error the files already written are removed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/foot.h"
#include "footfe/io.h"
#include "footfe/mesh.h"
#include "footfe/model.h"
#include "footfe/plot.h"
#include "footfe/sites.h"
#include "post/sites_private.h"

static const char *change_name(int c) {
  static const char *const n[4] = {"same", "appears", "vanishes", "moves"};
  return c >= 0 && c < 4 ? n[c] : "?";
}

/* Change in percent of the before value (NaN when before is 0). */
static double pct(double before, double after) { return before != 0 ? 100.0 * (after - before) / fabs(before) : NAN; }

static void put_num(FILE *f, int have, const char *fmt, double v) {
  if (have && isfinite(v)) fprintf(f, fmt, v);
}

/* ---- CSV tables --------------------------------------------------------------------------- */

static int write_bones(const char *path, const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f, "# footfe compare: per bone the largest element von Mises (max) and the highest robust figure before and "
             "after (docs/sites.md). Units: MPa, %%; empty where a bone is absent.\n");
  fprintf(f, "bone,in_before,in_after,max_before_mpa,max_after_mpa,max_change_mpa,max_change_pct,robust_before_mpa,"
             "robust_after_mpa,robust_change_mpa,robust_change_pct\n");
  for (int i = 0; i < c->nbone; i++) {
    const ff_compare_bone *B = &c->bone[i];
    int both = B->in[0] && B->in[1];
    fprintf(f, "%s,%d,%d,", B->name, B->in[0], B->in[1]);
    put_num(f, B->in[0], "%.4f", B->max[0]);
    fputc(',', f);
    put_num(f, B->in[1], "%.4f", B->max[1]);
    fputc(',', f);
    put_num(f, both, "%.4f", B->max[1] - B->max[0]);
    fputc(',', f);
    put_num(f, both, "%.2f", pct(B->max[0], B->max[1]));
    fputc(',', f);
    put_num(f, B->in[0], "%.4f", B->robust[0]);
    fputc(',', f);
    put_num(f, B->in[1], "%.4f", B->robust[1]);
    fputc(',', f);
    put_num(f, both, "%.4f", B->robust[1] - B->robust[0]);
    fputc(',', f);
    put_num(f, both, "%.2f", pct(B->robust[0], B->robust[1]));
    fputc('\n', f);
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

static int write_sites(const char *path, const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f, "# footfe compare: every (bone, aspect) site (docs/sites.md). change: among elevated sites, appears "
             "(elevated after only), vanishes (before only), moves (both, more than %.0f mm apart in the foot frame), "
             "same. Units: MPa, %%, mm.\n", FF_SITE_MOVE_MM);
  fprintf(f, "bone,aspect,change,elevated_before,elevated_after,robust_before_mpa,robust_after_mpa,robust_change_mpa,"
             "robust_change_pct,max_before_mpa,max_after_mpa,distance_mm\n");
  for (int i = 0; i < c->nsite; i++) {
    const ff_compare_site *S = &c->site[i];
    int both = S->in[0] && S->in[1];
    fprintf(f, "%s,%s,%s,%d,%d,", S->bone, ff_post_aspect_name(S->aspect), change_name(S->change), S->elevated[0],
            S->elevated[1]);
    put_num(f, S->in[0], "%.4f", S->robust[0]);
    fputc(',', f);
    put_num(f, S->in[1], "%.4f", S->robust[1]);
    fputc(',', f);
    put_num(f, both, "%.4f", S->robust[1] - S->robust[0]);
    fputc(',', f);
    put_num(f, both, "%.2f", pct(S->robust[0], S->robust[1]));
    fputc(',', f);
    put_num(f, S->in[0], "%.4f", S->max[0]);
    fputc(',', f);
    put_num(f, S->in[1], "%.4f", S->max[1]);
    fputc(',', f);
    put_num(f, both, "%.2f", S->dist);
    fputc('\n', f);
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

static void force_row(FILE *f, const char *kind, const char *name, const char *unit, int in0, int in1, double v0,
                      double v1) {
  fprintf(f, "%s,%s,%s,", kind, name, unit);
  put_num(f, in0, "%.4f", v0);
  fputc(',', f);
  put_num(f, in1, "%.4f", v1);
  fputc(',', f);
  put_num(f, in0 && in1, "%.4f", v1 - v0);
  fputc(',', f);
  put_num(f, in0 && in1, "%.2f", pct(v0, v1));
  fputc('\n', f);
}

static int write_forces(const char *path, const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f,
          "# footfe compare: ground reaction, plantar pressure and contact area, plantar region forces, ligament and "
          "fascia bundle forces (sum of the bundle's rod forces, tension +) before and after (docs/sites.md).\n");
  fprintf(f, "kind,name,unit,before,after,change,change_pct\n");
  static const char *const axis[3] = {"ground_x", "ground_y", "ground_z"};
  for (int i = 0; i < 3; i++)
    force_row(f, "ground_reaction", axis[i], "N", c->has_grf[0], c->has_grf[1], c->grf[0][i], c->grf[1][i]);
  force_row(f, "plantar", "peak_pressure", "MPa", c->has_plantar[0], c->has_plantar[1], c->plantar_peak[0],
            c->plantar_peak[1]);
  force_row(f, "plantar", "contact_area", "mm2", c->has_plantar[0], c->has_plantar[1], c->contact_area[0],
            c->contact_area[1]);
  for (int i = 0; i < c->nregion; i++)
    force_row(f, "plantar_region", c->region[i].name, "N", c->region[i].in[0], c->region[i].in[1], c->region[i].v[0],
              c->region[i].v[1]);
  for (int i = 0; i < c->nbundle; i++)
    force_row(f, c->bundle_fascia[i] ? "fascia" : "ligament", c->bundle[i].name, "N", c->bundle[i].in[0],
              c->bundle[i].in[1], c->bundle[i].v[0], c->bundle[i].v[1]);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

/* ---- difference.vtu ----------------------------------------------------------------------- */

static int write_vtu(const char *path, const ff_result_dir *B, const ff_sites *sb, const ff_result_dir *A,
                     const ff_sites *sa, const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  int *hex = NULL, *bone = NULL, *tissue = NULL, *keep = NULL;
  double *vb = NULL, *va = NULL, *dv = NULL, *dp = NULL, *rb = NULL, *ra = NULL, *dr = NULL, *dist = NULL;
  ff_model m;
  ff_model_init(&m);
  const int n = c->nmatched;
  FF_CALLOC(ctx, hex, 8 * (size_t)n);
  FF_CALLOC(ctx, bone, n);
  FF_CALLOC(ctx, tissue, n);
  FF_CALLOC(ctx, vb, n);
  FF_CALLOC(ctx, va, n);
  FF_CALLOC(ctx, dv, n);
  FF_CALLOC(ctx, dp, n);
  FF_CALLOC(ctx, rb, n);
  FF_CALLOC(ctx, ra, n);
  FF_CALLOC(ctx, dr, n);
  FF_CALLOC(ctx, dist, n);
  int k = 0;
  for (int e = 0; e < A->nhex; e++) {
    int f = c->match[e];
    if (f < 0) continue;
    memcpy(hex + 8 * (size_t)k, A->hex + 8 * (size_t)e, 8 * sizeof(int));
    bone[k] = A->bone[e], tissue[k] = A->tissue[e];
    vb[k] = B->vm[f], va[k] = A->vm[e], dv[k] = va[k] - vb[k];
    dp[k] = vb[k] > 0 ? 100 * dv[k] / vb[k] : NAN;
    rb[k] = sb->robust[f], ra[k] = sa->robust[e], dr[k] = ra[k] - rb[k];
    dist[k] = c->match_dist[e];
    k++;
  }
  m.nnode = A->nnode;
  m.x = A->x;
  m.nhex = n;
  m.hex = hex;
  ff_field fields[] = {{"von_mises_before", 1, 1, 0, vb}, {"von_mises_after", 1, 1, 0, va},
                       {"delta_von_mises", 1, 1, 0, dv},  {"delta_von_mises_pct", 1, 1, 0, dp},
                       {"robust_before", 1, 1, 0, rb},    {"robust_after", 1, 1, 0, ra},
                       {"delta_robust", 1, 1, 0, dr},     {"match_distance", 1, 1, 0, dist},
                       {"bone", 1, 1, 1, bone},           {"tissue", 1, 1, 1, tissue}};
  FF_TRY(ff_vtu_write(path, &m, NULL, fields, (int)(sizeof(fields) / sizeof(fields[0])), ctx));
cleanup:
  free(hex);
  free(bone);
  free(tissue);
  free(keep);
  free(vb);
  free(va);
  free(dv);
  free(dp);
  free(rb);
  free(ra);
  free(dr);
  free(dist);
  return err;
}

/* ---- pictures ----------------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The bones of AFTER's matched elements coloured by after - before von Mises. */
static int delta_picture(const char *path, ff_view view, const ff_result_dir *B, const ff_result_dir *A,
                         const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK, *quad = NULL, *own = NULL, nq = 0;
  unsigned char *keep = NULL;
  double *xyz = NULL, *val = NULL, *tmp = NULL;
  FF_CALLOC(ctx, keep, A->nhex);
  for (int e = 0; e < A->nhex; e++) keep[e] = c->match[e] >= 0;
  FF_TRY(ff_post_bone_faces(A, -1, keep, &quad, &own, &nq, ctx));
  if (!nq) goto cleanup;
  int nv = 0;
  FF_TRY(ff_post_face_nodes(A, quad, nq, &xyz, &nv, ctx));
  FF_CALLOC(ctx, val, nq);
  FF_CALLOC(ctx, tmp, nq);
  for (int q = 0; q < nq; q++) val[q] = A->vm[own[q]] - B->vm[c->match[own[q]]], tmp[q] = fabs(val[q]);
  qsort(tmp, (size_t)nq, sizeof(double), cmp_double);
  double a = tmp[(int)floor(0.99 * (nq - 1))];
  if (!(a > 0)) a = 1e-3;
  char title[512];
  snprintf(title, sizeof(title), "%s - %s: after - before von Mises on the bones (MPa), %s view", A->name, B->name,
           ff_view_name(view));
  ff_view_surface s = {.nnode = nv, .xyz = xyz, .nface = nq, .face = quad, .value = val};
  ff_view_opts o;
  ff_view_opts_default(&o);
  o.view = view;
  o.title = title;
  o.value_label = "after - before von Mises (MPa)";
  o.vmin = -a, o.vmax = a;
  o.diverging = 1; /* grey where nothing changed, blue where the stress fell, red where it rose */
  FF_TRY(ff_view_write_png(path, &s, &o, NULL, ctx));
cleanup:
  free(quad);
  free(own);
  free(keep);
  free(xyz);
  free(val);
  free(tmp);
  return err;
}

static int copy_file(const char *from, const char *to, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FILE *in = fopen(from, "rb");
  if (!in) return FF_OK; /* optional */
  FF_TRY(ff_outfile_open(&out, to, ctx));
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), in)) > 0)
    FF_CHECK(ctx, fwrite(buf, 1, n, out.fp) == n, FF_ERR_IO, "%s: write failed", to);
  FF_CHECK(ctx, !ferror(in), FF_ERR_IO, "%s: read failed", from);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  fclose(in);
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

/* ---- compare.md --------------------------------------------------------------------------- */

typedef struct ranked {
  int i;
  double key;
} ranked;

static int by_key(const void *a, const void *b) {
  const ranked *x = a, *y = b;
  if (x->key != y->key) return x->key < y->key ? 1 : -1;
  return x->i - y->i;
}

static void fmt_pct(char *buf, size_t n, double before, double after) {
  double p = pct(before, after);
  if (isfinite(p)) snprintf(buf, n, "%+.1f %%", p);
  else snprintf(buf, n, "-");
}

static void md_header(FILE *f, const ff_result_dir *B, const ff_sites *sb, const ff_result_dir *A, const ff_sites *sa,
                      const ff_compare *c) {
  int nb = 0, na = 0;
  for (int e = 0; e < B->nhex; e++) nb += B->bone[e] >= 0;
  for (int e = 0; e < A->nhex; e++) na += A->bone[e] >= 0;
  fprintf(f, "# Comparison: %s -> %s\n\n", B->name, A->name);
  fprintf(f, "| | before | after |\n|---|---|---|\n");
  fprintf(f, "| result | `%s` | `%s` |\n| case | %s | %s |\n", B->dir, A->dir, B->name, A->name);
  fprintf(f, "| subphase | %s | %s |\n", B->subphase ? B->subphase : "-", A->subphase ? A->subphase : "-");
  fprintf(f, "| converged | %s | %s |\n", B->converged ? "yes" : "**no**", A->converged ? "yes" : "**no**");
  if (B->surgery || A->surgery)
    fprintf(f, "| surgery | %s%s%s | %s%s%s |\n", B->surgery ? "`" : "", B->surgery ? B->surgery : "none",
            B->surgery ? "`" : "", A->surgery ? "`" : "", A->surgery ? A->surgery : "none", A->surgery ? "`" : "");
  fprintf(f, "| element size h (mm) | %.2f | %.2f |\n| hex8 (bone) | %d (%d) | %d (%d) |\n\n", sb->h, sa->h, B->nhex,
          nb, A->nhex, na);
  fprintf(f, "Units MPa, N, mm. Changes are after - before (%% of before). Elements are matched by position: each "
             "element of AFTER to the element of BEFORE of the same tissue and bone whose centroid is nearest in the "
             "foot frame, within %.2f mm (the larger element size): %d of %d elements of AFTER matched (%d of %d bone "
             "elements); largest |change| of element von Mises on the bones %.3f MPa. The difference field is "
             "`difference.vtu`. Rules: docs/sites.md.\n\n",
          c->tol, c->nmatched, A->nhex, c->nmatched_bone, na, c->max_abs_delta);
}

static void md_bones(FILE *f, const ff_compare *c) {
  char p1[32], p2[32];
  fprintf(f, "## Bones\n\n| bone | max before | max after | change | robust before | robust after | change |\n"
             "|---|---:|---:|---:|---:|---:|---:|\n");
  for (int i = 0; i < c->nbone; i++) {
    const ff_compare_bone *B = &c->bone[i];
    if (!B->in[0] && !B->in[1]) continue;
    if (B->in[0] && B->in[1]) {
      fmt_pct(p1, sizeof(p1), B->max[0], B->max[1]);
      fmt_pct(p2, sizeof(p2), B->robust[0], B->robust[1]);
      fprintf(f, "| %s | %.2f | %.2f | %+.2f (%s) | %.2f | %.2f | %+.2f (%s) |\n", B->name, B->max[0], B->max[1],
              B->max[1] - B->max[0], p1, B->robust[0], B->robust[1], B->robust[1] - B->robust[0], p2);
    } else {
      fprintf(f, "| %s | %s | %s | %s | %s | %s | |\n", B->name, B->in[0] ? "present" : "-", B->in[1] ? "present" : "-",
              B->in[0] ? "removed" : "added", "", "");
    }
  }
  fprintf(f, "\n");
}

static void md_sites(FILE *f, const ff_compare *c) {
  int n[4] = {0};
  for (int i = 0; i < c->nsite; i++) n[c->site[i].change]++;
  fprintf(f,
          "## Sites\n\nAmong the elevated sites (docs/sites.md): %d appear, %d vanish, %d move (same bone and aspect, "
          "more than %.0f mm apart). `compare_sites.csv` lists every site.\n\n",
          n[FF_SITE_APPEARS], n[FF_SITE_VANISHES], n[FF_SITE_MOVES], FF_SITE_MOVE_MM);
  if (n[1] + n[2] + n[3]) {
    fprintf(
        f, "| bone | aspect | change | robust before | robust after | distance (mm) |\n|---|---|---|---:|---:|---:|\n");
    for (int i = 0; i < c->nsite; i++) {
      const ff_compare_site *S = &c->site[i];
      if (S->change == FF_SITE_SAME) continue;
      char d[32] = "-";
      if (isfinite(S->dist)) snprintf(d, sizeof(d), "%.1f", S->dist);
      fprintf(f, "| %s | %s | %s | %.2f | %.2f | %s |\n", S->bone, ff_post_aspect_name(S->aspect),
              change_name(S->change), S->robust[0], S->robust[1], d);
    }
    fprintf(f, "\n");
  }
}

static int md_largest(FILE *f, const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  ranked *rk = NULL;
  char p[32];
  int n = c->nsite > c->nregion ? c->nsite : c->nregion;
  FF_CALLOC(ctx, rk, n + 1);
  int k = 0;
  for (int i = 0; i < c->nsite; i++)
    if (c->site[i].in[0] && c->site[i].in[1])
      rk[k].i = i, rk[k++].key = fabs(c->site[i].robust[1] - c->site[i].robust[0]);
  qsort(rk, (size_t)k, sizeof(ranked), by_key);
  fprintf(
      f,
      "## Largest changes\n\nBone aspects by the change of their robust figure:\n\n| bone | aspect | before | after "
      "| change |\n|---|---|---:|---:|---:|\n");
  for (int j = 0; j < k && j < 10; j++) {
    const ff_compare_site *S = &c->site[rk[j].i];
    fmt_pct(p, sizeof(p), S->robust[0], S->robust[1]);
    fprintf(f, "| %s | %s | %.2f | %.2f | %+.2f (%s) |\n", S->bone, ff_post_aspect_name(S->aspect), S->robust[0],
            S->robust[1], S->robust[1] - S->robust[0], p);
  }
  k = 0;
  for (int i = 0; i < c->nregion; i++)
    if (c->region[i].in[0] && c->region[i].in[1])
      rk[k].i = i, rk[k++].key = fabs(c->region[i].v[1] - c->region[i].v[0]);
  qsort(rk, (size_t)k, sizeof(ranked), by_key);
  fprintf(f, "\nPlantar regions by the change of their force:\n\n| region | before (N) | after (N) | change |\n"
             "|---|---:|---:|---:|\n");
  for (int j = 0; j < k; j++) {
    const ff_compare_value *V = &c->region[rk[j].i];
    fmt_pct(p, sizeof(p), V->v[0], V->v[1]);
    fprintf(f, "| %s | %.1f | %.1f | %+.1f (%s) |\n", V->name, V->v[0], V->v[1], V->v[1] - V->v[0], p);
  }
  fprintf(f, "\n");
cleanup:
  free(rk);
  return err;
}

static void md_forces(FILE *f, const ff_compare *c) {
  char p[32];
  fprintf(f, "## Ground reaction and plantar pressure\n\n| | before | after | change |\n|---|---:|---:|---:|\n");
  static const char *const axis[3] = {"x", "y", "z"};
  if (c->has_grf[0] && c->has_grf[1])
    for (int i = 0; i < 3; i++) {
      fmt_pct(p, sizeof(p), c->grf[0][i], c->grf[1][i]);
      fprintf(f, "| ground reaction %s (N) | %.1f | %.1f | %+.1f (%s) |\n", axis[i], c->grf[0][i], c->grf[1][i],
              c->grf[1][i] - c->grf[0][i], p);
    }
  if (c->has_plantar[0] && c->has_plantar[1]) {
    fmt_pct(p, sizeof(p), c->plantar_peak[0], c->plantar_peak[1]);
    fprintf(f, "| peak plantar pressure (kPa) | %.0f | %.0f | %+.0f (%s) |\n", 1e3 * c->plantar_peak[0],
            1e3 * c->plantar_peak[1], 1e3 * (c->plantar_peak[1] - c->plantar_peak[0]), p);
    fmt_pct(p, sizeof(p), c->contact_area[0], c->contact_area[1]);
    fprintf(f, "| contact area (mm^2) | %.0f | %.0f | %+.0f (%s) |\n", c->contact_area[0], c->contact_area[1],
            c->contact_area[1] - c->contact_area[0], p);
  }
  fprintf(f, "\n## Ligament and fascia bundles\n\nForce of each bundle: the sum of its rods' axial forces (N, tension "
             "+).\n\n| bundle | before (N) | after (N) | change |\n|---|---:|---:|---:|\n");
  for (int i = 0; i < c->nbundle; i++) {
    const ff_compare_value *V = &c->bundle[i];
    if (V->in[0] && V->in[1]) {
      fmt_pct(p, sizeof(p), V->v[0], V->v[1]);
      fprintf(f, "| %s%s | %.1f | %.1f | %+.1f (%s) |\n", V->name, c->bundle_fascia[i] ? " (fascia)" : "", V->v[0],
              V->v[1], V->v[1] - V->v[0], p);
    } else {
      fprintf(f, "| %s%s | %s | %s | %s |\n", V->name, c->bundle_fascia[i] ? " (fascia)" : "",
              V->in[0] ? "" : "absent", V->in[1] ? "" : "absent", V->in[0] ? "removed" : "added");
    }
  }
  fprintf(f, "\n");
}

static int write_md(const char *path, const ff_result_dir *B, const ff_sites *sb, const ff_result_dir *A,
                    const ff_sites *sa, const ff_compare *c, int npic, const char *const *pics, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  md_header(f, B, sb, A, sa, c);
  md_bones(f, c);
  md_sites(f, c);
  FF_TRY(md_largest(f, c, ctx));
  md_forces(f, c);
  if (npic) {
    fprintf(f, "## Pictures\n\n");
    for (int i = 0; i < npic; i++) fprintf(f, "![%s](%s)\n", pics[i], pics[i]);
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

int ff_compare_write(const char *dir, const ff_result_dir *before, const ff_sites *sb, const ff_result_dir *after,
                     const ff_sites *sa, const ff_compare *c, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096], from[4096];
  ff_post_written w = {0};
  const char *pics[8];
  int npic = 0;
  static const char *const csv[3] = {"compare_bones.csv", "compare_sites.csv", "compare_forces.csv"};
  int (*const writer[3])(const char *, const ff_compare *, ff_ctx *) = {write_bones, write_sites, write_forces};
  for (int k = 0; k < 3; k++) {
    snprintf(path, sizeof(path), "%s/%s", dir, csv[k]);
    FF_TRY(writer[k](path, c, ctx));
    FF_TRY(ff_post_written_add(&w, path, ctx));
  }
  snprintf(path, sizeof(path), "%s/difference.vtu", dir);
  FF_TRY(write_vtu(path, before, sb, after, sa, c, ctx));
  FF_TRY(ff_post_written_add(&w, path, ctx));
  static const ff_view views[4] = {FF_VIEW_MEDIAL, FF_VIEW_LATERAL, FF_VIEW_DORSAL, FF_VIEW_PLANTAR};
  static const char *const vnames[4] = {"compare_delta_medial.png", "compare_delta_lateral.png",
                                        "compare_delta_dorsal.png", "compare_delta_plantar.png"};
  for (int k = 0; c->nmatched_bone > 0 && k < 4; k++) {
    snprintf(path, sizeof(path), "%s/%s", dir, vnames[k]);
    FF_TRY(delta_picture(path, views[k], before, after, c, ctx));
    FF_TRY(ff_post_written_add(&w, path, ctx));
    pics[npic++] = vnames[k];
  }
  static const char *const pp[2] = {"before_plantar_pressure.png", "after_plantar_pressure.png"};
  const ff_result_dir *rr[2] = {before, after};
  for (int k = 0; k < 2; k++) {
    snprintf(from, sizeof(from), "%s/plantar_pressure.png", rr[k]->dir);
    snprintf(path, sizeof(path), "%s/%s", dir, pp[k]);
    FILE *probe = fopen(from, "rb");
    if (!probe) continue;
    fclose(probe);
    FF_TRY(copy_file(from, path, ctx));
    FF_TRY(ff_post_written_add(&w, path, ctx));
    pics[npic++] = pp[k];
  }
  snprintf(path, sizeof(path), "%s/compare.md", dir);
  FF_TRY(write_md(path, before, sb, after, sa, c, npic, pics, ctx));
cleanup:
  if (err) ff_post_written_remove(&w);
  ff_post_written_free(&w);
  return err;
}
