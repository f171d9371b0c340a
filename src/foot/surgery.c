/* Virtual surgery on the model file in memory (include/footfe/surgery.h, docs/surgery.md): the
 * operations resolved against the model, bones and bundles removed with what hangs on them, the
 * cut planes classified against the bones, the tendon lines and the case's loads brought along,
 * and the check that one supported body remains. The mesh-level parts (cut surfaces, fusions,
 * partial releases, stiffness scales) are done by ff_foot_build. */
#include "footfe/surgery.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/case.h"
#include "footfe/foot.h"
#include "footfe/mesh.h"

const char *const ff_surgery_kind_name[FF_SURGERY_NKIND] = {"remove_bone", "remove_ligament", "cut", "fuse",
                                                            "scale",       "reattach",        "drop_load"};

void ff_surgery_init(ff_surgery *s) { memset(s, 0, sizeof(*s)); }

void ff_surgery_free(ff_surgery *s) {
  if (!s) return;
  for (int i = 0; i < s->nop; i++) {
    ff_surgery_op *o = &s->op[i];
    free(o->name);
    free(o->name2);
    free(o->rods);
    free(o->where_name);
    free(o->origin);
    free(o->note);
    for (int k = 0; k < o->nbones; k++) free(o->bones[k]);
    free(o->bones);
    free(o->bone_ids);
  }
  free(s->op);
  for (int q = 0; q < s->ncut; q++) {
    ff_surgery_cut *c = &s->cut[q];
    free(c->bone);
    for (int r = 0; r < c->nremoved; r++) ff_surface_free(&c->removed[r]);
    free(c->removed);
  }
  free(s->cut);
  ff_surgery_init(s);
}

ff_surgery_op *ff_surgery_add(ff_surgery *s, ff_surgery_kind kind, ff_ctx *ctx) {
  ff_surgery_op *op = realloc(s->op, ((size_t)s->nop + 1) * sizeof(*op));
  if (!op) {
    ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (surgery)");
    return NULL;
  }
  s->op = op;
  op = &s->op[s->nop++];
  memset(op, 0, sizeof(*op));
  op->kind = kind;
  op->bone = op->bone2 = op->bundle = op->art = op->tissue = -1;
  op->factor = 1.0;
  return op;
}

/* ---- command-line operations ------------------------------------------------------------------ */

static int opt_error(const char *option, const char *value, ff_ctx *ctx, const char *want) {
  return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "option %s '%s': expected %s", option, value, want);
}

/* n comma-separated numbers of s into v; 0 on success. */
static int parse_numbers(const char *s, int n, double *v) {
  char *end;
  for (int i = 0; i < n; i++) {
    v[i] = strtod(s, &end);
    if (end == s || !isfinite(v[i])) return -1;
    s = end;
    if (i < n - 1) {
      if (*s != ',') return -1;
      s++;
    }
  }
  return *s ? -1 : 0;
}

/* "A<sep>B" into two strings (both non-empty). */
static int split2(const char *value, char sep, char **a, char **b, ff_ctx *ctx) {
  const char *p = strchr(value, sep);
  if (!p || p == value || !p[1]) return -1;
  size_t n = (size_t)(p - value);
  *a = malloc(n + 1);
  if (!*a) return ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (surgery)");
  memcpy(*a, value, n);
  (*a)[n] = '\0';
  return ff_strdup(p + 1, b, ctx);
}

int ff_surgery_parse_option(ff_surgery *s, const char *option, const char *value, ff_ctx *ctx) {
  int err = FF_OK;
  char origin[512];
  snprintf(origin, sizeof(origin), "option %s %s", option, value);
  ff_surgery_op *op = NULL;
  if (!strcmp(option, "--remove")) {
    FF_CHECK(ctx, (op = ff_surgery_add(s, FF_SURGERY_REMOVE_BONE, ctx)) != NULL, FF_ERR_MEMORY, "out of memory");
    const char *colon = strchr(value, ':');
    if (!colon) {
      FF_TRY(ff_strdup(value, &op->name, ctx));
    } else {
      if (colon == value || !colon[1]) FF_TRY(opt_error(option, value, ctx, "NAME or BUNDLE:R1,R2,... (rod numbers)"));
      op->kind = FF_SURGERY_REMOVE_LIGAMENT;
      op->name = strndup(value, (size_t)(colon - value));
      FF_CHECK(ctx, op->name != NULL, FF_ERR_MEMORY, "out of memory");
      const char *p = colon + 1;
      while (*p) {
        char *end;
        long r = strtol(p, &end, 10);
        if (end == p || r < 1 || r > 100000 || (*end && *end != ','))
          FF_TRY(opt_error(option, value, ctx, "BUNDLE:R1,R2,... with rod numbers >= 1"));
        int *nr = realloc(op->rods, ((size_t)op->nrods + 1) * sizeof(int));
        FF_CHECK(ctx, nr != NULL, FF_ERR_MEMORY, "out of memory");
        op->rods = nr;
        op->rods[op->nrods++] = (int)r;
        p = *end ? end + 1 : end;
      }
    }
  } else if (!strcmp(option, "--cut")) {
    double v[6];
    char nums[512];
    const char *at = strchr(value, '@');
    snprintf(nums, sizeof(nums), "%.*s", at ? (int)(at - value) : (int)strlen(value), value);
    if (parse_numbers(nums, 6, v) || (at && !at[1]))
      FF_TRY(opt_error(option, value, ctx, "PX,PY,PZ,NX,NY,NZ[@BONE,BONE...]: a point of the plane and its normal towards "
                                           "the part removed (mm), and the bones it cuts (default: all)"));
    FF_CHECK(ctx, (op = ff_surgery_add(s, FF_SURGERY_CUT, ctx)) != NULL, FF_ERR_MEMORY, "out of memory");
    memcpy(op->point, v, sizeof(op->point));
    memcpy(op->normal, v + 3, sizeof(op->normal));
    for (const char *p = at ? at + 1 : NULL; p && *p;) {
      const char *e = strchr(p, ',');
      size_t n = e ? (size_t)(e - p) : strlen(p);
      if (n == 0) FF_TRY(opt_error(option, value, ctx, "bone names separated by single commas after '@'"));
      char **nb = realloc(op->bones, ((size_t)op->nbones + 1) * sizeof(char *));
      FF_CHECK(ctx, nb != NULL, FF_ERR_MEMORY, "out of memory");
      op->bones = nb;
      op->bones[op->nbones] = strndup(p, n);
      FF_CHECK(ctx, op->bones[op->nbones] != NULL, FF_ERR_MEMORY, "out of memory");
      op->nbones++;
      p = e ? e + 1 : p + n;
    }
  } else if (!strcmp(option, "--fuse")) {
    FF_CHECK(ctx, (op = ff_surgery_add(s, FF_SURGERY_FUSE, ctx)) != NULL, FF_ERR_MEMORY, "out of memory");
    int e = split2(value, ',', &op->name, &op->name2, ctx);
    if (e < 0) FF_TRY(opt_error(option, value, ctx, "BONE_A,BONE_B (two articulating bones)"));
    FF_TRY(e);
  } else if (!strcmp(option, "--scale")) {
    FF_CHECK(ctx, (op = ff_surgery_add(s, FF_SURGERY_SCALE, ctx)) != NULL, FF_ERR_MEMORY, "out of memory");
    char *rest = NULL;
    int e = split2(value, '=', &op->name, &rest, ctx);
    if (e < 0) FF_TRY(opt_error(option, value, ctx, "TISSUE=FACTOR or TISSUE=FACTOR@BONE_OR_BUNDLE"));
    FF_TRY(e);
    char *at = strchr(rest, '@'), *end;
    if (at) *at = '\0';
    op->factor = strtod(rest, &end);
    int bad = end == rest || *end || !(op->factor > 0) || !isfinite(op->factor) || (at && !at[1]);
    if (!bad && at) {
      op->where = FF_WHERE_BONE; /* a bundle if no bone has the name (resolved against the model) */
      bad = ff_strdup(at + 1, &op->where_name, ctx) != FF_OK;
    }
    free(rest);
    if (bad) FF_TRY(opt_error(option, value, ctx, "TISSUE=FACTOR[@BONE_OR_BUNDLE] with a factor > 0"));
  } else if (!strcmp(option, "--reattach")) {
    FF_CHECK(ctx, (op = ff_surgery_add(s, FF_SURGERY_REATTACH, ctx)) != NULL, FF_ERR_MEMORY, "out of memory");
    int e = split2(value, '=', &op->name, &op->name2, ctx);
    if (e < 0) FF_TRY(opt_error(option, value, ctx, "LOAD=REGION"));
    FF_TRY(e);
  } else if (!strcmp(option, "--drop-load")) {
    FF_CHECK(ctx, (op = ff_surgery_add(s, FF_SURGERY_DROP_LOAD, ctx)) != NULL, FF_ERR_MEMORY, "out of memory");
    FF_TRY(ff_strdup(value, &op->name, ctx));
  } else {
    FF_RAISE(ctx, FF_ERR_INTERNAL, "ff_surgery_parse_option: unknown option %s", option);
  }
  FF_TRY(ff_strdup(origin, &op->origin, ctx));
cleanup:
  return err;
}

/* ---- applying ------------------------------------------------------------------------------------ */

static int op_error(const ff_surgery_op *op, ff_ctx *ctx, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int op_error(const ff_surgery_op *op, ff_ctx *ctx, const char *fmt, ...) {
  char msg[1792];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: %s: %s", op->origin ? op->origin : "surgery",
                  ff_surgery_kind_name[op->kind], msg);
}

/* Append to a fixed buffer, truncating. */
static void cat(char *buf, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void cat(char *buf, size_t n, const char *fmt, ...) {
  size_t len = strlen(buf);
  if (len + 1 >= n) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + len, n - len, fmt, ap);
  va_end(ap);
}

static void bone_list(const ff_foot *f, const int *gone, char *buf, size_t n) {
  buf[0] = '\0';
  for (int b = 0, k = 0; b < f->nbone; b++)
    if (!gone || !gone[b]) cat(buf, n, "%s%s", k++ ? ", " : "", f->bone[b].name);
}

static void bundle_list(const ff_foot *f, char *buf, size_t n) {
  buf[0] = '\0';
  for (int i = 0; i < f->nlig; i++) cat(buf, n, "%s%s", i ? ", " : "", f->lig[i].name);
}

static int find_bundle(const ff_foot *f, const char *name) {
  for (int i = 0; i < f->nlig; i++)
    if (!strcmp(f->lig[i].name, name)) return i;
  return -1;
}

static int find_art(const ff_foot *f, int a, int b) {
  for (int k = 0; k < f->nart; k++)
    if ((f->art[2 * k] == a && f->art[2 * k + 1] == b) || (f->art[2 * k] == b && f->art[2 * k + 1] == a)) return k;
  return -1;
}

static double beyond(const ff_surgery_op *op, const double *x) {
  return (x[0] - op->point[0]) * op->normal[0] + (x[1] - op->point[1]) * op->normal[1] +
         (x[2] - op->point[2]) * op->normal[2];
}

static double ffdot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Whether cut op takes bone b (original index): every bone, or the bones it lists. */
static int cut_takes(const ff_surgery_op *op, int b) {
  if (!op->nbones) return 1;
  for (int j = 0; j < op->nbones; j++)
    if (op->bone_ids && op->bone_ids[j] == b) return 1;
  return 0;
}

/* The parts a bone-restricted cut takes off its bones (surfaces as they were). */
typedef struct {
  int n;
  ff_surface *s;
} removed_parts;

/* What the operations do to the model, decided before anything is rebuilt. */
typedef struct {
  int *bone_gone;     /* nbone: 0 kept, else 1 + the op that removed it */
  int *bone_cut;      /* nbone: cut by some plane */
  int *bundle_gone;   /* nlig: 0 kept, else 1 + the op */
} plan;

/* A bone removed by op k (bone_gone), checked not to be gone already. */
static int remove_bone(const ff_surgery *s, int k, const ff_foot *f, plan *P, int b, ff_ctx *ctx) {
  if (P->bone_gone[b])
    return op_error(&s->op[k], ctx, "bone '%s' is removed already (by %s)", f->bone[b].name,
                    s->op[P->bone_gone[b] - 1].origin);
  P->bone_gone[b] = k + 1;
  return FF_OK;
}

/* The cut of op k: each remaining bone imported and classified against the plane. */
static int classify_cut(const ff_surgery *s, int k, const ff_foot *f, plan *P, removed_parts *rp, ff_ctx *ctx) {
  int err = FF_OK, nbeyond = 0, ncut = 0, nleft = 0, *gone_now = NULL;
  ff_surgery_op *op = &s->op[k];
  ff_surface surf;
  ff_surface_init(&surf);
  double nn = sqrt(op->normal[0] * op->normal[0] + op->normal[1] * op->normal[1] + op->normal[2] * op->normal[2]);
  if (!(nn > 0) || !isfinite(nn)) FF_TRY(op_error(op, ctx, "the plane's normal is zero"));
  for (int i = 0; i < 3; i++) op->normal[i] /= nn;
  FF_CALLOC(ctx, gone_now, f->nbone);
  if (op->nbones) {
    char list[1600];
    FF_CALLOC(ctx, op->bone_ids, op->nbones);
    for (int j = 0; j < op->nbones; j++) {
      int b = ff_foot_find_bone(f, op->bones[j]);
      if (b < 0) {
        bone_list(f, NULL, list, sizeof(list));
        FF_TRY(op_error(op, ctx, "no bone '%s' in %s (its bones: %s)", op->bones[j], f->path, list));
      }
      if (P->bone_gone[b])
        FF_TRY(op_error(op, ctx, "bone '%s' is removed already (by %s)", op->bones[j], s->op[P->bone_gone[b] - 1].origin));
      for (int q = 0; q < j; q++)
        if (op->bone_ids[q] == b) FF_TRY(op_error(op, ctx, "bone '%s' is listed twice", op->bones[j]));
      op->bone_ids[j] = b;
    }
  }
  for (int b = 0; b < f->nbone; b++) {
    if (P->bone_gone[b] || !cut_takes(op, b)) continue;
    FF_TRY(ff_foot_bone_import(f, b, &surf, ctx));
    if (f->scan.has_transform) ff_surface_transform(&surf, 1.0, f->scan.transform);
    int nb = 0;
    for (int v = 0; v < surf.nvert; v++) nb += beyond(op, surf.x + 3 * v) > 0;
    if (nb == surf.nvert) gone_now[b] = 1, nbeyond++;
    else if (nb > 0) P->bone_cut[b] = 1, ncut++, nleft++;
    else nleft++;
    if (op->nbones && nb > 0) { /* the part it takes, as it was: the soft tissue nearer to it goes too */
      ff_surface *r = realloc(rp[k].s, ((size_t)rp[k].n + 1) * sizeof(*r));
      FF_CHECK(ctx, r != NULL, FF_ERR_MEMORY, "out of memory (surgery)");
      rp[k].s = r;
      const double rev[3] = {-op->normal[0], -op->normal[1], -op->normal[2]};
      int state;
      FF_TRY(ff_surface_clip(&surf, rev, -ffdot(op->normal, op->point), &r[rp[k].n], &state, ctx));
      rp[k].n++;
    }
    ff_surface_free(&surf);
  }
  if (nbeyond == 0 && ncut == 0)
    FF_TRY(op_error(op, ctx, "the plane through (%g, %g, %g) with normal (%.3f, %.3f, %.3f) removes nothing: no bone "
                             "lies beyond it (the normal points towards the part removed)",
                    op->point[0], op->point[1], op->point[2], op->normal[0], op->normal[1], op->normal[2]));
  if (nleft == 0 && !op->nbones)
    FF_TRY(op_error(op, ctx, "the plane through (%g, %g, %g) with normal (%.3f, %.3f, %.3f) removes every bone; the "
                             "normal points towards the part removed",
                    op->point[0], op->point[1], op->point[2], op->normal[0], op->normal[1], op->normal[2]));
  for (int b = 0; b < f->nbone; b++)
    if (gone_now[b]) P->bone_gone[b] = k + 1;
  op->count = ncut;
cleanup:
  ff_surface_free(&surf);
  free(gone_now);
  return err;
}

/* The parts of a region that survive: not on a removed bone, not beyond a cut plane. */
static int part_survives(const ff_surgery *s, const plan *P, const ff_foot_part *pt) {
  if (P->bone_gone[pt->bone]) return 0;
  for (int k = 0; k < s->nop; k++)
    if (s->op[k].kind == FF_SURGERY_CUT && cut_takes(&s->op[k], pt->bone) && beyond(&s->op[k], pt->at) > 0) return 0;
  return 1;
}

static int keep_parts(const ff_surgery *s, const plan *P, ff_foot_region *g) {
  int n = 0;
  for (int i = 0; i < g->npart; i++)
    if (part_survives(s, P, &g->part[i])) g->part[n++] = g->part[i];
  int lost = g->npart - n;
  g->npart = n;
  return lost;
}

/* The op responsible for a part being lost: the bone's remover, else the first cut beyond. */
static int part_killer(const ff_surgery *s, const plan *P, const ff_foot_part *pt) {
  if (P->bone_gone[pt->bone]) return P->bone_gone[pt->bone] - 1;
  for (int k = 0; k < s->nop; k++)
    if (s->op[k].kind == FF_SURGERY_CUT && cut_takes(&s->op[k], pt->bone) && beyond(&s->op[k], pt->at) > 0) return k;
  return -1;
}

/* Resolve each operation against the original model into P (and the ops' indices). */
static int resolve(ff_surgery *s, const ff_foot *f, const ff_case *c, plan *P, removed_parts *rp, ff_ctx *ctx) {
  int err = FF_OK;
  char list[1600];
  for (int k = 0; k < s->nop; k++) {
    ff_surgery_op *op = &s->op[k];
    switch (op->kind) {
      case FF_SURGERY_REMOVE_BONE: {
        int b = ff_foot_find_bone(f, op->name);
        if (b < 0 && find_bundle(f, op->name) >= 0) {
          op->kind = FF_SURGERY_REMOVE_LIGAMENT; /* --remove NAME of a bundle */
          k--;
          continue;
        }
        if (b < 0 && op->origin && !strncmp(op->origin, "option", 6)) { /* --remove takes either */
          char bundles[1600];
          bone_list(f, NULL, list, sizeof(list));
          bundle_list(f, bundles, sizeof(bundles));
          FF_TRY(op_error(op, ctx, "no bone or ligament bundle '%s' in %s (its bones: %s; its bundles: %s)", op->name,
                          f->path, list, bundles));
        }
        if (b < 0) {
          bone_list(f, NULL, list, sizeof(list));
          FF_TRY(op_error(op, ctx, "no bone '%s' in %s (its bones: %s)", op->name, f->path, list));
        }
        FF_TRY(remove_bone(s, k, f, P, b, ctx));
        op->bone = b;
        break;
      }
      case FF_SURGERY_REMOVE_LIGAMENT: {
        int i = find_bundle(f, op->name);
        if (i < 0) {
          bundle_list(f, list, sizeof(list));
          FF_TRY(op_error(op, ctx, "no ligament bundle '%s' in %s (its bundles: %s)", op->name, f->path, list));
        }
        if (P->bundle_gone[i])
          FF_TRY(op_error(op, ctx, "bundle '%s' is removed already (by %s)", op->name, s->op[P->bundle_gone[i] - 1].origin));
        for (int j = 0; j < op->nrods; j++) {
          if (op->rods[j] < 1 || op->rods[j] > f->lig[i].rods)
            FF_TRY(op_error(op, ctx, "bundle '%s' has rods 1 to %d, not %d", op->name, f->lig[i].rods, op->rods[j]));
          for (int q = 0; q < j; q++)
            if (op->rods[q] == op->rods[j]) FF_TRY(op_error(op, ctx, "rod %d of '%s' is listed twice", op->rods[j], op->name));
        }
        for (int q = 0; q < k; q++)
          if (s->op[q].kind == FF_SURGERY_REMOVE_LIGAMENT && s->op[q].bundle == i)
            FF_TRY(op_error(op, ctx, "bundle '%s' is operated on already (by %s); list its rods in one operation",
                            op->name, s->op[q].origin));
        if (op->nrods == f->lig[i].rods) op->nrods = 0; /* every rod: the whole bundle */
        if (op->nrods == 0) P->bundle_gone[i] = k + 1;
        op->bundle = i;
        break;
      }
      case FF_SURGERY_CUT: FF_TRY(classify_cut(s, k, f, P, rp, ctx)); break;
      case FF_SURGERY_FUSE: {
        const char *nm[2] = {op->name, op->name2};
        int b[2];
        for (int j = 0; j < 2; j++) {
          b[j] = ff_foot_find_bone(f, nm[j]);
          if (b[j] < 0) {
            bone_list(f, NULL, list, sizeof(list));
            FF_TRY(op_error(op, ctx, "no bone '%s' in %s (its bones: %s)", nm[j], f->path, list));
          }
          if (P->bone_gone[b[j]])
            FF_TRY(op_error(op, ctx, "bone '%s' is removed (by %s)", nm[j], s->op[P->bone_gone[b[j]] - 1].origin));
        }
        int a = find_art(f, b[0], b[1]);
        if (a < 0) {
          list[0] = '\0';
          for (int q = 0; q < f->nart; q++)
            if (f->art[2 * q] == b[0] || f->art[2 * q + 1] == b[0])
              cat(list, sizeof(list), "%s%s", list[0] ? ", " : "", f->bone[f->art[2 * q] == b[0] ? f->art[2 * q + 1] : f->art[2 * q]].name);
          FF_TRY(op_error(op, ctx, "bones '%s' and '%s' do not articulate in %s ('%s' articulates with: %s)", nm[0], nm[1],
                          f->path, nm[0], list[0] ? list : "nothing"));
        }
        for (int q = 0; q < k; q++)
          if (s->op[q].kind == FF_SURGERY_FUSE && s->op[q].art == a)
            FF_TRY(op_error(op, ctx, "the joint %s - %s is fused already (by %s)", nm[0], nm[1], s->op[q].origin));
        op->bone = b[0], op->bone2 = b[1], op->art = a;
        break;
      }
      case FF_SURGERY_SCALE: {
        int t = -1;
        for (int q = 0; q < FF_FOOT_NMAT; q++)
          if (!strcmp(op->name, ff_foot_material_key[q])) t = q;
        if (t < 0)
          FF_TRY(op_error(op, ctx, "no tissue '%s' (expected bone, cartilage, fat_pad, ligament or plantar_fascia)", op->name));
        op->tissue = t;
        const int rod = t >= FF_FOOT_MAT_LIGAMENT;
        if (op->where == FF_WHERE_BONE && rod) op->where = FF_WHERE_BUNDLE; /* --scale ligament=2@bundle */
        if (op->where == FF_WHERE_BONE) {
          op->bone = ff_foot_find_bone(f, op->where_name);
          if (op->bone < 0) {
            bone_list(f, NULL, list, sizeof(list));
            FF_TRY(op_error(op, ctx, "no bone '%s' in %s (its bones: %s)", op->where_name, f->path, list));
          }
          if (t == FF_FOOT_MAT_FAT_PAD)
            FF_TRY(op_error(op, ctx, "the fat pad is one body under all its bones: give a box or a ball, not a bone"));
          if (rod) FF_TRY(op_error(op, ctx, "a rod tissue is scaled for a bundle or as a whole, not at a bone"));
        } else if (op->where == FF_WHERE_BUNDLE) {
          if (!rod) FF_TRY(op_error(op, ctx, "'%s' is not a rod tissue: a bundle selects ligament or plantar_fascia rods", op->name));
          op->bundle = find_bundle(f, op->where_name);
          if (op->bundle < 0) {
            bundle_list(f, list, sizeof(list));
            FF_TRY(op_error(op, ctx, "no ligament bundle '%s' in %s (its bundles: %s)", op->where_name, f->path, list));
          }
          int want = f->lig[op->bundle].law == FF_LAW_PLANTAR_FASCIA ? FF_FOOT_MAT_PLANTAR_FASCIA : FF_FOOT_MAT_LIGAMENT;
          if (want != t)
            FF_TRY(op_error(op, ctx, "bundle '%s' is of tissue '%s', not '%s'", op->where_name, ff_foot_material_key[want], op->name));
        } else if ((op->where == FF_WHERE_BOX || op->where == FF_WHERE_BALL) && rod) {
          FF_TRY(op_error(op, ctx, "rods are selected by bundle, not by a box or a ball"));
        }
        break;
      }
      case FF_SURGERY_REATTACH:
      case FF_SURGERY_DROP_LOAD: {
        int found = 0;
        if (!c) FF_TRY(op_error(op, ctx, "there is no case whose loads it could change"));
        for (int i = 0; i < c->nload && !found; i++) found = !strcmp(c->load[i].name, op->name);
        if (!found) {
          list[0] = '\0';
          for (int i = 0; i < c->nload; i++) cat(list, sizeof(list), "%s%s", i ? ", " : "", c->load[i].name);
          FF_TRY(op_error(op, ctx, "no load '%s' in %s (its loads: %s)", op->name, c->path, list));
        }
        for (int q = 0; q < k; q++)
          if ((s->op[q].kind == FF_SURGERY_REATTACH || s->op[q].kind == FF_SURGERY_DROP_LOAD) && !strcmp(s->op[q].name, op->name))
            FF_TRY(op_error(op, ctx, "load '%s' is re-attached or dropped already (by %s)", op->name, s->op[q].origin));
        break;
      }
      case FF_SURGERY_NKIND: FF_RAISE(ctx, FF_ERR_INTERNAL, "surgery: bad kind");
    }
  }
cleanup:
  return err;
}

static void free_bundle(ff_foot_ligament *L) {
  free(L->name);
  free(L->from.name);
  free(L->from.part);
  free(L->to.name);
  free(L->to.part);
}

/* The model file rebuilt without what is gone; map[b] = the new index of bone b (-1). */
static int rebuild(ff_surgery *s, ff_foot *f, plan *P, int *map, int *lig_map, ff_ctx *ctx) {
  int err = FF_OK, *said = NULL;
  const int nb0 = f->nbone;
  FF_CALLOC(ctx, said, s->nop);
  /* bundles: gone by name, or with an end left without parts */
  for (int i = 0; i < f->nlig; i++) {
    ff_foot_ligament *L = &f->lig[i];
    if (P->bundle_gone[i]) continue;
    ff_foot_region *end[2] = {&L->from, &L->to};
    for (int e = 0; e < 2 && !P->bundle_gone[i]; e++) {
      int killer = -1;
      for (int q = 0; q < end[e]->npart && killer < 0; q++) killer = part_killer(s, P, &end[e]->part[q]);
      int lost = keep_parts(s, P, end[e]);
      if (end[e]->npart == 0) P->bundle_gone[i] = killer + 1;
      else if (lost && killer >= 0)
        cat(s->op[killer].done, sizeof(s->op[killer].done), "; bundle %s keeps %d of its %s parts", L->name,
            end[e]->npart, e ? "insertion" : "origin");
    }
  }
  int n = 0;
  for (int i = 0; i < f->nlig; i++) {
    lig_map[i] = -1;
    if (P->bundle_gone[i]) {
      ff_surgery_op *op = &s->op[P->bundle_gone[i] - 1];
      if (op->kind != FF_SURGERY_REMOVE_LIGAMENT)
        cat(op->done, sizeof(op->done), "%s%s", said[P->bundle_gone[i] - 1]++ ? ", " : "; bundles removed: ",
            f->lig[i].name);
      free_bundle(&f->lig[i]);
      continue;
    }
    lig_map[i] = n;
    f->lig[n++] = f->lig[i];
  }
  f->nlig = n;
  /* regions */
  n = 0;
  for (int g = 0; g < f->nregion; g++) {
    ff_foot_region *R = &f->region[g];
    int killer = -1;
    for (int q = 0; q < R->npart && killer < 0; q++) killer = part_killer(s, P, &R->part[q]);
    keep_parts(s, P, R);
    if (R->npart == 0) {
      if (killer >= 0) cat(s->op[killer].done, sizeof(s->op[killer].done), "; region %s gone", R->name);
      free(R->name);
      free(R->part);
      continue;
    }
    f->region[n++] = *R;
  }
  f->nregion = n;
  /* articulations, covers, MTP axes */
  n = 0;
  for (int a = 0; a < f->nart; a++)
    if (!P->bone_gone[f->art[2 * a]] && !P->bone_gone[f->art[2 * a + 1]]) {
      for (int q = 0; q < s->nop; q++)
        if (s->op[q].kind == FF_SURGERY_FUSE && s->op[q].art == a) s->op[q].art = n;
      f->art[2 * n] = f->art[2 * a], f->art[2 * n + 1] = f->art[2 * a + 1];
      if (f->art_line) f->art_line[n] = f->art_line[a];
      if (f->art_max_gap) f->art_max_gap[n] = f->art_max_gap[a];
      if (f->art_slack) f->art_slack[n] = f->art_slack[a];
      n++;
    }
  f->nart = n;
  n = 0;
  for (int k = 0; k < f->fat.ncover; k++)
    if (!P->bone_gone[f->fat.cover[k].bone]) f->fat.cover[n++] = f->fat.cover[k];
  f->fat.ncover = n;
  n = 0;
  for (int k = 0; k < f->pos.nmtp; k++)
    if (!P->bone_gone[f->pos.mtp_toe[k]]) f->pos.mtp_toe[n] = f->pos.mtp_toe[k], f->pos.mtp[n++] = f->pos.mtp[k];
  f->pos.nmtp = n;
  /* bones, and every bone index through map */
  n = 0;
  for (int b = 0; b < nb0; b++) {
    map[b] = -1;
    if (P->bone_gone[b]) {
      free(f->bone[b].name);
      free(f->bone[b].file);
      for (int k = 0; k < f->bone[b].nmore; k++) free(f->bone[b].more[k]);
      free(f->bone[b].more);
      continue;
    }
    map[b] = n;
    f->bone[n++] = f->bone[b];
  }
  f->nbone = n;
  for (int a = 0; a < 2 * f->nart; a++) f->art[a] = map[f->art[a]];
  for (int k = 0; k < f->fat.ncover; k++) f->fat.cover[k].bone = map[f->fat.cover[k].bone];
  for (int k = 0; k < f->pos.nmtp; k++) f->pos.mtp_toe[k] = map[f->pos.mtp_toe[k]];
  for (int i = 0; i < f->nlig; i++) {
    ff_foot_region *end[2] = {&f->lig[i].from, &f->lig[i].to};
    for (int e = 0; e < 2; e++)
      for (int q = 0; q < end[e]->npart; q++) end[e]->part[q].bone = map[end[e]->part[q].bone];
  }
  for (int g = 0; g < f->nregion; g++)
    for (int q = 0; q < f->region[g].npart; q++) f->region[g].part[q].bone = map[f->region[g].part[q].bone];
  ff_foot_landmarks *L = &f->landmarks;
  int *lm[] = {&L->heel, &L->talus, &L->navicular, &L->hallux, L->metatarsal, L->metatarsal + 1, L->metatarsal + 2,
               L->metatarsal + 3, L->metatarsal + 4};
  for (size_t k = 0; k < sizeof(lm) / sizeof(lm[0]); k++)
    if (*lm[k] >= 0) *lm[k] = map[*lm[k]];
cleanup:
  free(said);
  return err;
}

/* Tendon path points on removed bones dropped (the tendon then ends at its last point that
 * remains), bodies renumbered. */
static void rebuild_tendons(ff_tendons *t, const int *map) {
  for (int k = 0; k < t->ntendon; k++) {
    ff_tendon *T = &t->tendon[k];
    int n = 0, pulley = -1;
    for (int i = 0; i < T->npoint; i++) {
      ff_tendon_point p = T->point[i];
      if (p.body != FF_BODY_SHANK) {
        if (map[p.body] < 0) continue;
        p.body = map[p.body];
      }
      if (i == T->pulley_index) pulley = n;
      T->point[n++] = p;
    }
    T->npoint = n;
    T->pulley_index = pulley;
    if (pulley < 0 || pulley == 0 || pulley >= n - 1) T->pulley_index = -1;
    if (T->pulley_index < 0 && T->pulley) {
      free(T->pulley);
      T->pulley = NULL;
    }
  }
}

/* The case's loads: re-attached, dropped, and each checked to have its regions. */
static int rebuild_loads(ff_surgery *s, ff_foot *f, ff_case *c, char **gone_region, int *gone_by, int ngone,
                         ff_ctx *ctx) {
  int err = FF_OK;
  for (int k = 0; k < s->nop; k++) {
    ff_surgery_op *op = &s->op[k];
    if (op->kind != FF_SURGERY_REATTACH && op->kind != FF_SURGERY_DROP_LOAD) continue;
    int i = 0;
    while (strcmp(c->load[i].name, op->name)) i++;
    ff_case_load *l = &c->load[i];
    if (op->kind == FF_SURGERY_DROP_LOAD) {
      snprintf(op->done, sizeof(op->done), "load %s (%.0f N on %s) dropped", l->name, l->force, l->region);
      free(l->name);
      free(l->region);
      free(l->region_to);
      free(l->tendon);
      free(l->source);
      memmove(l, l + 1, (size_t)(c->nload - i - 1) * sizeof(*l));
      c->nload--;
      continue;
    }
    if (ff_foot_find_region(f, op->name2) < 0) {
      char list[1600] = "";
      for (int g = 0; g < f->nregion; g++) cat(list, sizeof(list), "%s%s", g ? ", " : "", f->region[g].name);
      FF_TRY(op_error(op, ctx, "no region '%s' in the model after the surgery (its regions: %s)", op->name2, list));
    }
    FF_CHECK(ctx, l->direction != FF_DIRECTION_PAIR, FF_ERR_INPUT, "%s: reattach: load '%s' is a pair; drop it instead",
             op->origin, l->name);
    snprintf(op->done, sizeof(op->done), "load %s (%.0f N) moved from %s to %s", l->name, l->force, l->region, op->name2);
    free(l->region);
    FF_TRY(ff_strdup(op->name2, &l->region, ctx));
  }
  FF_CHECK(ctx, c->nload > 0, FF_ERR_INPUT, "%s: the surgery drops every load of the case", c->path);
  for (int i = 0; i < c->nload; i++) {
    ff_case_load *l = &c->load[i];
    const char *regs[2] = {l->region, l->region_to};
    for (int e = 0; e < 2; e++) {
      if (!regs[e] || ff_foot_find_region(f, regs[e]) >= 0) continue;
      for (int g = 0; g < ngone; g++)
        if (!strcmp(gone_region[g], regs[e]))
          FF_RAISE(ctx, FF_ERR_INPUT,
                   "%s:%d:%d: load '%s' acts on region '%s', which %s removes; re-attach it (reattach: {load: %s, "
                   "region: ...}) or drop it (drop_load: %s)",
                   c->path, l->line, l->col, l->name, regs[e], s->op[gone_by[g]].origin, l->name, l->name);
    }
  }
cleanup:
  return err;
}

/* One body: every bone joined to the others by articulations, bundles or the soft tissue (the
 * bones the pad covers are all in it), and some pad left on the ground. The body is the largest
 * group (the talus's on a tie); a bone outside it is loose. */
static int check_support(const ff_foot *f, const char *where, ff_ctx *ctx) {
  int err = FF_OK, *comp = NULL, *stack = NULL, *size = NULL;
  FF_CALLOC(ctx, comp, f->nbone);
  FF_CALLOC(ctx, stack, f->nbone);
  FF_CALLOC(ctx, size, f->nbone + 1);
  int ncomp = 0;
  for (int b0 = 0; b0 < f->nbone; b0++) {
    if (comp[b0]) continue;
    int ns = 0;
    comp[b0] = ++ncomp;
    stack[ns++] = b0;
    while (ns) {
      int b = stack[--ns], cover = 0;
      size[ncomp]++;
      for (int k = 0; k < f->fat.ncover; k++) cover |= f->fat.cover[k].bone == b;
      for (int o = 0; o < f->nbone; o++) {
        if (comp[o]) continue;
        int joined = 0;
        for (int a = 0; a < f->nart && !joined; a++)
          joined = (f->art[2 * a] == b && f->art[2 * a + 1] == o) || (f->art[2 * a] == o && f->art[2 * a + 1] == b);
        for (int k = 0; k < f->fat.ncover && cover && !joined; k++) joined = f->fat.cover[k].bone == o;
        for (int i = 0; i < f->nlig && !joined; i++) {
          const ff_foot_ligament *L = &f->lig[i];
          int hb = 0, ho = 0;
          const ff_foot_region *end[2] = {&L->from, &L->to};
          for (int e = 0; e < 2; e++)
            for (int q = 0; q < end[e]->npart; q++) hb |= end[e]->part[q].bone == b, ho |= end[e]->part[q].bone == o;
          joined = hb && ho;
        }
        if (joined) comp[o] = ncomp, stack[ns++] = o;
      }
    }
  }
  int body = 1;
  for (int c = 2; c <= ncomp; c++)
    if (size[c] > size[body] || (size[c] == size[body] && f->landmarks.talus >= 0 && comp[f->landmarks.talus] == c))
      body = c;
  char list[1024] = "";
  int nloose = 0;
  for (int b = 0; b < f->nbone; b++)
    if (comp[b] != body) cat(list, sizeof(list), "%s%s", nloose++ ? ", " : "", f->bone[b].name);
  FF_CHECK(ctx, nloose == 0, FF_ERR_INPUT,
           "%s: after the surgery bone%s %s %s loose: no articulation, ligament or soft tissue joins %s to the rest (remove "
           "%s too, or keep what holds %s)",
           where, nloose > 1 ? "s" : "", list, nloose > 1 ? "are" : "is", nloose > 1 ? "them" : "it", nloose > 1 ? "them" : "it",
           nloose > 1 ? "them" : "it");
  int ground = 0;
  for (int k = 0; k < f->fat.ncover; k++) ground |= f->fat.cover[k].aspect != FF_ASPECT_PLANTAR_LAYER;
  FF_CHECK(ctx, ground, FF_ERR_INPUT,
           "%s: after the surgery no fat pad reaches the ground (every bone the pad fills under is removed)", where);
cleanup:
  free(comp);
  free(stack);
  free(size);
  return err;
}

int ff_surgery_apply(ff_surgery *s, ff_foot *f, ff_tendons *t, ff_case *c, ff_ctx *ctx) {
  int err = FF_OK, ngone = 0;
  plan P = {0};
  int *map = NULL, *lig_map = NULL, *gone_by = NULL;
  char **gone_region = NULL;
  removed_parts *rp = NULL;
  if (s->nop == 0) return FF_OK;
  FF_CHECK(ctx, f->landmarks.talus >= 0 || f->nbone > 0, FF_ERR_INPUT, "surgery on an empty model");
  FF_CALLOC(ctx, P.bone_gone, f->nbone);
  FF_CALLOC(ctx, P.bone_cut, f->nbone);
  FF_CALLOC(ctx, P.bundle_gone, f->nlig + 1);
  FF_CALLOC(ctx, map, f->nbone);
  FF_CALLOC(ctx, lig_map, f->nlig + 1);
  FF_CALLOC(ctx, rp, s->nop);
  FF_TRY(resolve(s, f, c, &P, rp, ctx));
  /* the regions that will be gone, for the loads' messages */
  FF_CALLOC(ctx, gone_region, f->nregion + 1);
  FF_CALLOC(ctx, gone_by, f->nregion + 1);
  for (int g = 0; g < f->nregion; g++) {
    const ff_foot_region *R = &f->region[g];
    int alive = 0, killer = -1;
    for (int q = 0; q < R->npart; q++) {
      if (part_survives(s, &P, &R->part[q])) alive = 1;
      else if (killer < 0) killer = part_killer(s, &P, &R->part[q]);
    }
    if (!alive) {
      FF_TRY(ff_strdup(R->name, &gone_region[ngone], ctx));
      gone_by[ngone++] = killer;
    }
  }
  /* what each removal takes, described before the model is rebuilt */
  for (int k = 0; k < s->nop; k++) {
    ff_surgery_op *op = &s->op[k];
    char *d = op->done;
    const size_t nd = sizeof(op->done);
    switch (op->kind) {
      case FF_SURGERY_REMOVE_BONE: {
        int na = 0;
        for (int a = 0; a < f->nart; a++) na += f->art[2 * a] == op->bone || f->art[2 * a + 1] == op->bone;
        snprintf(d, nd, "bone %s removed with its %d articulation%s", op->name, na, na == 1 ? "" : "s");
        break;
      }
      case FF_SURGERY_REMOVE_LIGAMENT:
        if (op->nrods == 0) snprintf(d, nd, "bundle %s removed (%d rods)", op->name, f->lig[op->bundle].rods);
        else {
          snprintf(d, nd, "bundle %s: rods", op->name);
          for (int j = 0; j < op->nrods; j++) cat(d, nd, "%s %d", j ? "," : "", op->rods[j]);
          cat(d, nd, " of %d removed (the others keep their share, 1/%d of the bundle's law each)", f->lig[op->bundle].rods,
              f->lig[op->bundle].rods);
        }
        break;
      case FF_SURGERY_CUT: {
        snprintf(d, nd, "cut by the plane through (%.1f, %.1f, %.1f) mm, normal (%.3f, %.3f, %.3f) towards the part removed",
                 op->point[0], op->point[1], op->point[2], op->normal[0], op->normal[1], op->normal[2]);
        if (op->nbones) {
          cat(d, nd, ", of the bones");
          for (int j = 0; j < op->nbones; j++) cat(d, nd, "%s %s", j ? "," : "", op->bones[j]);
          cat(d, nd, " only (with the soft tissue nearer to their parts beyond it than to any other bone)");
        }
        int first = 1;
        for (int b = 0; b < f->nbone; b++)
          if (P.bone_gone[b] == k + 1) cat(d, nd, "%s%s", first ? "; bones removed: " : ", ", f->bone[b].name), first = 0;
        first = 1;
        for (int b = 0; b < f->nbone; b++)
          if (P.bone_cut[b] && !P.bone_gone[b]) cat(d, nd, "%s%s", first ? "; bones cut: " : ", ", f->bone[b].name), first = 0;
        break;
      }
      case FF_SURGERY_FUSE: snprintf(d, nd, "joint %s - %s fused (its cartilage meshed as bone)", op->name, op->name2); break;
      case FF_SURGERY_SCALE: {
        snprintf(d, nd, "%s stiffness x %g", op->name, op->factor);
        if (op->where == FF_WHERE_BONE) cat(d, nd, " at bone %s", op->where_name);
        else if (op->where == FF_WHERE_BUNDLE) cat(d, nd, " in bundle %s", op->where_name);
        else if (op->where == FF_WHERE_BOX)
          cat(d, nd, " in the box (%g, %g, %g) - (%g, %g, %g) mm", op->box[0], op->box[1], op->box[2], op->box[3], op->box[4],
              op->box[5]);
        else if (op->where == FF_WHERE_BALL)
          cat(d, nd, " within %g mm of (%g, %g, %g)", op->radius, op->at[0], op->at[1], op->at[2]);
        break;
      }
      default: break;
    }
  }
  FF_TRY(rebuild(s, f, &P, map, lig_map, ctx));
  /* renumber the ops' indices */
  for (int k = 0; k < s->nop; k++) {
    ff_surgery_op *op = &s->op[k];
    if (op->kind == FF_SURGERY_FUSE || (op->kind == FF_SURGERY_SCALE && op->where == FF_WHERE_BONE)) {
      int *bs[2] = {&op->bone, &op->bone2};
      for (int j = 0; j < 2; j++)
        if (*bs[j] >= 0) {
          if (map[*bs[j]] < 0) FF_TRY(op_error(op, ctx, "its bone is removed by another operation"));
          *bs[j] = map[*bs[j]];
        }
    }
    if (op->kind == FF_SURGERY_REMOVE_LIGAMENT && op->nrods > 0) {
      if (lig_map[op->bundle] < 0)
        FF_TRY(op_error(op, ctx, "bundle '%s' is removed by another operation (it hangs on a bone that is gone)", op->name));
      op->bundle = lig_map[op->bundle];
    }
    if (op->kind == FF_SURGERY_SCALE && op->where == FF_WHERE_BUNDLE) {
      if (lig_map[op->bundle] < 0) FF_TRY(op_error(op, ctx, "bundle '%s' is removed by another operation", op->where_name));
      op->bundle = lig_map[op->bundle];
    }
    if (op->kind == FF_SURGERY_REMOVE_LIGAMENT && op->nrods == 0) op->bundle = -1;
  }
  if (t) rebuild_tendons(t, map);
  if (c) FF_TRY(rebuild_loads(s, f, c, gone_region, gone_by, ngone, ctx));
  FF_TRY(check_support(f, c ? c->path : f->path, ctx));
  /* the cuts for ff_foot_build: planes, the bones they cut (the edited model's), the parts taken */
  for (int q = 0; q < s->ncut; q++) {
    free(s->cut[q].bone);
    for (int r = 0; r < s->cut[q].nremoved; r++) ff_surface_free(&s->cut[q].removed[r]);
    free(s->cut[q].removed);
  }
  free(s->cut);
  s->cut = NULL;
  s->ncut = 0;
  int ncut = 0;
  for (int k = 0; k < s->nop; k++) ncut += s->op[k].kind == FF_SURGERY_CUT;
  if (ncut) {
    FF_CALLOC(ctx, s->cut, ncut);
    for (int k = 0; k < s->nop; k++) {
      const ff_surgery_op *op = &s->op[k];
      if (op->kind != FF_SURGERY_CUT) continue;
      ff_surgery_cut *c = &s->cut[s->ncut++];
      memcpy(c->plane, op->normal, 3 * sizeof(double));
      c->plane[3] = ffdot(op->normal, op->point);
      if (!op->nbones) continue;
      FF_CALLOC(ctx, c->bone, f->nbone + 1);
      for (int j = 0; j < op->nbones; j++)
        if (map[op->bone_ids[j]] >= 0) c->bone[map[op->bone_ids[j]]] = 1;
      c->nremoved = rp[k].n, c->removed = rp[k].s;
      rp[k].n = 0, rp[k].s = NULL;
    }
  }
cleanup:
  if (rp)
    for (int k = 0; k < s->nop; k++) {
      for (int r = 0; r < rp[k].n; r++) ff_surface_free(&rp[k].s[r]);
      free(rp[k].s);
    }
  free(rp);
  free(P.bone_gone);
  free(P.bone_cut);
  free(P.bundle_gone);
  free(map);
  free(lig_map);
  if (gone_region)
    for (int g = 0; g < ngone; g++) free(gone_region[g]);
  free(gone_region);
  free(gone_by);
  return err;
}

void ff_surgery_describe(const ff_surgery_op *op, int count, char *buf, size_t size) {
  snprintf(buf, size, "%s", op->done[0] ? op->done : ff_surgery_kind_name[op->kind]);
  switch (op->kind) {
    case FF_SURGERY_FUSE: cat(buf, size, ": %d hex8", count); break;
    case FF_SURGERY_SCALE: cat(buf, size, ": %d %s", count, op->tissue >= FF_FOOT_MAT_LIGAMENT ? "rods" : "hex8"); break;
    case FF_SURGERY_REMOVE_LIGAMENT:
      if (op->nrods) cat(buf, size, ": %d rods not made", count);
      break;
    default: break;
  }
}
