/* Table 4 of seed 001 (Gefen et al. 2000): sites of elevated von Mises stress per stance
 * subphase, read from the product's copy (cases/reference/elevated_stress_sites.csv) and matched
 * against footfe's sites (docs/sites.md, "Table 4"): a row matches when one of its bones carries
 * an elevated site on one of its aspects; the ratio compares magnitudes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/foot.h"
#include "footfe/sites.h"
#include "post/sites_private.h"

void ff_table4_init(ff_table4 *t) { memset(t, 0, sizeof(*t)); }

void ff_table4_free(ff_table4 *t) {
  if (!t) return;
  for (int i = 0; i < t->n; i++) {
    free(t->row[i].subphase);
    free(t->row[i].bone);
    free(t->row[i].aspect);
  }
  free(t->row);
  free(t->path);
  ff_table4_init(t);
}

unsigned ff_table4_aspects(const char *code) {
  unsigned bits = 0;
  if (!code) return 0;
  for (const char *p = code;;) {
    size_t n = strcspn(p, "-");
    int a = -1;
    for (int k = 0; k < FF_NBONE_ASPECT; k++)
      if (n == strlen(ff_post_aspect_code[k]) && !strncmp(p, ff_post_aspect_code[k], n)) a = k;
    if (a < 0) return 0; /* unknown or empty code */
    bits |= 1u << a;
    if (!p[n]) break;
    p += n + 1;
  }
  return bits;
}

int ff_table4_bones(const char *entry, int nname, char *const *names, int *out, int nout) {
  int n = 0;
  char want[64][48];
  int nw = 0, lo, hi;
  if (!strcmp(entry, "cuneiforms")) {
    snprintf(want[nw++], 48, "cuneiform_medial");
    snprintf(want[nw++], 48, "cuneiform_intermediate");
    snprintf(want[nw++], 48, "cuneiform_lateral");
  } else if (sscanf(entry, "metatarsals_%d_%d", &lo, &hi) == 2 && lo >= 1 && hi >= lo && hi - lo < 8) {
    for (int i = lo; i <= hi; i++) snprintf(want[nw++], 48, "metatarsal_%d", i);
  } else if (!strcmp(entry, "metatarsals")) {
    for (int i = 1; i <= 5; i++) snprintf(want[nw++], 48, "metatarsal_%d", i);
  } else {
    snprintf(want[nw++], 48, "%.47s", entry);
  }
  for (int w = 0; w < nw; w++)
    for (int b = 0; b < nname; b++)
      if (!strcmp(names[b], want[w]) && n < nout) out[n++] = b;
  return n;
}

/* ---- reading ----------------------------------------------------------------------------- */

static int split(char *line, char **f, int nf) {
  int n = 0;
  for (char *p = line; n < nf;) {
    f[n++] = p;
    char *c = strchr(p, ',');
    if (!c) break;
    *c = '\0';
    p = c + 1;
  }
  return n;
}

int ff_table4_read(const char *path, ff_table4 *t, ff_ctx *ctx) {
  int err = FF_OK;
  char *text = NULL;
  ff_table4_init(t);
  FF_TRY(ff_strdup(path, &t->path, ctx));
  FF_TRY(ff_post_slurp(path, &text, NULL, ctx));
  int line = 0, header = 0;
  for (char *p = text; *p;) {
    char *nl = strchr(p, '\n');
    if (nl) *nl = '\0';
    line++;
    size_t len = strlen(p);
    if (len && p[len - 1] == '\r') p[--len] = '\0';
    char *cur = p;
    p = nl ? nl + 1 : p + len;
    if (!len || cur[0] == '#') continue;
    char *f[5];
    int nf = split(cur, f, 5);
    if (!header) {
      FF_CHECK(ctx, nf == 4 && !strcmp(f[0], "subphase") && !strcmp(f[1], "bone") && !strcmp(f[2], "aspect") &&
                        !strcmp(f[3], "max_von_mises_mpa"),
               FF_ERR_INPUT, "%s:%d: expected the header subphase,bone,aspect,max_von_mises_mpa", path, line);
      header = 1;
      continue;
    }
    FF_CHECK(ctx, nf == 4, FF_ERR_INPUT, "%s:%d: expected 4 fields (subphase,bone,aspect,max_von_mises_mpa), got %d",
             path, line, nf);
    char *end;
    double v = strtod(f[3], &end);
    FF_CHECK(ctx, end != f[3] && *end == '\0' && isfinite(v) && v > 0, FF_ERR_INPUT,
             "%s:%d: max_von_mises_mpa '%s' is not a positive number", path, line, f[3]);
    FF_CHECK(ctx, ff_subphase_known(f[0]), FF_ERR_INPUT, "%s:%d: unknown subphase '%s'", path, line, f[0]);
    FF_CHECK(ctx, ff_table4_aspects(f[2]) != 0, FF_ERR_INPUT,
             "%s:%d: aspect '%s' (expected Pl, D, L, M, A, Ps or two of them joined by '-')", path, line, f[2]);
    ff_table4_row *rows = realloc(t->row, sizeof(*rows) * (size_t)(t->n + 1));
    FF_CHECK(ctx, rows != NULL, FF_ERR_MEMORY, "out of memory (Table 4)");
    t->row = rows;
    ff_table4_row *r = &t->row[t->n++];
    memset(r, 0, sizeof(*r));
    r->max_vm = v, r->line = line;
    FF_TRY(ff_strdup(f[0], &r->subphase, ctx));
    FF_TRY(ff_strdup(f[1], &r->bone, ctx));
    FF_TRY(ff_strdup(f[2], &r->aspect, ctx));
  }
  FF_CHECK(ctx, header, FF_ERR_INPUT, "%s: no header line (subphase,bone,aspect,max_von_mises_mpa)", path);
cleanup:
  free(text);
  if (err) ff_table4_free(t);
  return err;
}

/* ---- matching ---------------------------------------------------------------------------- */

int ff_table4_compare(const ff_table4 *t, const char *subphase, const ff_result_dir *r, const ff_sites *s,
                      ff_table4_match **out, int *nm, int *nmatched, ff_ctx *ctx) {
  int err = FF_OK;
  ff_table4_match *m = NULL;
  *out = NULL, *nm = 0, *nmatched = 0;
  if (!subphase) return FF_OK;
  int n = 0;
  for (int i = 0; i < t->n; i++) n += !strcmp(t->row[i].subphase, subphase);
  if (!n) return FF_OK;
  FF_CALLOC(ctx, m, n);
  int k = 0;
  for (int i = 0; i < t->n; i++) {
    const ff_table4_row *row = &t->row[i];
    if (strcmp(row->subphase, subphase)) continue;
    ff_table4_match *M = &m[k++];
    int bones[16];
    M->row = i;
    M->nbones = ff_table4_bones(row->bone, r->labels.nbone, r->labels.bone, bones, 16);
    M->site = -1;
    M->ratio = M->ratio_max = NAN;
    unsigned asp = ff_table4_aspects(row->aspect);
    int best_any = -1, best_el = -1;
    for (int q = 0; q < s->nsite; q++) {
      const ff_site *S = &s->site[q];
      int in = 0;
      for (int j = 0; j < M->nbones; j++) in |= S->bone == bones[j];
      if (!in || !(asp & (1u << S->aspect))) continue;
      /* sites are ranked: the first hit is the highest */
      if (best_any < 0) best_any = q;
      if (S->elevated && best_el < 0) best_el = q;
    }
    M->matched = best_el >= 0;
    M->site = best_el >= 0 ? best_el : best_any;
    if (M->site >= 0) {
      M->ratio = s->site[M->site].robust_vm / row->max_vm;
      M->ratio_max = s->site[M->site].max_vm / row->max_vm;
    }
    *nmatched += M->matched;
  }
  *out = m, *nm = n;
  m = NULL;
cleanup:
  free(m);
  return err;
}
