/* Checking a model file and its surfaces before meshing (footfe check, include/footfe/foot.h):
 * every problem found, not the first, each at the model file's line, the cheap checks first
 * (files, names), then the surfaces one by one, their placement on the ground, the pairs (overlap,
 * joint spaces, contacts that are not articulations) on spatial indexes, the attachment points. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "footfe/foot.h"

typedef struct {
  const ff_foot *f;
  const ff_foot_check_opts *o;
  ff_foot_check_report *rep;
  double t0, t_last;
} checker;

static void say(checker *C, int error, int line, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void say(checker *C, int error, int line, const char *fmt, ...) {
  char msg[1536], full[1800];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  if (line > 0) snprintf(full, sizeof(full), "%s:%d: %s: %s", C->f->path, line, error ? "error" : "warning", msg);
  else snprintf(full, sizeof(full), "%s: %s: %s", C->f->path, error ? "error" : "warning", msg);
  if (error) C->rep->nerror++;
  else C->rep->nwarning++;
  if (C->o->problem) C->o->problem(C->o->data, error, full);
}

/* A progress line for a stage that took more than a second. */
static void stage_done(checker *C, const char *what) {
  double t = ff_wtime();
  if (t - C->t_last > 1.0 && C->o->progress) {
    char line[512];
    snprintf(line, sizeof(line), "%s (%.1f s)", what, t - C->t_last);
    C->o->progress(C->o->data, line);
  }
  C->t_last = t;
}

void ff_foot_check_opts_default(ff_foot_check_opts *o) {
  memset(o, 0, sizeof(*o));
  o->h = FF_MESH_DEFAULT_H;
  o->max_gap = FF_CARTILAGE_MAX_GAP;
  o->contact_gap = 2.5;
}

int ff_foot_check(const ff_foot *f, const ff_foot_check_opts *opts, ff_foot_check_report *rep, ff_ctx *ctx) {
  int err = FF_OK, nb = f->nbone;
  ff_foot_check_opts dflt;
  if (!opts) ff_foot_check_opts_default(&dflt), opts = &dflt;
  checker C = {.f = f, .o = opts, .rep = rep, .t0 = ff_wtime()};
  C.t_last = C.t0;
  memset(rep, 0, sizeof(*rep));
  ff_surface *surf = NULL;
  int *ok = NULL, *art_of = NULL;
  double *bbox = NULL, *gap = NULL, *cap = NULL;
  ff_pair_report *pairs = NULL;
  FF_CALLOC(ctx, surf, nb + 1);
  FF_CALLOC(ctx, ok, nb + 1);
  FF_CALLOC(ctx, bbox, 6 * (size_t)nb + 1);

  /* 1. the files, all of them, before any is read */
  for (int b = 0; b < nb; b++) {
    ok[b] = 1;
    for (int k = 0; k <= f->bone[b].nmore; k++) {
      const char *file = k ? f->bone[b].more[k - 1] : f->bone[b].file;
      struct stat sb;
      if (stat(file, &sb) != 0) say(&C, 1, f->bone[b].line, "bone '%s': no file '%s'", f->bone[b].name, file), ok[b] = 0;
      else if (!S_ISREG(sb.st_mode)) say(&C, 1, f->bone[b].line, "bone '%s': '%s' is not a file", f->bone[b].name, file), ok[b] = 0;
    }
  }
  /* 2. each surface read and checked on its own */
  long ntri = 0;
  for (int b = 0; b < nb; b++) {
    if (!ok[b]) continue;
    const ff_foot_bone *B = &f->bone[b];
    if (ff_foot_bone_import(f, b, &surf[b], ctx) != FF_OK) {
      if (ctx->err_code == FF_ERR_MEMORY) FF_RAISE(ctx, FF_ERR_MEMORY, "%s", ctx->err_msg);
      say(&C, 1, B->line, "bone '%s': %s", B->name, ctx->err_msg);
      ff_error_clear(ctx);
      ok[b] = 0;
      continue;
    }
    ntri += surf[b].ntri;
    ff_surface_report r;
    FF_TRY(ff_surface_check(&surf[b], &r, ctx));
    const char *n = B->name;
    if (r.nboundary_edges)
      say(&C, 1, B->line, "bone '%s': not closed: %d edges on a hole, the first at (%.2f, %.2f, %.2f)", n, r.nboundary_edges,
          r.boundary_at[0], r.boundary_at[1], r.boundary_at[2]);
    if (r.nnonmanifold_edges || r.nnonmanifold_verts)
      say(&C, 1, B->line, "bone '%s': not manifold: %d edges and %d vertices, the first at (%.2f, %.2f, %.2f)", n,
          r.nnonmanifold_edges, r.nnonmanifold_verts, r.nnonmanifold_edges ? r.nonmanifold_at[0] : r.nonmanifold_vert_at[0],
          r.nnonmanifold_edges ? r.nonmanifold_at[1] : r.nonmanifold_vert_at[1],
          r.nnonmanifold_edges ? r.nonmanifold_at[2] : r.nonmanifold_vert_at[2]);
    if (r.ndegenerate)
      say(&C, 1, B->line, "bone '%s': %d degenerate triangles, the first at (%.2f, %.2f, %.2f)", n, r.ndegenerate,
          r.degenerate_at[0], r.degenerate_at[1], r.degenerate_at[2]);
    if (r.ninconsistent_edges)
      say(&C, 1, B->line, "bone '%s': inconsistently oriented: %d edges, the first at (%.2f, %.2f, %.2f)", n,
          r.ninconsistent_edges, r.inconsistent_at[0], r.inconsistent_at[1], r.inconsistent_at[2]);
    if (r.nself_intersections && opts->tolerate_self_crossing)
      say(&C, 0, B->line,
          "bone '%s': crosses itself: %d triangle pairs, the first at (%.2f, %.2f, %.2f); tolerated "
          "(--tolerate-self-crossing; footfe mesh meshes it as it is with the same option)",
          n, r.nself_intersections, r.self_intersection_at[0], r.self_intersection_at[1], r.self_intersection_at[2]);
    else if (r.nself_intersections)
      say(&C, 1, B->line,
          "bone '%s': crosses itself: %d triangle pairs, the first at (%.2f, %.2f, %.2f) (--tolerate-self-crossing "
          "accepts it, here and in footfe mesh)",
          n, r.nself_intersections, r.self_intersection_at[0], r.self_intersection_at[1], r.self_intersection_at[2]);
    if (r.reversed) say(&C, 0, B->line, "bone '%s': inside out (its normals point inwards); footfe turns it", n);
    if (r.ncomponents > 1 + B->nmore && !B->nmore)
      say(&C, 0, B->line, "bone '%s': %d separate pieces; the mesher keeps the largest", n, r.ncomponents);
    else if (r.ncomponents > 1 + B->nmore)
      say(&C, 0, B->line, "bone '%s': %d separate pieces in its %d files; the mesher joins those within %g mm of the rest",
          n, r.ncomponents, 1 + B->nmore, FF_CARTILAGE_MAX_GAP);
    if (r.nboundary_edges || r.nnonmanifold_edges || r.ninconsistent_edges) ok[b] = 0;
    else if (r.reversed) ff_surface_flip(&surf[b]);
    ff_surface_bbox(&surf[b], bbox + 6 * b);
    /* units: a foot bone is 5-120 mm long; metres or inches read as mm are off by 25-1000 */
    double ext = fmax(bbox[6 * b + 3] - bbox[6 * b], fmax(bbox[6 * b + 4] - bbox[6 * b + 1], bbox[6 * b + 5] - bbox[6 * b + 2]));
    if (ext < 2.0 || ext > 400.0)
      say(&C, 1, B->line, "bone '%s' is %.4g mm long: not in mm? (set 'scale: 1000' for metres, 'scale: 25.4' for inches)",
          n, ext);
  }
  rep->ntriangles = ntri;
  /* the scan's transform or alignment, as the mesher would apply it */
  if (f->scan.automatic || f->scan.has_transform) {
    int all = 1;
    for (int b = 0; b < nb; b++) all &= ok[b];
    double T[12];
    ff_foot_alignment al = {0};
    if (!all) {
      say(&C, 0, 0, "the scan's transform is not applied: some bones could not be read; the checks below are in the "
                    "scan's frame");
    } else if (f->scan.automatic && ff_foot_align(f, surf, T, &al, ctx) != FF_OK) {
      if (ctx->err_code == FF_ERR_MEMORY) FF_RAISE(ctx, FF_ERR_MEMORY, "%s", ctx->err_msg);
      say(&C, 1, 0, "%s", ctx->err_msg);
      ff_error_clear(ctx);
    } else {
      if (!f->scan.automatic) memcpy(T, f->scan.transform, sizeof(T));
      for (int b = 0; b < nb; b++) {
        ff_surface_transform(&surf[b], 1.0, T);
        ff_surface_bbox(&surf[b], bbox + 6 * b);
      }
      rep->aligned = 1;
      memcpy(rep->transform, T, sizeof(T));
      rep->alignment = al;
      if (C.o->problem && f->scan.automatic) {
        char line[1024];
        snprintf(line, sizeof(line),
                 "%s: note: scan aligned automatically%s; to keep it, write in 'scan:' transform: [[%.6f, %.6f, %.6f, %.4f], "
                 "[%.6f, %.6f, %.6f, %.4f], [%.6f, %.6f, %.6f, %.4f]]; calcaneal pitch %.1f deg, first metatarsal declination "
                 "%.1f deg, heel pad %.1f mm",
                 f->path, al.mirrored ? " (a left foot, mirrored into a right one)" : "", T[0], T[1], T[2], T[3], T[4], T[5],
                 T[6], T[7], T[8], T[9], T[10], T[11], al.calcaneal_pitch_deg, al.mt1_declination_deg, al.pad);
        C.o->problem(C.o->data, 0, line);
      }
    }
  }
  stage_done(&C, "surfaces read and checked");
  /* 3. on the ground */
  for (int b = 0; b < nb; b++)
    if (ok[b] && bbox[6 * b + 2] <= f->fat.ground_z)
      say(&C, 1, f->bone[b].line, "bone '%s' reaches z = %.2f mm, %.2f mm below the ground z = %g (move the model up, "
                                  "e.g. a transform with t_z = %.2f, or lower fat_pad: ground_z)",
          f->bone[b].name, bbox[6 * b + 2], f->fat.ground_z - bbox[6 * b + 2], f->fat.ground_z,
          f->fat.ground_z - bbox[6 * b + 2] + 10.0);
  /* 4. the pairs: overlap, and how far apart they are */
  FF_CALLOC(ctx, art_of, (size_t)nb * nb + 1);
  FF_CALLOC(ctx, gap, (size_t)nb * nb + 1);
  for (int i = 0; i < nb * nb; i++) art_of[i] = -1, gap[i] = HUGE_VAL;
  for (int a = 0; a < f->nart; a++) {
    int p = f->art[2 * a], q = f->art[2 * a + 1];
    art_of[p * nb + q] = art_of[q * nb + p] = a;
  }
  const double near = opts->max_gap;
  /* a joint's space up to what cartilage may span; other pairs only as close as a contact */
  FF_CALLOC(ctx, cap, (size_t)nb * nb + 1);
  FF_CALLOC(ctx, pairs, (size_t)nb * nb + 1);
  for (int a = 0; a < nb; a++)
    for (int b = 0; b < nb; b++) {
      const int j = art_of[a * nb + b];
      cap[a * nb + b] = j < 0 ? opts->contact_gap : f->art_max_gap && f->art_max_gap[j] > near ? f->art_max_gap[j] : near;
    }
  {
    /* the readable surfaces only, in their own numbering */
    int m = 0, *idx = NULL;
    ff_surface *good = NULL;
    double *gcap = NULL;
    ff_pair_report *gp = NULL;
    FF_CALLOC(ctx, idx, nb + 1);
    for (int b = 0; b < nb; b++)
      if (ok[b]) idx[m++] = b;
    good = calloc((size_t)m + 1, sizeof(*good));
    gcap = calloc((size_t)m * m + 1, sizeof(*gcap));
    gp = calloc((size_t)m * m + 1, sizeof(*gp));
    if (!good || !gcap || !gp) err = ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (check)");
    for (int i = 0; !err && i < m; i++) {
      good[i] = surf[idx[i]];
      for (int j = 0; j < m; j++) gcap[i * m + j] = cap[idx[i] * nb + idx[j]];
    }
    if (!err) err = ff_surfaces_pairs(m, good, gcap, gp, ctx);
    for (int i = 0; !err && i < m; i++)
      for (int j = i + 1; j < m; j++) pairs[idx[i] * nb + idx[j]] = gp[i * m + j];
    free(idx);
    free(good);
    free(gcap);
    free(gp);
    FF_TRY(err);
  }
  for (int a = 0; a < nb; a++)
    for (int b = a + 1; b < nb; b++) {
      if (!ok[a] || !ok[b]) continue;
      const ff_pair_report *pr = &pairs[a * nb + b];
      const ff_overlap_report *ov = &pr->overlap;
      if (ov->nverts_inside || ov->ncrossing) {
        const double *at = ov->nverts_inside ? ov->vert_at : ov->crossing_at;
        say(&C, 1, f->bone[a].line, "bones '%s' and '%s' overlap (%d vertices inside, %d crossing triangle pairs, near "
                                    "(%.2f, %.2f, %.2f))",
            f->bone[a].name, f->bone[b].name, ov->nverts_inside, ov->ncrossing, at[0], at[1], at[2]);
        gap[a * nb + b] = gap[b * nb + a] = 0;
        continue;
      }
      const double d = pr->dist;
      gap[a * nb + b] = gap[b * nb + a] = d;
      if (d < opts->contact_gap && art_of[a * nb + b] < 0)
        say(&C, 0, f->bone[a].line, "bones '%s' and '%s' are %.2f mm apart (near (%.1f, %.1f, %.1f)) but not an "
                                    "articulation: no cartilage between them (add [%s, %s] to 'articulations:' if they "
                                    "form a joint)",
            f->bone[a].name, f->bone[b].name, d, 0.5 * (pr->pa[0] + pr->pb[0]), 0.5 * (pr->pa[1] + pr->pb[1]),
            0.5 * (pr->pa[2] + pr->pb[2]), f->bone[a].name, f->bone[b].name);
    }
  stage_done(&C, "pairs of bones checked for overlap and distance");
  /* 5. the joint spaces */
  for (int a = 0; a < f->nart; a++) {
    int p = f->art[2 * a], q = f->art[2 * a + 1];
    if (!ok[p] || !ok[q] || gap[p * nb + q] == 0) continue;
    int line = f->art_line ? f->art_line[a] : 0;
    double d = gap[p * nb + q];
    const double mg = f->art_max_gap && f->art_max_gap[a] > 0 ? f->art_max_gap[a] : near;
    if (!(d < mg))
      say(&C, 1, line, "articulation [%s, %s]: the bones are more than %g mm apart (the most cartilage may span%s)",
          f->bone[p].name, f->bone[q].name, mg, mg != near ? ", the joint's max_gap" : "");
    else if (d < 0.5 * opts->h)
      say(&C, 0, line, "articulation [%s, %s]: the joint space is %.2f mm, less than h/2 at h = %g mm: the mesher makes "
                       "room for the cartilage by taking voxels off the bones (or fails); h <= %.2g meshes it as it is",
          f->bone[p].name, f->bone[q].name, d, opts->h, fmax(0.5 * floor(4.0 * d), 0.5));
    rep->nart_checked++;
    if (d < near && (rep->min_gap == 0 || d < rep->min_gap)) rep->min_gap = d;
  }
  /* 6. attachment points: each part's point near its bone */
  for (int i = 0; i < f->nlig + f->nregion; i++) {
    const ff_foot_region *ends[2];
    const char *name;
    int nend;
    if (i < f->nlig) ends[0] = &f->lig[i].from, ends[1] = &f->lig[i].to, nend = 2, name = f->lig[i].name;
    else ends[0] = &f->region[i - f->nlig], nend = 1, name = f->region[i - f->nlig].name;
    for (int e = 0; e < nend; e++)
      for (int k = 0; k < ends[e]->npart; k++) {
        const ff_foot_part *pt = &ends[e]->part[k];
        if (!ok[pt->bone]) continue;
        double d = ff_surface_closest(&surf[pt->bone], pt->at, NULL, NULL);
        rep->nparts_checked++;
        if (d > pt->radius)
          say(&C, 1, pt->line, "%s '%s'%s: its point (%.2f, %.2f, %.2f) is %.2f mm from bone '%s', beyond its radius %g mm "
                               "(the mesh would take the nearest nodes instead)",
              i < f->nlig ? "ligament" : "region", name, i < f->nlig ? (e ? " (to)" : " (from)") : "", pt->at[0], pt->at[1],
              pt->at[2], d, f->bone[pt->bone].name, pt->radius);
      }
  }
  stage_done(&C, "attachment points checked");
  /* 7. what the model leaves unmeasured */
  const ff_foot_landmarks *L = &f->landmarks;
  const int lm[4] = {L->heel, L->talus, L->navicular, L->hallux};
  static const char *const lname[4] = {"heel", "talus", "navicular", "hallux"};
  for (int k = 0; k < 4; k++)
    if (lm[k] < 0) say(&C, 0, 0, "no '%s' landmark bone: the figures measured on it are not reported ('landmarks:')", lname[k]);
  rep->seconds = ff_wtime() - C.t0;
cleanup:
  if (surf)
    for (int b = 0; b < nb; b++) ff_surface_free(&surf[b]);
  free(surf);
  free(ok);
  free(bbox);
  free(art_of);
  free(gap);
  free(cap);
  free(pairs);
  return err;
}
