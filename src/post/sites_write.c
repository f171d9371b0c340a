/* Writing the sites of a result (footfe/sites.h, docs/sites.md "Files"): sites.csv (every
 * (bone, aspect), ranked), sites_table4.csv (the seed's Table 4 rows of the subphase and what
 * footfe finds there), sites.md, and a picture per loaded bone with its sites marked. Each file
 * is written atomically; on an error the files already written are removed again. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/foot.h"
#include "footfe/io.h"
#include "footfe/plot.h"
#include "footfe/sites.h"
#include "post/sites_private.h"


/* The picture of a bone: sites_<bone>.png, the name kept to letters, digits, '_', '-' and '.'. */
static void picture_name(char *buf, size_t n, const char *bone) {
  size_t k = (size_t)snprintf(buf, n, "sites_");
  for (const char *p = bone; *p && k + 5 < n; p++) {
    char c = *p;
    int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
             (c == '.' && p != bone);
    buf[k++] = ok ? c : '_';
  }
  snprintf(buf + k, n - k, ".png");
}

static const char *landmark_name(const ff_result_labels *L, int k) { return k >= 0 ? L->landmark[k].name : ""; }

/* ---- sites.csv ---------------------------------------------------------------------------- */

static int write_csv(const char *path, const ff_sites_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  const ff_result_dir *r = rep->r;
  const ff_sites *s = rep->s;
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f, "# footfe stress sites of %s (case %s; docs/sites.md). Units: mm, MPa. One row per bone and aspect, "
             "ranked by robust_von_mises_mpa.\n", r->dir, r->name);
  fprintf(f,
          "# robust_von_mises_mpa: the largest, over the aspect's elements, of the lower median of element von "
          "Mises over the elements of the same bone and aspect within %.2f mm (widened to hold 3); x_mm,y_mm,z_mm: "
          "that element's centroid (result.vtu's frame); max_*: the largest element value and where; elevated: "
          "robust >= 0.8 x the bone's highest and >= 0.1 x the model's; attachment: an active load region or rod end "
          "within h = %.2f mm of the site or the max\n",
          s->radius, s->h);
  fprintf(f, "rank,bone,aspect,elevated,robust_von_mises_mpa,max_von_mises_mpa,x_mm,y_mm,z_mm,max_x_mm,max_y_mm,"
             "max_z_mm,third,landmark,landmark_distance_mm,attachment,elements\n");
  for (int k = 0; k < s->nsite; k++) {
    const ff_site *S = &s->site[k];
    const double *mx = s->centroid + 3 * (size_t)S->max_elem;
    fprintf(f, "%d,%s,%s,%d,%.4f,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%s,", S->rank, r->labels.bone[S->bone],
            ff_post_aspect_name(S->aspect), S->elevated, S->robust_vm, S->max_vm, S->at[0], S->at[1], S->at[2], mx[0],
            mx[1], mx[2], ff_post_third_name(S->third));
    ff_csv_put_text(f, landmark_name(&r->labels, S->landmark));
    fprintf(f, ",%.2f,", S->landmark >= 0 ? S->landmark_dist : NAN);
    ff_csv_put_text(f, landmark_name(&r->labels, S->attachment));
    fprintf(f, ",%d\n", S->nelem);
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

/* ---- sites_table4.csv --------------------------------------------------------------------- */

static int write_table4_csv(const char *path, const ff_sites_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  const ff_sites *s = rep->s;
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  fprintf(f, "# Table 4 of seed 001 (%s) for subphase %s against footfe's sites of %s (docs/sites.md). Units: MPa.\n",
          rep->table4 ? rep->table4->path : "not available", rep->r->subphase ? rep->r->subphase : "(none)",
          rep->r->dir);
  fprintf(f, "# matched: one of the row's bones carries an elevated footfe site on one of its aspects; footfe_*: that "
             "site (else the row's highest); ratio: footfe / Table 4. %d of %d rows matched.\n",
          rep->nmatched, rep->nmatch);
  fprintf(f, "subphase,bone,aspect,table4_max_von_mises_mpa,matched,footfe_bone,footfe_aspect,footfe_rank,"
             "footfe_robust_von_mises_mpa,footfe_max_von_mises_mpa,ratio_robust,ratio_max\n");
  for (int k = 0; k < rep->nmatch; k++) {
    const ff_table4_match *M = &rep->match[k];
    const ff_table4_row *row = &rep->table4->row[M->row];
    fprintf(f, "%s,%s,%s,%.2f,%d,", row->subphase, row->bone, row->aspect, row->max_vm, M->matched);
    if (M->site >= 0) {
      const ff_site *S = &s->site[M->site];
      fprintf(f, "%s,%s,%d,%.4f,%.4f,%.3f,%.3f\n", rep->r->labels.bone[S->bone], ff_post_aspect_name(S->aspect),
              S->rank, S->robust_vm, S->max_vm, M->ratio, M->ratio_max);
    } else {
      fprintf(f, ",,,,,,\n");
    }
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

/* ---- pictures ----------------------------------------------------------------------------- */

/* Screen right and up of each view in the foot frame (as footfe/plot.h documents them). */
static const double view_axes[FF_NVIEW][2][3] = {
    [FF_VIEW_MEDIAL] = {{-1, 0, 0}, {0, 0, 1}},  [FF_VIEW_LATERAL] = {{1, 0, 0}, {0, 0, 1}},
    [FF_VIEW_DORSAL] = {{1, 0, 0}, {0, 1, 0}},   [FF_VIEW_PLANTAR] = {{1, 0, 0}, {0, -1, 0}},
    [FF_VIEW_ANTERIOR] = {{0, 1, 0}, {0, 0, 1}}, [FF_VIEW_POSTERIOR] = {{0, -1, 0}, {0, 0, 1}},
};

/* The view that looks at an aspect (the ends of a bone are shown from the medial side). */
static ff_view view_of(int aspect) {
  switch (aspect) {
    case FF_BONE_ASPECT_DORSAL: return FF_VIEW_DORSAL;
    case FF_BONE_ASPECT_PLANTAR: return FF_VIEW_PLANTAR;
    case FF_BONE_ASPECT_LATERAL: return FF_VIEW_LATERAL;
    default: return FF_VIEW_MEDIAL;
  }
}

/* An arrow onto a site from outside its aspect, in the picture's plane, steered to come from above
 * or below (60 deg from the horizontal at least, its tail on the side of the bone's centre) so that
 * its label sits clear of the bone and of the picture's edges. */
static void site_arrow(const ff_sites *s, const ff_site *S, ff_view v, double len, double vec[3]) {
  double d[3];
  const double *R = view_axes[v][0], *U = view_axes[v][1], *c = s->centre + 3 * S->bone;
  ff_post_aspect_dir(s->axes + 9 * S->bone, S->aspect, d);
  double du = d[0] * U[0] + d[1] * U[1] + d[2] * U[2];
  double inward = (c[0] - S->at_foot[0]) * R[0] + (c[1] - S->at_foot[1]) * R[1] + (c[2] - S->at_foot[2]) * R[2];
  double dr = inward < 0 ? -0.45 : 0.45;
  du = du < -0.2 ? -0.89 : 0.89;
  for (int i = 0; i < 3; i++) vec[i] = -len * (dr * R[i] + du * U[i]);
}

static int bone_picture(const char *path, const ff_sites_report *rep, int b, ff_ctx *ctx) {
  int err = FF_OK;
  int *quad = NULL, *own = NULL, nq = 0;
  double *xyz = NULL, *val = NULL;
  ff_view_arrow *arrows = NULL;
  char (*labels)[64] = NULL;
  const ff_result_dir *r = rep->r;
  const ff_sites *s = rep->s;
  FF_TRY(ff_post_bone_faces(r, b, NULL, &quad, &own, &nq, ctx));
  int nv = 0;
  FF_TRY(ff_post_face_nodes(r, quad, nq, &xyz, &nv, ctx));
  FF_CALLOC(ctx, val, nq);
  for (int q = 0; q < nq; q++) val[q] = r->vm[own[q]];
  /* The bone's sites: the elevated ones, and its top site in any case. */
  const ff_site *top = NULL;
  int na = 0;
  FF_CALLOC(ctx, arrows, FF_NBONE_ASPECT);
  FF_CALLOC(ctx, labels, FF_NBONE_ASPECT);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int q = 0; q < nq; q++)
    for (int a = 0; a < 4; a++)
      for (int i = 0; i < 3; i++) {
        double c = xyz[3 * (size_t)quad[4 * q + a] + i];
        lo[i] = fmin(lo[i], c), hi[i] = fmax(hi[i], c);
      }
  double extent = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  for (int k = 0; k < s->nsite; k++) {
    const ff_site *S = &s->site[k];
    if (S->bone != b) continue;
    if (!top) top = S;
    else if (!S->elevated) continue;
    if (na >= FF_NBONE_ASPECT) break;
    na++;
  }
  ff_view view = view_of(top->aspect);
  na = 0;
  for (int k = 0; k < s->nsite; k++) {
    const ff_site *S = &s->site[k];
    if (S->bone != b || (S != top && !S->elevated) || na >= FF_NBONE_ASPECT) continue;
    snprintf(labels[na], sizeof(labels[na]), "#%d %s %.2f", S->rank, ff_post_aspect_name(S->aspect), S->robust_vm);
    memcpy(arrows[na].origin, S->at_foot, sizeof(S->at_foot));
    site_arrow(s, S, view, 1.0 + 0.45 * na, arrows[na].vector); /* staggered: labels one above another */
    arrows[na].label = labels[na];
    na++;
  }
  char title[256];
  snprintf(title, sizeof(title), "%s: %s, von Mises (MPa), %s view; sites #rank aspect robust figure", r->name,
           r->labels.bone[b], ff_view_name(view));
  ff_view_surface surf = {.nnode = nv, .xyz = xyz, .nface = nq, .face = quad, .value = val};
  ff_view_opts o;
  ff_view_opts_default(&o);
  o.view = view;
  o.title = title;
  o.value_label = "von Mises stress (MPa)";
  o.vmin = 0;
  o.vmax = s->bone_robust[b] > 0 ? s->bone_robust[b] : (s->bone_max[b] > 0 ? s->bone_max[b] : 1);
  o.arrows = arrows;
  o.narrow = na;
  o.arrow_head_at_origin = 1;
  o.arrow_scale = 0.15 * extent;
  o.edges = 1;
  FF_TRY(ff_view_write_png(path, &surf, &o, NULL, ctx));
cleanup:
  free(quad);
  free(own);
  free(xyz);
  free(val);
  free(arrows);
  free(labels);
  return err;
}

/* ---- sites.md ----------------------------------------------------------------------------- */

static void md_site_row(FILE *f, const ff_result_dir *r, const ff_site *S) {
  fprintf(f, "| %d | %s | %s | %.2f | %.2f | (%.1f, %.1f, %.1f) | %s | %s (%.1f mm) | %s |\n", S->rank,
          r->labels.bone[S->bone], ff_post_aspect_name(S->aspect), S->robust_vm, S->max_vm, S->at[0], S->at[1],
          S->at[2], ff_post_third_name(S->third), S->landmark >= 0 ? r->labels.landmark[S->landmark].name : "-",
          S->landmark >= 0 ? S->landmark_dist : 0.0, S->attachment >= 0 ? r->labels.landmark[S->attachment].name : "");
}

static int write_md(const char *path, const ff_sites_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  const ff_result_dir *r = rep->r;
  const ff_sites *s = rep->s;
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *f = out.fp;
  int nel = 0, nbone_el = 0;
  for (int e = 0; e < r->nhex; e++) nbone_el += r->bone[e] >= 0;
  for (int k = 0; k < s->nsite; k++) nel += s->site[k].elevated;
  fprintf(f, "# Stress sites: %s\n\n", r->name);
  fprintf(f, "Result `%s` (footfe %s, %s; h = %.2f mm measured on the bone elements, %d bone elements). Units mm, "
             "MPa; locations in result.vtu's frame.\n\n",
          r->dir, r->version, r->converged ? "converged" : "**did not converge: the last converged state**", s->h,
          nbone_el);
  if (r->surgery) fprintf(f, "Surgery (summary.json): `%s`.\n\n", r->surgery);
  fprintf(f,
          "Each bone is divided into six aspects around its centroid in its principal frame; for each (bone, aspect) "
          "the **max** is the largest element von Mises and the **robust** figure the largest lower median of von "
          "Mises over the elements of the bone and aspect within %.2f mm of one of them (widened to hold three; one "
          "bad element cannot set it). A site is **elevated** when its robust figure is at least 0.8 of its bone's "
          "highest and 0.1 of the "
          "model's. Rules: docs/sites.md.\n\n",
          s->radius);
  fprintf(f, "## Elevated sites\n\n%d of %d sites are elevated.\n\n", nel, s->nsite);
  fprintf(f, "| rank | bone | aspect | robust (MPa) | max (MPa) | site (mm) | along the bone | nearest landmark | "
             "attachment |\n|---:|---|---|---:|---:|---|---|---|---|\n");
  for (int k = 0; k < s->nsite; k++)
    if (s->site[k].elevated) md_site_row(f, r, &s->site[k]);
  fprintf(f, "\n## Table 4 of seed 001\n\n");
  if (!rep->table4) {
    fprintf(f, "Not compared: %s.\n\n", rep->table4_why ? rep->table4_why : "Table 4 not available");
  } else if (!r->subphase) {
    fprintf(f, "No Table 4 rows for this case: '%s' is not a stance subphase (Table 4 has rows for initial_contact, "
               "heel_strike, midstance, forefoot_contact, push_off and toe_off).\n\n", r->name);
  } else if (!rep->nmatch) {
    fprintf(f, "No Table 4 rows for this case (subphase %s).\n\n", r->subphase);
  } else {
    fprintf(f, "Subphase **%s**: **%d of %d** rows matched (a row matches when one of its bones carries an elevated "
               "site on one of its aspects). Ratio: footfe's robust (max) figure / Table 4. `sites_table4.csv`.\n\n",
            r->subphase, rep->nmatched, rep->nmatch);
    fprintf(f, "| bone | aspect | Table 4 (MPa) | matched | footfe site | rank | robust (MPa) | max (MPa) | ratio "
               "robust | ratio max |\n|---|---|---:|---|---|---:|---:|---:|---:|---:|\n");
    for (int k = 0; k < rep->nmatch; k++) {
      const ff_table4_match *M = &rep->match[k];
      const ff_table4_row *row = &rep->table4->row[M->row];
      fprintf(f, "| %s | %s | %.2f | %s | ", row->bone, row->aspect, row->max_vm,
              M->matched ? "yes" : M->nbones ? "no" : "no (bone absent)");
      if (M->site >= 0) {
        const ff_site *S = &s->site[M->site];
        fprintf(f, "%s %s | %d | %.2f | %.2f | %.2f | %.2f |\n", r->labels.bone[S->bone],
                ff_post_aspect_name(S->aspect), S->rank, S->robust_vm, S->max_vm, M->ratio, M->ratio_max);
      } else {
        fprintf(f, "- | | | | | |\n");
      }
    }
    fprintf(f, "\n");
  }
  fprintf(f,
          "## Bones\n\n| bone | elements | highest robust (MPa) | max (MPa) | picture |\n|---|---:|---:|---:|---|\n");
  for (int b = 0; b < s->nbone; b++) {
    if (!s->bone_nelem[b]) continue;
    fprintf(f, "| %s | %d | %.2f | %.2f | ", r->labels.bone[b], s->bone_nelem[b], s->bone_robust[b], s->bone_max[b]);
    char pic[300];
    picture_name(pic, sizeof(pic), r->labels.bone[b]);
    if (rep->pictures && ff_sites_bone_loaded(s, b)) fprintf(f, "[%s](%s) |\n", pic, pic);
    else fprintf(f, "- |\n");
  }
  if (rep->pictures) {
    fprintf(f, "\n## Pictures\n\nEach loaded bone (highest robust figure at least 0.1 of the model's), its element von "
               "Mises on its surface (colour scale to its highest robust figure), seen from its top site's aspect; "
               "arrows point at its elevated sites.\n\n");
    for (int b = 0; b < s->nbone; b++) {
      char pic[300];
      picture_name(pic, sizeof(pic), r->labels.bone[b]);
      if (ff_sites_bone_loaded(s, b)) fprintf(f, "![%s](%s)\n", r->labels.bone[b], pic);
    }
  }
  fprintf(f,
          "\n## All sites\n\n| rank | bone | aspect | robust (MPa) | max (MPa) | site (mm) | along the bone | nearest "
          "landmark | attachment |\n|---:|---|---|---:|---:|---|---|---|---|\n");
  for (int k = 0; k < s->nsite; k++) md_site_row(f, r, &s->site[k]);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  if (err && out.fp) ff_outfile_abort(&out);
  return err;
}

int ff_sites_write(const char *dir, const ff_sites_report *rep, ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096];
  ff_post_written w = {0};
  snprintf(path, sizeof(path), "%s/sites.csv", dir);
  FF_TRY(write_csv(path, rep, ctx));
  FF_TRY(ff_post_written_add(&w, path, ctx));
  snprintf(path, sizeof(path), "%s/sites_table4.csv", dir);
  FF_TRY(write_table4_csv(path, rep, ctx));
  FF_TRY(ff_post_written_add(&w, path, ctx));
  for (int b = 0; rep->pictures && b < rep->s->nbone; b++) {
    if (!ff_sites_bone_loaded(rep->s, b)) continue;
    char pic[300];
    picture_name(pic, sizeof(pic), rep->r->labels.bone[b]);
    snprintf(path, sizeof(path), "%s/%s", dir, pic);
    FF_TRY(bone_picture(path, rep, b, ctx));
    FF_TRY(ff_post_written_add(&w, path, ctx));
  }
  /* sites.md last: it is what says the set is complete. */
  snprintf(path, sizeof(path), "%s/sites.md", dir);
  FF_TRY(write_md(path, rep, ctx));
cleanup:
  if (err) ff_post_written_remove(&w);
  ff_post_written_free(&w);
  return err;
}
