/* A model for a user's own bones from the bundled template (footfe model, docs/foot_model.md,
 * "A model for your own bones"): the template's bones found in a folder by name, the ones
 * missing taken out as virtual surgery would (with their articulations, bundles, covers,
 * regions), both sets aligned on their tripods (ff_foot_align), and every point of the template
 * moved onto the user's bones: per bone by the affine map that takes the template bone's volume
 * centroid onto the user bone's and stretches it along the template bone's principal axes to the
 * user bone's extent along them (in the aligned frames, where both stand the same way), then onto
 * the user bone's surface. Points not on a bone (pivots, footprint boxes, the pad's range)
 * move with the whole foot's scale. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "footfe/foot.h"
#include "footfe/surgery.h"
#include "footfe/tensor.h"

/* q = Uc_b + M_b (a - Sc_b): a template point on bone b, in the aligned frames, onto the user's bone. */
static void map_point(const double *Uc, const double *Ms, const double *Sc, int b, const double a[3], double q[3]) {
  const double *M = Ms + 9 * b, d[3] = {a[0] - Sc[3 * b], a[1] - Sc[3 * b + 1], a[2] - Sc[3 * b + 2]};
  for (int i = 0; i < 3; i++) q[i] = Uc[3 * b + i] + M[3 * i] * d[0] + M[3 * i + 1] * d[1] + M[3 * i + 2] * d[2];
}

/* Bone files by name. A file names a bone by its stem (the name before the extension: .stl,
 * .obj, .ply, .off, any case) in any case, with or without '_', '-', '.' or spaces, and with or
 * without a side suffix (_r, _l, _right, _left, and OpenSim's _rv, _rvs): the template's own name
 * (cuneiform_medial.stl, Metatarsal_1_R.stl) or one of the names segmentations and models commonly
 * use (medial_cuneiform, first_cuneiform, calcaneous_rv, metatarsal1, mt1, ...; ALIASES). */
static const char *const ALIASES[][7] = {
    {"calcaneus", "calcaneous", "calcaneum", "calc", NULL},
    {"talus", "astragalus", NULL},
    {"navicular", "naviculare", "scaphoid", NULL},
    {"cuboid", NULL},
    {"cuneiform_medial", "medial_cuneiform", "first_cuneiform", "cuneiform_1", "cuneiform1", "cuneiform_i", NULL},
    {"cuneiform_intermediate", "intermediate_cuneiform", "middle_cuneiform", "second_cuneiform", "cuneiform_2",
     "cuneiform_ii", NULL},
    {"cuneiform_lateral", "lateral_cuneiform", "third_cuneiform", "cuneiform_3", "cuneiform_iii", NULL},
    {"metatarsal_1", "metatarsal1", "mt1", "first_metatarsal", NULL},
    {"metatarsal_2", "metatarsal2", "mt2", "second_metatarsal", NULL},
    {"metatarsal_3", "metatarsal3", "mt3", "third_metatarsal", NULL},
    {"metatarsal_4", "metatarsal4", "mt4", "fourth_metatarsal", NULL},
    {"metatarsal_5", "metatarsal5", "mt5", "fifth_metatarsal", NULL},
    {"toe_1", "hallux", "toe1", NULL},
    {"toe_2", "toe2", NULL},
    {"toe_3", "toe3", NULL},
    {"toe_4", "toe4", NULL},
    {"toe_5", "toe5", NULL},
};

static int is_surface_file(const char *name) {
  const char *dot = strrchr(name, '.');
  return dot && (!strcasecmp(dot, ".stl") || !strcasecmp(dot, ".obj") || !strcasecmp(dot, ".ply") || !strcasecmp(dot, ".off"));
}

/* A name reduced for matching: lower case, letters and digits only; with strip_side, a side
 * suffix taken off first (the stem of a file). */
static void name_key(const char *name, size_t len, int strip_side, char *key, size_t n) {
  static const char *const side[] = {"_rvs", "_rv", "_right", "_left", "_r", "_l"};
  char buf[256];
  if (len >= sizeof(buf)) len = sizeof(buf) - 1;
  for (size_t i = 0; i < len; i++) {
    char c = name[i];
    buf[i] = (char)((c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : (c == '-' || c == '.' || c == ' ') ? '_' : c);
  }
  buf[len] = '\0';
  for (size_t k = 0; strip_side && k < sizeof(side) / sizeof(side[0]); k++) {
    size_t ls = strlen(side[k]);
    if (len > ls && !strcmp(buf + len - ls, side[k])) {
      buf[len - ls] = '\0';
      break;
    }
  }
  size_t m = 0;
  for (size_t i = 0; buf[i] && m + 1 < n; i++)
    if ((buf[i] >= 'a' && buf[i] <= 'z') || (buf[i] >= '0' && buf[i] <= '9')) key[m++] = buf[i];
  key[m] = '\0';
}

/* Whether a file's name names bone `bone`. */
static int names_bone(const char *fname, const char *bone) {
  if (!is_surface_file(fname)) return 0;
  char fk[256], bk[256];
  name_key(fname, (size_t)(strrchr(fname, '.') - fname), 1, fk, sizeof(fk));
  name_key(bone, strlen(bone), 0, bk, sizeof(bk));
  if (!strcmp(fk, bk)) return 1;
  for (size_t a = 0; a < sizeof(ALIASES) / sizeof(ALIASES[0]); a++) {
    char ck[256];
    name_key(ALIASES[a][0], strlen(ALIASES[a][0]), 0, ck, sizeof(ck));
    if (strcmp(ck, bk)) continue;
    for (int k = 1; ALIASES[a][k]; k++) {
      name_key(ALIASES[a][k], strlen(ALIASES[a][k]), 0, ck, sizeof(ck));
      if (!strcmp(fk, ck)) return 1;
    }
  }
  return 0;
}

/* The file of bone `name` in dir: 0 if found (out), -1 if none, -2 if several (out: the first
 * two, for the message). */
static int find_file(const char *dir, const char *name, char *out, size_t n) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  struct dirent *e;
  int found = 0;
  char first[1024] = "";
  while ((e = readdir(d))) {
    if (!names_bone(e->d_name, name)) continue;
    if (found++ == 0) {
      snprintf(first, sizeof(first), "%s", e->d_name);
      snprintf(out, n, "%s/%s", dir, e->d_name);
    } else if (found == 2) {
      snprintf(out, n, "%s and %s", first, e->d_name);
    }
  }
  closedir(d);
  return found == 1 ? 0 : found ? -2 : -1;
}

/* A phalanx's file (issue 10: segmentations and models often give a toe as its phalanges):
 * its ray 1-5 (*ray) and its place in the toe (*part: 0 proximal, 1 middle, 2 distal), or 0 if
 * the name names no phalanx. The stem (side suffix taken off, letters and digits) holds "phalan"
 * (phalanx, phalange) or "hallux", one of prox, mid/middle/intermed or dist, and the ray's digit
 * (hallux: ray 1 without one): prox_phalanx1_rvs.obj, distal_phalanx_3.stl, Phalanx2Middle.ply,
 * hallux_distal.stl. */
static int phalanx_of(const char *fname, int *ray, int *part) {
  if (!is_surface_file(fname)) return 0;
  char k[256];
  name_key(fname, (size_t)(strrchr(fname, '.') - fname), 1, k, sizeof(k));
  const int hallux = strstr(k, "hallux") != NULL;
  if (!strstr(k, "phalan") && !hallux) return 0;
  *part = strstr(k, "prox") ? 0 : (strstr(k, "mid") || strstr(k, "intermed")) ? 1 : strstr(k, "dist") ? 2 : -1;
  if (*part < 0) return 0;
  int ndigit = 0;
  *ray = hallux ? 1 : 0;
  for (const char *c = k; *c; c++)
    if (*c >= '0' && *c <= '9') ndigit++, *ray = *c - '0';
  return (ndigit <= 1 && *ray >= 1 && *ray <= 5 && !(hallux && *ray != 1)) ? 1 : 0;
}

/* The phalanges of ray `ray` in dir by their place (found[part], file names; "" where none): the
 * number found, or -1 if two files name one phalanx (msg: both). */
static int find_phalanges(const char *dir, int ray, char found[3][256], char *msg, size_t nmsg) {
  int n = 0, twice = 0;
  for (int part = 0; part < 3; part++) found[part][0] = '\0';
  DIR *d = opendir(dir);
  if (!d) return 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    int r, part;
    if (!phalanx_of(e->d_name, &r, &part) || r != ray) continue;
    if (found[part][0]) {
      snprintf(msg, nmsg, "%s and %s", found[part], e->d_name);
      twice = 1;
    }
    snprintf(found[part], sizeof(found[part]), "%s", e->d_name);
    n++;
  }
  closedir(d);
  return twice ? -1 : n;
}

/* Bone b's files: the phalanges found, proximal to distal (the first is b->file). */
static int set_phalanges(ff_foot_bone *b, const char *dir, char found[3][256], ff_ctx *ctx) {
  int err = FF_OK;
  char path[4096];
  free(b->file);
  b->file = NULL;
  for (int k = 0; k < b->nmore; k++) free(b->more[k]);
  free(b->more);
  b->nmore = 0;
  FF_CALLOC(ctx, b->more, 3);
  for (int part = 0; part < 3; part++) {
    if (!found[part][0]) continue;
    snprintf(path, sizeof(path), "%s/%s", dir, found[part]);
    FF_TRY(ff_strdup(path, b->file ? &b->more[b->nmore++] : &b->file, ctx));
  }
cleanup:
  return err;
}

/* Phalanges whose surface cannot be meshed (open, not manifold, not consistently oriented or
 * with degenerate triangles: a segmentation's defects) are left out of their toe, each named in
 * rep->dropped; the toe keeps the others. The number kept. */
static int drop_bad_phalanges(ff_foot_bone *b, double scale, ff_foot_map_report *rep, ff_ctx *ctx) {
  int n = 0;
  for (int k = 0; k <= b->nmore; k++) {
    char *file = k ? b->more[k - 1] : b->file;
    ff_surface s;
    ff_surface_report r;
    ff_surface_init(&s);
    int bad = ff_surface_import(file, scale, NULL, &s, ctx) != FF_OK;
    if (bad) {
      if (ctx->err_code == FF_ERR_MEMORY) return -1;
      ff_error_clear(ctx);
    } else if (ff_surface_check(&s, &r, ctx) != FF_OK) {
      ff_surface_free(&s);
      return -1;
    } else {
      bad = ff_surface_report_topology_bad(&r);
    }
    ff_surface_free(&s);
    if (!bad) {
      if (n == 0) b->file = file;
      else b->more[n - 1] = file;
      n++;
      continue;
    }
    const char *sl = strrchr(file, '/');
    size_t len = strlen(rep->dropped);
    snprintf(rep->dropped + len, sizeof(rep->dropped) - len, "%s%s (%s)", len ? ", " : "", sl ? sl + 1 : file, b->name);
    rep->ndropped++;
    free(file);
  }
  if (n == 0) b->file = NULL;
  b->nmore = n > 0 ? n - 1 : 0;
  return n;
}

/* A toe without a file: what inserts on it moves to its metatarsal's head before the toe goes,
 * so that the plantar fascia and the toe muscles keep an insertion (issue 10): the fascia's bands
 * and the parts of load regions below the toe's centroid to the plantar end of the joint's plantar
 * ligament on the metatarsal, those above it to the dorsal ligament's (below or above the toe's
 * long axis; the toe's metatarsal: its partner in the articulations; the ligaments: the bundles
 * joining the two, plantar or dorsal by their metatarsal end's height). Coordinates are the
 * template's (the mapping moves them on). */
static void reroute_toes(const ff_foot *tmpl, const ff_surface *ts, const double *At, const int *keep, ff_foot *out,
                         ff_foot_map_report *rep) {
  for (int toe = 0; toe < tmpl->nbone; toe++) {
    if (keep[toe] || strncmp(tmpl->bone[toe].name, "toe_", 4)) continue;
    int mt = -1;
    for (int a = 0; a < tmpl->nart && mt < 0; a++)
      if (tmpl->art[2 * a] == toe) mt = tmpl->art[2 * a + 1];
      else if (tmpl->art[2 * a + 1] == toe) mt = tmpl->art[2 * a];
    if (mt < 0 || !keep[mt]) continue;
    /* the metatarsal ends of the bundles joining it to the toe: the lowest is plantar, the highest dorsal */
    double plantar[3], dorsal[3], zlo = HUGE_VAL, zhi = -HUGE_VAL;
    int nz = 0;
    for (int i = 0; i < tmpl->nlig; i++) {
      const ff_foot_ligament *L = &tmpl->lig[i];
      const ff_foot_region *ends[2] = {&L->from, &L->to};
      for (int e = 0; e < 2; e++) {
        const ff_foot_region *me = ends[e], *te = ends[1 - e];
        if (me->npart != 1 || te->npart != 1 || me->part[0].bone != mt || te->part[0].bone != toe) continue;
        const double *p = me->part[0].at;
        if (p[2] < zlo) zlo = p[2], memcpy(plantar, p, sizeof(plantar));
        if (p[2] > zhi) zhi = p[2], memcpy(dorsal, p, sizeof(dorsal));
        nz++;
      }
    }
    if (!nz) continue;
    /* the toe's axis (aligned frame): a part above it is an extensor's, below it a flexor's */
    double c[3] = {0, 0, 0}, e[3];
    const ff_surface *T = &ts[toe];
    for (int v = 0; v < T->nvert; v++)
      for (int i = 0; i < 3; i++) c[i] += T->x[3 * v + i] / T->nvert;
    ff_surface_long_axis(T, e);
    int moved = 0;
    for (int i = 0; i < out->nlig; i++) {
      ff_foot_ligament *L = &out->lig[i];
      if (L->law != FF_LAW_PLANTAR_FASCIA) continue;
      ff_foot_region *ends[2] = {&L->from, &L->to};
      for (int e = 0; e < 2; e++)
        for (int k = 0; k < ends[e]->npart; k++)
          if (ends[e]->part[k].bone == toe) {
            ends[e]->part[k].bone = mt;
            memcpy(ends[e]->part[k].at, plantar, sizeof(plantar));
            moved++;
          }
    }
    for (int g = 0; g < out->nregion; g++)
      for (int k = 0; k < out->region[g].npart; k++) {
        ff_foot_part *pt = &out->region[g].part[k];
        if (pt->bone != toe) continue;
        double a[3], t = 0;
        ff_foot_xform_point(At, pt->at, a);
        for (int i = 0; i < 3; i++) t += (a[i] - c[i]) * e[i];
        const int below = a[2] < c[2] + t * e[2];
        pt->bone = mt;
        memcpy(pt->at, below ? plantar : dorsal, sizeof(plantar));
        moved++;
      }
    rep->nrerouted += moved;
  }
}

void ff_foot_map_opts_default(ff_foot_map_opts *o) { *o = (ff_foot_map_opts){.scale = 1.0}; }

int ff_foot_map(const ff_foot *tmpl, const char *dir, const ff_foot_map_opts *opt, ff_foot *out, ff_foot_map_report *rep,
                ff_ctx *ctx) {
  int err = FF_OK, nb0 = tmpl->nbone;
  const double scale = opt->scale;
  ff_warp *warp = NULL;
  ff_surface *ts = NULL, *us = NULL;
  double *Sc = NULL, *Ss = NULL, *Uc = NULL, *Ms = NULL;
  int *keep = NULL;
  ff_surgery sg;
  ff_surgery_init(&sg);
  memset(rep, 0, sizeof(*rep));
  ff_foot_init(out);
  FF_CHECK(ctx, scale > 0, FF_ERR_INPUT, "footfe model: the scale must be positive (got %g)", scale);
  /* the template, read again: a copy to edit; its bones as they are, aligned */
  FF_TRY(ff_foot_read(tmpl->path, out, ctx));
  FF_CALLOC(ctx, ts, nb0 + 1);
  double At[12], Au[12], Ts[12];
  /* the template's bones in its model frame (its own scan applied, if any), then aligned: At
   * takes the template's coordinates into its aligned frame */
  FF_TRY(ff_foot_import(tmpl, ts, Ts, NULL, ctx));
  FF_TRY(ff_foot_align(tmpl, ts, At, NULL, ctx));
  for (int b = 0; b < nb0; b++) ff_surface_transform(&ts[b], 1.0, At);
  /* the user's bones, by name; the ones missing go as surgery takes a bone out */
  FF_CALLOC(ctx, keep, nb0 + 1);
  int from_phalanges[6] = {0}; /* rays whose toe was looked for in phalanx files, and found */
  char path[4096];
  for (int b = 0; b < nb0; b++) {
    const int ff = find_file(dir, tmpl->bone[b].name, path, sizeof(path));
    FF_CHECK(ctx, ff != -2, FF_ERR_INPUT, "%s: two files name bone '%s': %s (keep one)", dir, tmpl->bone[b].name, path);
    /* a toe may come as its phalanges: one bone of their surfaces */
    const char *nm = tmpl->bone[b].name;
    const int ray = !strncmp(nm, "toe_", 4) && nm[4] >= '1' && nm[4] <= '5' && !nm[5] ? nm[4] - '0' : 0;
    if (ray) {
      char msg[600] = "", found[3][256];
      const int nph = find_phalanges(dir, ray, found, msg, sizeof(msg));
      FF_CHECK(ctx, nph != -1, FF_ERR_INPUT, "%s: two files name one phalanx of bone '%s': %s (keep one)", dir, nm, msg);
      FF_CHECK(ctx, !(nph > 0 && ff == 0), FF_ERR_INPUT,
               "%s: bone '%s' has a file of its own (%s) and %d phalanx file%s: keep the one or the others", dir, nm,
               path, nph, nph > 1 ? "s" : "");
      if (nph > 0) {
        from_phalanges[ray] = 1;
        FF_TRY(set_phalanges(&out->bone[b], dir, found, ctx));
        out->bone[b].scale = scale;
        out->bone[b].has_transform = 0;
        const int nkept = drop_bad_phalanges(&out->bone[b], scale, rep, ctx);
        FF_CHECK(ctx, nkept >= 0, ctx->err_code ? ctx->err_code : FF_ERR_MEMORY, "%s", ctx->err_msg);
        if (nkept > 0) {
          keep[b] = 1;
          rep->nbone++;
          rep->nphalanx_toes++;
          continue;
        }
        FF_TRY(ff_strdup(tmpl->bone[b].file, &out->bone[b].file, ctx)); /* the template's, until it goes */
      }
    }
    if (ff == 0) {
      keep[b] = 1;
      free(out->bone[b].file);
      FF_TRY(ff_strdup(path, &out->bone[b].file, ctx));
      out->bone[b].scale = scale;
      out->bone[b].has_transform = 0;
      rep->nbone++;
    } else {
      size_t len = strlen(rep->missing);
      snprintf(rep->missing + len, sizeof(rep->missing) - len, "%s%s", len ? ", " : "", tmpl->bone[b].name);
      rep->nmissing++;
      ff_surgery_op *op = ff_surgery_add(&sg, FF_SURGERY_REMOVE_BONE, ctx);
      FF_CHECK(ctx, op != NULL, FF_ERR_MEMORY, "out of memory");
      FF_TRY(ff_strdup(tmpl->bone[b].name, &op->name, ctx));
      snprintf(path, sizeof(path), "%s (no file for it)", dir);
      FF_TRY(ff_strdup(path, &op->origin, ctx));
    }
  }
  /* the folder's other surfaces (tibia, fibula, sesamoids, ...): not used, named in order */
  {
    struct dirent **list = NULL;
    const int nl = scandir(dir, &list, NULL, alphasort);
    for (int k = 0; k < nl; k++) {
      const char *name = list[k]->d_name;
      int used = !is_surface_file(name);
      for (int b = 0; b < nb0 && !used; b++) used = names_bone(name, tmpl->bone[b].name);
      /* a phalanx of a toe made of its phalanges: one of its files, or left out with the reason */
      int ray, part;
      if (!used && phalanx_of(name, &ray, &part)) used = from_phalanges[ray];
      if (!used) {
        size_t len = strlen(rep->ignored);
        snprintf(rep->ignored + len, sizeof(rep->ignored) - len, "%s%s", len ? ", " : "", name);
        rep->nignored++;
      }
      free(list[k]);
    }
    free(list);
  }
  FF_CHECK(ctx, rep->nbone > 0, FF_ERR_INPUT, "%s: no bone of the template %s found (files named <bone>.stl, .obj, .ply or "
                                              ".off: calcaneus.stl, talus.stl, medial_cuneiform.stl, mt1.stl, ...; "
                                              "docs/foot_model.md)", dir, tmpl->path);
  out->scan = (ff_foot_scan){.scale = 1.0};
  reroute_toes(tmpl, ts, At, keep, out, rep);
  FF_TRY(ff_surgery_apply(&sg, out, NULL, NULL, ctx));
  /* the user's bones read and aligned; their frame is the model's (its scan transform) */
  const int nb = out->nbone;
  FF_CALLOC(ctx, us, nb + 1);
  FF_TRY(ff_foot_import(out, us, Au, NULL, ctx));
  FF_TRY(ff_foot_align(out, us, Au, &rep->alignment, ctx));
  for (int b = 0; b < nb; b++) ff_surface_transform(&us[b], 1.0, Au);
  out->scan.has_transform = 1;
  memcpy(out->scan.transform, Au, sizeof(Au));
  /* per bone: centroid, volume scale and stretch, template (aligned) -> user (aligned) */
  FF_CALLOC(ctx, Sc, 3 * (size_t)nb);
  FF_CALLOC(ctx, Uc, 3 * (size_t)nb);
  FF_CALLOC(ctx, Ss, nb + 1);
  FF_CALLOC(ctx, Ms, 9 * (size_t)nb);
  double vt_all = 0, vu_all = 0;
  for (int b = 0, b0 = 0; b < nb; b++, b0++) {
    while (!keep[b0]) b0++;
    double vt, vu, Ct[9], Cu[9];
    ff_surface_volume_moments(&ts[b0], Sc + 3 * b, &vt, Ct);
    ff_surface_volume_moments(&us[b], Uc + 3 * b, &vu, Cu);
    /* a mirrored or inside-out file has a negative volume: the centroid and the covariance are
     * the same, the size |V| */
    vt = fabs(vt), vu = fabs(vu);
    FF_CHECK(ctx, vt > 0 && vu > 0, FF_ERR_INPUT, "bone '%s': a surface without volume", out->bone[b].name);
    Ss[b] = cbrt(vu / vt);
    vt_all += vt, vu_all += vu;
    /* the stretch along the template bone's principal axes e_k: the user bone's standard deviation
     * along e_k over the template's, within 1.5 times the similarity's scale either way (a bone
     * whose shape differs from the template's so much is stretched no further) */
    double w[3], E[9];
    ff_sym3_eigen(Ct, w, E);
    memset(Ms + 9 * b, 0, 9 * sizeof(double));
    for (int k = 0; k < 3; k++) {
      double e[3] = {E[k], E[3 + k], E[6 + k]}, cu = 0;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) cu += e[i] * Cu[3 * i + j] * e[j];
      double sk = w[k] > 0 && cu > 0 ? sqrt(cu / w[k]) : Ss[b];
      sk = fmin(fmax(sk, Ss[b] / 1.5), Ss[b] * 1.5);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Ms[9 * b + 3 * i + j] += sk * e[i] * e[j];
    }
  }
  rep->foot_scale = cbrt(vu_all / vt_all);
  /* per bone: the template's surface carried by its affine map, then warped onto the user's */
  FF_CALLOC(ctx, warp, nb + 1);
  for (int b = 0, b0 = 0; b < nb; b++, b0++) {
    while (!keep[b0]) b0++;
    ff_warp_init(&warp[b]);
    if (opt->affine_only) continue;
    ff_surface from;
    ff_surface_init(&from);
    err = ff_surface_copy(&ts[b0], &from, ctx);
    for (int v = 0; !err && v < from.nvert; v++) map_point(Uc, Ms, Sc, b, ts[b0].x + 3 * v, from.x + 3 * v);
    ff_register_report rr;
    if (!err) err = ff_surface_register(&from, &us[b], &warp[b], &rr, ctx);
    ff_surface_free(&from);
    FF_TRY(err);
    rep->reg_before_mean += rr.before_mean / nb;
    rep->reg_after_mean += rr.after_mean / nb;
    if (rr.after_max > rep->reg_after_max) {
      rep->reg_after_max = rr.after_max;
      snprintf(rep->reg_worst, sizeof(rep->reg_worst), "%s", out->bone[b].name);
    }
    rep->reg_before_max = fmax(rep->reg_before_max, rr.before_max);
  }
  rep->deformable = !opt->affine_only;
  /* every point on a bone: the template file's frame -> aligned -> the bone's map -> onto its surface */
  double moved_sum = 0, affine_sum = 0;
  for (int i = 0; i < out->nlig + out->nregion; i++) {
    ff_foot_region *ends[2];
    int nend = 1;
    if (i < out->nlig) ends[0] = &out->lig[i].from, ends[1] = &out->lig[i].to, nend = 2;
    else ends[0] = &out->region[i - out->nlig];
    for (int e = 0; e < nend; e++)
      for (int k = 0; k < ends[e]->npart; k++) {
        ff_foot_part *pt = &ends[e]->part[k];
        const int b = pt->bone;
        double a[3], m[3], q[3];
        ff_foot_xform_point(At, pt->at, a);
        map_point(Uc, Ms, Sc, b, a, m);
        if (!opt->affine_only) {
          affine_sum += ff_surface_closest(&us[b], m, NULL, NULL);
          ff_warp_apply(&warp[b], m, m);
        }
        double dist = ff_surface_closest(&us[b], m, q, NULL);
        memcpy(pt->at, q, sizeof(q));
        rep->npoints++;
        moved_sum += dist;
        if (dist > rep->max_move) {
          rep->max_move = dist;
          snprintf(rep->worst, sizeof(rep->worst), "%s '%s' on %s", i < out->nlig ? "ligament" : "region",
                   i < out->nlig ? out->lig[i].name : out->region[i - out->nlig].name, out->bone[b].name);
        }
      }
  }
  rep->mean_move = rep->npoints ? moved_sum / rep->npoints : 0;
  rep->affine_mean_move = rep->npoints ? (opt->affine_only ? moved_sum : affine_sum) / rep->npoints : 0;
  /* the axes: MTP on the toe's map, the ankle on the talus'; the pivots and the footprint
   * boxes with the whole foot (x and y scaled about the heel, z above the ground kept) */
  ff_foot_positioning *P = &out->pos;
  for (int k = 0; k < P->nmtp; k++) {
    const int b = P->mtp_toe[k];
    double a[3], v[3];
    ff_foot_xform_point(At, P->mtp[k].point, a);
    map_point(Uc, Ms, Sc, b, a, P->mtp[k].point);
    ff_warp_apply(&warp[b], P->mtp[k].point, P->mtp[k].point);
    ff_foot_xform_vector(At, P->mtp[k].axis, v);
    memcpy(P->mtp[k].axis, v, sizeof(v));
  }
  const double sf = rep->foot_scale;
  ff_foot_axis *ax[3] = {&P->ankle, &P->heel_pivot, &P->forefoot_pivot};
  for (int k = 0; k < 3; k++) {
    if (!ax[k]->set) continue;
    double a[3], v[3];
    ff_foot_xform_point(At, ax[k]->point, a);
    if (k == 0 && out->landmarks.talus >= 0) {
      const int b = out->landmarks.talus;
      map_point(Uc, Ms, Sc, b, a, ax[k]->point);
      ff_warp_apply(&warp[b], ax[k]->point, ax[k]->point);
    } else {
      ax[k]->point[0] = sf * a[0], ax[k]->point[1] = sf * a[1], ax[k]->point[2] = a[2];
    }
    ff_foot_xform_vector(At, ax[k]->axis, v);
    memcpy(ax[k]->axis, v, sizeof(v));
  }
  for (int p = 0; p < out->nplantar; p++) {
    ff_foot_box *bx = &out->plantar[p];
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (int c = 0; c < 4; c++) {
      double q[3] = {bx->x[c & 1], bx->y[c >> 1], out->fat.ground_z}, a[3];
      ff_foot_xform_point(At, q, a);
      for (int d = 0; d < 2; d++) lo[d] = fmin(lo[d], sf * a[d]), hi[d] = fmax(hi[d], sf * a[d]);
    }
    bx->x[0] = lo[0], bx->x[1] = hi[0], bx->y[0] = lo[1], bx->y[1] = hi[1];
  }
  if (out->fat.has_x_range) {
    double q0[3] = {out->fat.x_range[0], 0, out->fat.ground_z}, q1[3] = {out->fat.x_range[1], 0, out->fat.ground_z}, a0[3], a1[3];
    ff_foot_xform_point(At, q0, a0);
    ff_foot_xform_point(At, q1, a1);
    out->fat.x_range[0] = sf * a0[0], out->fat.x_range[1] = sf * a1[0];
  }
cleanup:
  if (ts)
    for (int b = 0; b < nb0; b++) ff_surface_free(&ts[b]);
  if (us)
    for (int b = 0; b < out->nbone; b++) ff_surface_free(&us[b]);
  if (warp)
    for (int b = 0; b < out->nbone; b++) ff_warp_free(&warp[b]);
  free(warp);
  free(ts);
  free(us);
  free(Sc);
  free(Ss);
  free(Ms);
  free(Uc);
  free(keep);
  ff_surgery_free(&sg);
  if (err) ff_foot_free(out);
  return err;
}
