/* Writer of ff_model as an Abaqus/CalculiX deck that ff_inp_read reads back to the same model
 * and that CalculiX (ccx) runs for the laws it has (docs/deck.md).
 *
 * - Numbers: the shortest text that reads back to the same double, which fits CalculiX's
 *   20-character fields for almost every value (all 17-digit values from 1e-2 to 1e26); a value
 *   that needs more (17 digits, a sign and an exponent) is rounded to the most precise text that
 *   fits (relative change below 5e-15 down to 1e-85, 5e-14 below; docs/deck.md) and the count of
 *   such values is logged as a warning.
 * - Sections, hex formulations and rod shares are per element in the model but per element set
 *   in a deck: the writer covers each group of equal values with existing element sets that
 *   hold only that value, and adds a set FF_<WHAT>_<n> for the elements no set covers.
 * - Materials: each law writes back its own parameters (the params entry of its ops table, the
 *   inverse of create); *ELASTIC and *HYPERELASTIC where CalculiX has the law, footfe's
 *   extension keywords otherwise. A law without a params entry cannot be written.
 * - Steps: every step writes its full boundary and load lists with OP=NEW, so reading them back
 *   gives the same lists in the same order whatever the original deck's inheritance was. */
#include "footfe/io.h"
#include "io/inp_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * Numbers. */

/* "1.5e-05" -> "1.5e-5", "1e+20" -> "1e20". */
static void compact_exponent(char *s) {
  char *e = strchr(s, 'e');
  if (!e) return;
  char *w = e + 1, *p = e + 1;
  if (*p == '+')
    p++;
  else if (*p == '-')
    *w++ = *p++;
  while (*p == '0' && p[1]) p++;
  memmove(w, p, strlen(p) + 1);
}

/* "0.25" -> ".25", "-0.25" -> "-.25" (Fortran and strtod read both). */
static void strip_leading_zero(char *s) {
  char *p = s[0] == '-' ? s + 1 : s;
  if (p[0] == '0' && p[1] == '.') memmove(p, p + 1, strlen(p));
}

static int reads_back(const char *s, double x) {
  double y = strtod(s, NULL);
  return y == x && signbit(y) == signbit(x);
}

/* The shortest candidate text of x with p significant digits into out; 1 if it reads back
 * exactly. Candidates: %g, %e and plain decimal notation, each with a compact exponent; the
 * forms without the leading zero of "0.x" only when nothing else fits a field. */
static int best_at(double x, int p, char *out) {
  char c[8][400]; /* %.*g of a double with p <= 17 needs far less; sized for the compiler's bound */
  int nc = 0;
  /* Plain decimals first: on a tie in length "200" reads better than "2e2". */
  double ax = fabs(x);
  if (ax == 0.0 || (ax >= 1e-5 && ax < 1e17)) {
    int e10 = ax == 0.0 ? 0 : (int)floor(log10(ax));
    int dec = p - 1 - e10;
    snprintf(c[nc++], sizeof(c[0]), "%.*f", dec > 0 ? dec : 0, x);
  }
  snprintf(c[nc++], sizeof(c[0]), "%.*g", p, x);
  snprintf(c[nc++], sizeof(c[0]), "%.*e", p - 1, x);
  for (int i = 0; i < nc; i++) compact_exponent(c[i]);
  int nplain = nc;
  for (int i = 0; i < nplain; i++) {
    strcpy(c[nc], c[i]);
    strip_leading_zero(c[nc++]);
  }
  /* Integer mantissa, "-1.25e-7" -> "-125e-9": one character less than any form with a point. */
  {
    char m[40];
    snprintf(m, sizeof(m), "%.*e", p - 1, x);
    char *e = strchr(m, 'e'), *dot = strchr(m, '.');
    if (e && dot) {
      int ex = atoi(e + 1) - (int)(e - dot - 1);
      *e = '\0';
      memmove(dot, dot + 1, strlen(dot));
      snprintf(c[nc++], sizeof(c[0]), "%se%d", m, ex);
    }
  }
  int best = -1, exact = 0;
  size_t blen = 0;
  for (int i = 0; i < nc; i++) {
    int ok = reads_back(c[i], x);
    size_t len = strlen(c[i]);
    int better;
    if (best < 0 || ok != exact)
      better = best < 0 || ok;
    else if (i >= nplain) /* a form without the leading zero: only to fit the field */
      better = blen > FF_INP_FIELD_WIDTH && len < blen;
    else
      better = len < blen;
    if (better) {
      best = i;
      exact = ok;
      blen = len;
    }
  }
  strcpy(out, c[best]);
  return exact;
}

/* 1 if x printed with p significant digits reads back exactly. */
static int exact_at(double x, int p) {
  char s[40];
  snprintf(s, sizeof(s), "%.*e", p - 1, x);
  return reads_back(s, x);
}

int ff_inp_format_double(double x, char *buf) {
  char s[64];
  /* The fewest digits that read back: exactness is monotone in the digit count (correctly
   * rounded printing and reading), so bisect over 1..17 (17 always suffice for a double). */
  int lo = 1, hi = 17;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    if (exact_at(x, mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  if (best_at(x, lo, s) && strlen(s) <= FF_INP_FIELD_WIDTH) {
    strcpy(buf, s);
    return 1;
  }
  for (int p = 17; p >= 1; p--) {
    best_at(x, p, s);
    /* Rounding up may leave the range of double (DBL_MAX): take fewer digits then. */
    if (strlen(s) <= FF_INP_FIELD_WIDTH && isfinite(strtod(s, NULL))) {
      strcpy(buf, s);
      return reads_back(s, x);
    }
  }
  snprintf(buf, 32, "%.1e", x); /* unreachable: "%.0e" always fits */
  return 0;
}

typedef struct writer {
  FILE *fp;
  ff_ctx *ctx;
  const ff_model *m;
  long rounded; /* numbers that did not fit exactly */
} writer;

/* Number text; the buffer is one of a small ring so that several can sit in one printf. */
static const char *num(writer *w, double x, char ring[][32], int slot) {
  if (!ff_inp_format_double(x, ring[slot])) w->rounded++;
  return ring[slot];
}

/* Names go into "NAME=value" parameters and data fields: no separators, no blanks. */
static int check_name(writer *w, const char *what, const char *name) {
  if (!name || !name[0] || strpbrk(name, ",= \t\r\n*") || strlen(name) > 80)
    return ff_error(w->ctx, FF_ERR_INPUT, __FILE__, __LINE__,
                    "ff_inp_write: %s name '%s' cannot be written to a deck (expected 1-80 characters without "
                    "blanks, ',', '=' or '*')",
                    what, name ? name : "(null)");
  return FF_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Materials: each law writes back its own parameters (ff_solid_ops.params, ff_rod_ops.params). */

static void write_pairs(writer *w, const ff_params *p) {
  char ring[1][32];
  for (int i = 0; i < p->n; i++)
    fprintf(w->fp, "%s%s=%s%s", i ? ", " : "", p->item[i].name, num(w, p->item[i].value, ring, 0),
            i + 1 == p->n ? "\n" : "");
}

/* Value of parameter name in p, or NaN. */
static double param_value(const ff_params *p, const char *name) {
  double v;
  return ff_params_find(p, name, &v) ? v : NAN;
}

static int write_material(writer *w, const ff_material *mat) {
  int err = FF_OK;
  char ring[2][32];
  ff_params sp = {0}, rp = {0};
  FF_TRY(check_name(w, "material", mat->name));
  FF_CHECK(w->ctx, !mat->solid || mat->solid->params, FF_ERR_INPUT,
           "ff_inp_write: material '%s': solid law '%s' cannot write its parameters (no params entry)", mat->name,
           mat->solid->name);
  FF_CHECK(w->ctx, !mat->rod || mat->rod->params, FF_ERR_INPUT,
           "ff_inp_write: material '%s': rod law '%s' cannot write its parameters (no params entry)", mat->name,
           mat->rod->name);
  FF_CHECK(w->ctx, mat->solid_scale == 0.0 || mat->solid_scale == 1.0, FF_ERR_INPUT,
           "ff_inp_write: material '%s' has a stiffness scale (%g, virtual surgery) that a deck cannot state",
           mat->name, mat->solid_scale);
  if (mat->solid) FF_TRY(mat->solid->params(mat->solid_params, &sp, w->ctx));
  if (mat->rod) FF_TRY(mat->rod->params(mat->rod_params, &rp, w->ctx));
  fprintf(w->fp, "*MATERIAL, NAME=%s\n", mat->name);
  int rod_done = 0;
  const char *sl = mat->solid ? mat->solid->name : "";
  if (mat->solid && strcmp(sl, "svk") == 0) {
    double E = param_value(&sp, "E");
    fprintf(w->fp, "*ELASTIC\n%s, %s\n", num(w, E, ring, 0), num(w, param_value(&sp, "nu"), ring, 1));
    /* *ELASTIC also gives the rod law linear with the same E (ff_inp_read). */
    rod_done = mat->rod && strcmp(mat->rod->name, "linear") == 0 && param_value(&rp, "E") == E &&
               mat->rod_scale == 1.0;
  } else if (mat->solid && strcmp(sl, "neo_hookean") == 0) {
    fprintf(w->fp, "*HYPERELASTIC, NEO HOOKE\n%s, %s\n", num(w, param_value(&sp, "C10"), ring, 0),
            num(w, param_value(&sp, "D1"), ring, 1));
  } else if (mat->solid) {
    fprintf(w->fp, "*FOOTFE LAW, NAME=%s\n", sl);
    write_pairs(w, &sp);
  }
  if (mat->rod && !rod_done) {
    fprintf(w->fp, "*FOOTFE ROD LAW, NAME=%s", mat->rod->name);
    if (mat->rod_scale != 1.0) fprintf(w->fp, ", SCALE=%s", num(w, mat->rod_scale, ring, 0));
    fprintf(w->fp, "\n");
    if (rp.n) write_pairs(w, &rp);
  }
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * Covering per-element values with element sets. */
typedef struct cover_item {
  int set; /* < nelset: an element set of the model; otherwise generated set set - nelset */
  int cls; /* value class */
} cover_item;

typedef struct cover {
  int n, cap;
  cover_item *item;
} cover;

typedef struct gen_sets {
  int n;
  char **name;
  int *count;
  int **item;
} gen_sets;

static void gen_sets_free(gen_sets *g) {
  for (int i = 0; i < g->n; i++) {
    free(g->name[i]);
    free(g->item[i]);
  }
  free(g->name);
  free(g->count);
  free(g->item);
  memset(g, 0, sizeof(*g));
}

static int name_taken(const ff_model *m, const gen_sets *g, const char *name) {
  if (ff_model_find_elset(m, name) >= 0) return 1;
  for (int i = 0; i < g->n; i++)
    if (ff_strcasecmp(g->name[i], name) == 0) return 1;
  return 0;
}

static int cover_push(writer *w, cover *c, int set, int cls) {
  if (c->n == c->cap) {
    int ncap = c->cap ? 2 * c->cap : 16;
    cover_item *q = realloc(c->item, (size_t)ncap * sizeof(*q));
    if (!q) return ff_error(w->ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory");
    c->item = q;
    c->cap = ncap;
  }
  c->item[c->n++] = (cover_item){set, cls};
  return FF_OK;
}

/* cls[e] >= 0: the value class of unified element e, to be covered; -1: an element that no
 * chosen set may contain (it has another value, e.g. the default); -2: an element the
 * attribute does not apply to. disjoint: no element may be covered twice (sections). Elements
 * left over go to generated sets "FF_<what>_<k>", one per class. */
static int cover_build(writer *w, const int *cls, int ncls, int disjoint, const char *what, cover *out, gen_sets *g) {
  int err = FF_OK;
  const ff_model *m = w->m;
  int ne = m->nhex + m->nrod;
  char *covered = NULL;
  int *alive = NULL, *count = NULL;
  FF_CALLOC(w->ctx, covered, ne);
  FF_CALLOC(w->ctx, alive, m->nelset);
  FF_CALLOC(w->ctx, count, ncls);
  /* Greedy set cover: take the qualifying set that covers most new elements (ties: the smaller
   * set, then the earlier one) until none adds any. */
  for (int s = 0; s < m->nelset; s++) alive[s] = 1; /* still a candidate */
  for (;;) {
    int best = -1, bgain = 0, bcls = -1;
    for (int si = 0; si < m->nelset; si++) {
      if (!alive[si]) continue;
      const ff_set *set = &m->elset[si];
      int c = -1, ok = 1, gain = 0;
      for (int k = 0; k < set->n && ok; k++) {
        int e = set->item[k];
        if (cls[e] == -2) continue;
        if (cls[e] == -1 || (c >= 0 && cls[e] != c) || (disjoint && covered[e])) ok = 0;
        c = cls[e];
        if (!covered[e]) gain++;
      }
      if (!ok || c < 0 || gain == 0) {
        alive[si] = 0; /* it cannot become useful later either */
        continue;
      }
      if (gain > bgain || (gain == bgain && set->n < m->elset[best].n)) {
        best = si;
        bgain = gain;
        bcls = c;
      }
    }
    if (best < 0) break;
    alive[best] = 0;
    FF_TRY(cover_push(w, out, best, bcls));
    const ff_set *set = &m->elset[best];
    for (int k = 0; k < set->n; k++)
      if (cls[set->item[k]] >= 0) covered[set->item[k]] = 1;
  }
  for (int e = 0; e < ne; e++)
    if (cls[e] >= 0 && !covered[e]) count[cls[e]]++;
  for (int c = 0; c < ncls; c++) {
    if (!count[c]) continue;
    char name[64];
    int k = 1;
    do snprintf(name, sizeof(name), "FF_%s_%d", what, k++);
    while (name_taken(m, g, name));
    char **nn = realloc(g->name, (size_t)(g->n + 1) * sizeof(char *));
    if (nn) g->name = nn;
    int *nc = realloc(g->count, (size_t)(g->n + 1) * sizeof(int));
    if (nc) g->count = nc;
    int **ni = realloc(g->item, (size_t)(g->n + 1) * sizeof(int *));
    if (ni) g->item = ni;
    FF_CHECK(w->ctx, nn && nc && ni, FF_ERR_MEMORY, "out of memory");
    g->name[g->n] = NULL;
    g->item[g->n] = NULL;
    g->count[g->n] = 0;
    g->n++;
    FF_TRY(ff_strdup(name, &g->name[g->n - 1], w->ctx));
    FF_CALLOC(w->ctx, g->item[g->n - 1], count[c]);
    for (int e = 0; e < ne; e++)
      if (cls[e] == c && !covered[e]) g->item[g->n - 1][g->count[g->n - 1]++] = e;
    FF_TRY(cover_push(w, out, m->nelset + g->n - 1, c));
  }
cleanup:
  free(covered);
  free(alive);
  free(count);
  return err;
}

/* Element id of unified index e. */
static int elem_id(const ff_model *m, int e) { return e < m->nhex ? m->hex_id[e] : m->rod_id[e - m->nhex]; }

static void write_ids(writer *w, const int *item, int n, int elements) {
  for (int k = 0; k < n; k++) {
    int id = elements ? elem_id(w->m, item[k]) : w->m->node_id[item[k]];
    fprintf(w->fp, "%d%s", id, (k % 10 == 9 || k + 1 == n) ? "\n" : ", ");
  }
}

static const char *set_name(const ff_model *m, const gen_sets *g, int s) {
  return s < m->nelset ? m->elset[s].name : g->name[s - m->nelset];
}

/* ---------------------------------------------------------------------------------------------
 * Steps. */
static void write_step(writer *w, int si) {
  const ff_model *m = w->m;
  const ff_step *st = &m->step[si];
  char ring[4][32], defname[32];
  snprintf(defname, sizeof(defname), "Step-%d", si + 1);
  fprintf(w->fp, "*STEP%s, INC=%d", st->nlgeom ? ", NLGEOM" : ", NLGEOM=NO", st->max_inc);
  /* ccx warns about NAME= and goes on; write it only when it carries information. */
  if (st->name && strcmp(st->name, defname) != 0) fprintf(w->fp, ", NAME=%s", st->name);
  fprintf(w->fp, "\n*STATIC%s\n%s, %s, %s, %s\n", st->direct ? ", DIRECT" : "", num(w, st->dt0, ring, 0),
          num(w, st->period, ring, 1), num(w, st->dtmin, ring, 2), num(w, st->dtmax, ring, 3));
  if (st->max_iter != 25) fprintf(w->fp, "*FOOTFE STEP CONTROLS, ITERATIONS=%d\n", st->max_iter);
  if (st->nbc || si > 0) {
    fprintf(w->fp, "*BOUNDARY, OP=NEW\n");
    /* Runs of consecutive dofs of one node with one value become one range line; reading it
     * expands the range in the same alive. */
    for (int i = 0; i < st->nbc;) {
      int j = i + 1;
      while (j < st->nbc && st->bc[j].node == st->bc[i].node && st->bc[j].dof == st->bc[j - 1].dof + 1 &&
             st->bc[j].value == st->bc[i].value && signbit(st->bc[j].value) == signbit(st->bc[i].value))
        j++;
      fprintf(w->fp, "%d, %d, %d, %s\n", m->node_id[st->bc[i].node], st->bc[i].dof + 1, st->bc[j - 1].dof + 1,
              num(w, st->bc[i].value, ring, 0));
      i = j;
    }
  }
  if (st->nload || si > 0) {
    fprintf(w->fp, "*CLOAD, OP=NEW\n");
    for (int i = 0; i < st->nload; i++)
      fprintf(w->fp, "%d, %d, %s\n", m->node_id[st->load[i].node], st->load[i].dof + 1, num(w, st->load[i].value, ring, 0));
  }
  for (int i = 0; i < st->nreq; i++) {
    const ff_output_request *q = &st->req[i];
    if (!q->fields) {
      ff_log(w->ctx, FF_LOG_WARN, "ff_inp_write: step %d: output request %d has no fields; not written", si + 1, i + 1);
      continue;
    }
    /* ccx rejects SF in *EL PRINT, so a request with the rod axial force is a footfe extension
     * as a whole (ccx skips it). */
    const char *kw = !q->elements ? "NODE PRINT" : (q->fields & FF_OUT_AXIAL) ? "FOOTFE EL PRINT" : "EL PRINT";
    fprintf(w->fp, "*%s", kw);
    if (q->set >= 0) fprintf(w->fp, ", %s=%s", q->elements ? "ELSET" : "NSET", q->elements ? m->elset[q->set].name : m->nset[q->set].name);
    fprintf(w->fp, ", FREQUENCY=%d\n", q->frequency);
    static const struct {
      unsigned bit;
      const char *name;
    } var[] = {{FF_OUT_U, "U"}, {FF_OUT_RF, "RF"}, {FF_OUT_S, "S"}, {FF_OUT_E, "E"}, {FF_OUT_AXIAL, "SF"}};
    int first = 1;
    for (size_t k = 0; k < sizeof(var) / sizeof(var[0]); k++)
      if (q->fields & var[k].bit) {
        fprintf(w->fp, "%s%s", first ? "" : ", ", var[k].name);
        first = 0;
      }
    fprintf(w->fp, "\n");
  }
  fprintf(w->fp, "*END STEP\n");
}

/* ---------------------------------------------------------------------------------------------
 * The deck. */
static int validate(writer *w) {
  int err = FF_OK;
  const ff_model *m = w->m;
  for (int s = 0; s < m->nnset; s++) FF_TRY(check_name(w, "node set", m->nset[s].name));
  for (int s = 0; s < m->nelset; s++) FF_TRY(check_name(w, "element set", m->elset[s].name));
  for (int s = 0; s < m->nstep; s++)
    if (m->step[s].name) FF_TRY(check_name(w, "step", m->step[s].name));
  for (int e = 0; e < m->nhex; e++) {
    int k = m->hex_mat[e];
    FF_CHECK(w->ctx, k >= 0 && k < m->nmat && m->mat[k].solid, FF_ERR_INPUT,
             "ff_inp_write: hex element %d has no material with a solid law", m->hex_id[e]);
  }
  for (int e = 0; e < m->nrod; e++) {
    int k = m->rod_mat[e];
    FF_CHECK(w->ctx, k >= 0 && k < m->nmat && m->mat[k].rod, FF_ERR_INPUT,
             "ff_inp_write: rod element %d has no material with a rod law", m->rod_id[e]);
    FF_CHECK(w->ctx, m->rod_area[e] > 0.0, FF_ERR_INPUT, "ff_inp_write: rod element %d has area %g; expected > 0",
             m->rod_id[e], m->rod_area[e]);
  }
cleanup:
  return err;
}

/* Class of each element for the sections: hexes by material, rods by (material, area). */
static int section_classes(writer *w, int *cls, int *ncls, int **cmat, double **carea) {
  int err = FF_OK;
  const ff_model *m = w->m;
  int ne = m->nhex + m->nrod;
  FF_CALLOC(w->ctx, *cmat, ne + m->nmat);
  FF_CALLOC(w->ctx, *carea, ne + m->nmat);
  *ncls = 0;
  /* Hex classes: one per material (index = material). */
  for (int k = 0; k < m->nmat; k++) {
    (*cmat)[k] = k;
    (*carea)[k] = 0.0;
  }
  *ncls = m->nmat;
  for (int e = 0; e < m->nhex; e++) cls[e] = m->hex_mat[e];
  for (int r = 0; r < m->nrod; r++) {
    int c = -1;
    for (int k = m->nmat; k < *ncls && c < 0; k++)
      if ((*cmat)[k] == m->rod_mat[r] && (*carea)[k] == m->rod_area[r]) c = k;
    if (c < 0) {
      c = (*ncls)++;
      (*cmat)[c] = m->rod_mat[r];
      (*carea)[c] = m->rod_area[r];
    }
    cls[m->nhex + r] = c;
  }
cleanup:
  return err;
}

static int write_deck(writer *w) {
  int err = FF_OK;
  const ff_model *m = w->m;
  int ne = m->nhex + m->nrod;
  int *cls = NULL, *cmat = NULL;
  double *carea = NULL, *shares = NULL;
  cover csec = {0}, cform = {0}, cshare = {0};
  gen_sets g = {0};
  char ring[3][32];
  FF_TRY(validate(w));

  /* Covers first: the generated sets must be written before the sections that use them. */
  int ncls = 0;
  FF_CALLOC(w->ctx, cls, ne);
  FF_TRY(section_classes(w, cls, &ncls, &cmat, &carea));
  FF_TRY(cover_build(w, cls, ncls, 1, "SECTION", &csec, &g));
  /* hex_form and rod_share may be NULL in a model built in code (all default), as in assembly. */
  for (int e = 0; e < ne; e++) cls[e] = e < m->nhex ? (m->hex_form && m->hex_form[e] == FF_HEX_FULL ? 0 : -1) : -2;
  FF_TRY(cover_build(w, cls, 1, 0, "FULL", &cform, &g));
  FF_CALLOC(w->ctx, shares, m->nrod);
  int nshare = 0;
  for (int e = 0; e < ne; e++) {
    if (e < m->nhex) {
      cls[e] = -2;
      continue;
    }
    double s = m->rod_share ? m->rod_share[e - m->nhex] : 1.0;
    cls[e] = -1;
    if (s == 1.0) continue;
    for (int k = 0; k < nshare && cls[e] < 0; k++)
      if (shares[k] == s) cls[e] = k;
    if (cls[e] < 0) {
      shares[nshare] = s;
      cls[e] = nshare++;
    }
  }
  FF_TRY(cover_build(w, cls, nshare, 0, "SHARE", &cshare, &g));

  fprintf(w->fp, "** footfe %s deck (docs/deck.md); units mm, N, MPa, s\n", FF_VERSION);
  if (m->source) fprintf(w->fp, "** model from: %s\n", m->source);
  if (m->heading) {
    fprintf(w->fp, "*HEADING\n");
    const char *p = m->heading;
    while (*p) {
      size_t n = strcspn(p, "\n");
      if (n) fprintf(w->fp, "%.*s\n", (int)n, p);
      p += n;
      if (*p) p++;
    }
  }
  if (m->nnode) fprintf(w->fp, "*NODE\n");
  for (int i = 0; i < m->nnode; i++)
    fprintf(w->fp, "%d, %s, %s, %s\n", m->node_id[i], num(w, m->x[3 * i], ring, 0), num(w, m->x[3 * i + 1], ring, 1),
            num(w, m->x[3 * i + 2], ring, 2));
  if (m->nhex) fprintf(w->fp, "*ELEMENT, TYPE=C3D8\n");
  for (int e = 0; e < m->nhex; e++) {
    const int *c = &m->hex[8 * e];
    fprintf(w->fp, "%d, %d, %d, %d, %d, %d, %d, %d, %d\n", m->hex_id[e], m->node_id[c[0]], m->node_id[c[1]],
            m->node_id[c[2]], m->node_id[c[3]], m->node_id[c[4]], m->node_id[c[5]], m->node_id[c[6]], m->node_id[c[7]]);
  }
  if (m->nrod) fprintf(w->fp, "*ELEMENT, TYPE=T3D2\n");
  for (int r = 0; r < m->nrod; r++)
    fprintf(w->fp, "%d, %d, %d\n", m->rod_id[r], m->node_id[m->rod[2 * r]], m->node_id[m->rod[2 * r + 1]]);
  for (int s = 0; s < m->nnset; s++) {
    fprintf(w->fp, "*NSET, NSET=%s\n", m->nset[s].name);
    write_ids(w, m->nset[s].item, m->nset[s].n, 0);
  }
  for (int s = 0; s < m->nelset; s++) {
    fprintf(w->fp, "*ELSET, ELSET=%s\n", m->elset[s].name);
    write_ids(w, m->elset[s].item, m->elset[s].n, 1);
  }
  for (int s = 0; s < g.n; s++) {
    fprintf(w->fp, "** written for the sections, formulations and shares below\n*ELSET, ELSET=%s\n", g.name[s]);
    write_ids(w, g.item[s], g.count[s], 1);
  }
  for (int k = 0; k < m->nmat; k++) FF_TRY(write_material(w, &m->mat[k]));
  for (int i = 0; i < csec.n; i++) {
    int c = csec.item[i].cls;
    fprintf(w->fp, "*SOLID SECTION, ELSET=%s, MATERIAL=%s\n", set_name(m, &g, csec.item[i].set), m->mat[cmat[c]].name);
    if (c >= m->nmat) fprintf(w->fp, "%s\n", num(w, carea[c], ring, 0));
  }
  for (int i = 0; i < cform.n; i++)
    fprintf(w->fp, "*FOOTFE SECTION CONTROLS, ELSET=%s, FORMULATION=FULL\n", set_name(m, &g, cform.item[i].set));
  for (int i = 0; i < cshare.n; i++)
    fprintf(w->fp, "*FOOTFE ROD SHARE, ELSET=%s\n%s\n", set_name(m, &g, cshare.item[i].set),
            num(w, shares[cshare.item[i].cls], ring, 0));
  for (int s = 0; s < m->nstep; s++) write_step(w, s);
  if (w->rounded)
    ff_log(w->ctx, FF_LOG_WARN,
           "ff_inp_write: %ld number(s) needed more than CalculiX's %d characters and were rounded (relative change < 1e-14)",
           w->rounded, FF_INP_FIELD_WIDTH);
cleanup:
  free(cls);
  free(cmat);
  free(carea);
  free(shares);
  free(csec.item);
  free(cform.item);
  free(cshare.item);
  gen_sets_free(&g);
  return err;
}

int ff_inp_write(const char *path, const ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile f;
  int open = 0;
  FF_TRY(ff_outfile_open(&f, path, ctx));
  open = 1;
  writer w = {f.fp, ctx, m, 0};
  FF_TRY(write_deck(&w));
  open = 0;
  FF_TRY(ff_outfile_commit(&f, ctx));
cleanup:
  if (open) ff_outfile_abort(&f);
  return err;
}
