/* Reader of Abaqus/CalculiX decks (the subset documented in docs/deck.md) into ff_model.
 *
 * The deck is read line by line: a keyword line ("*NAME, PARAM=VALUE, FLAG") opens a card and
 * the data lines below it belong to that card. Each card has one handler; a handler takes the
 * data lines it understands and everything it does not understand is an FF_ERR_INPUT error that
 * names "<file>:<line>: " and what was expected (never a silent skip). Every keyword parameter
 * must be consumed by the handler, so a misspelt or unsupported parameter is an error too.
 *
 * Element indices: hexes and rods are read into separate blocks, so the final unified element
 * index (hex e -> e, rod r -> nhex + r, footfe/model.h) is known only at the end; element sets
 * hold the code 2*e (hex) or 2*r + 1 (rod) while reading and are converted when the deck ends.
 *
 * Steps: the boundary conditions of a step are those of the previous step (the model-level
 * ones for the first) plus the step's own, a later entry for the same (node, dof) replacing the
 * earlier value (Abaqus OP=MOD); OP=NEW removes all of them, the model-level ones included, as
 * CalculiX does. Loads likewise. */
#include "footfe/io.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * An int -> int hash map (open addressing, linear probing) for user ids and (node, dof) keys. */
typedef struct idmap {
  int cap; /* power of two, 0 when empty */
  int n;
  int *key;
  int *val;
} idmap;

static void idmap_free(idmap *h) {
  free(h->key);
  free(h->val);
  memset(h, 0, sizeof(*h));
}

static unsigned idmap_hash(int k) {
  unsigned x = (unsigned)k;
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

/* Value for key k, or -1. Keys are >= 0 (the slot marker is -1). */
static int idmap_get(const idmap *h, int k) {
  if (h->cap == 0) return -1;
  unsigned mask = (unsigned)h->cap - 1u;
  for (unsigned i = idmap_hash(k) & mask;; i = (i + 1u) & mask) {
    if (h->key[i] == k) return h->val[i];
    if (h->key[i] < 0) return -1;
  }
}

static int idmap_put(idmap *h, int k, int v, ff_ctx *ctx) {
  int err = FF_OK;
  int *nkey = NULL, *nval = NULL;
  if (2 * (h->n + 1) > h->cap) {
    int ncap = h->cap ? 2 * h->cap : 64;
    FF_CHECK(ctx, ncap > 0, FF_ERR_MEMORY, "id table too large");
    nkey = malloc((size_t)ncap * sizeof(int));
    nval = malloc((size_t)ncap * sizeof(int));
    FF_CHECK(ctx, nkey && nval, FF_ERR_MEMORY, "out of memory (id table of %d)", ncap);
    for (int i = 0; i < ncap; i++) nkey[i] = -1;
    unsigned mask = (unsigned)ncap - 1u;
    for (int i = 0; i < h->cap; i++) {
      if (h->key[i] < 0) continue;
      unsigned j = idmap_hash(h->key[i]) & mask;
      while (nkey[j] >= 0) j = (j + 1u) & mask;
      nkey[j] = h->key[i];
      nval[j] = h->val[i];
    }
    free(h->key);
    free(h->val);
    h->key = nkey;
    h->val = nval;
    h->cap = ncap;
    nkey = nval = NULL;
  }
  unsigned mask = (unsigned)h->cap - 1u;
  unsigned i = idmap_hash(k) & mask;
  while (h->key[i] >= 0 && h->key[i] != k) i = (i + 1u) & mask;
  if (h->key[i] < 0) h->n++;
  h->key[i] = k;
  h->val[i] = v;
cleanup:
  free(nkey);
  free(nval);
  return err;
}

static void idmap_clear(idmap *h) {
  for (int i = 0; i < h->cap; i++) h->key[i] = -1;
  h->n = 0;
}

/* Grow *p (elements of size sz, capacity *cap) to hold at least n. */
static int grow(void *p, int *cap, int n, size_t sz, ff_ctx *ctx) {
  if (n <= *cap) return FF_OK;
  int ncap = *cap ? *cap : 16;
  while (ncap < n) {
    if (ncap > INT_MAX / 2) return ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "array too large");
    ncap *= 2;
  }
  void *q = realloc(*(void **)p, (size_t)ncap * sz);
  if (!q) return ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (%zu bytes)", (size_t)ncap * sz);
  memset((char *)q + (size_t)*cap * sz, 0, (size_t)(ncap - *cap) * sz);
  *(void **)p = q;
  *cap = ncap;
  return FF_OK;
}

/* Grow *p, an array kept beside another whose capacity went from old to n elements, to n. */
static int grow_beside(void *p, int old, int n, size_t sz, ff_ctx *ctx) { return grow(p, &old, n, sz, ctx); }

/* ---------------------------------------------------------------------------------------------
 * A list of (node, dof) values with replacement of repeated keys. */
typedef struct dof_list {
  int n, cap;
  ff_dof_value *v;
  idmap at; /* 3*node + dof -> index in v */
} dof_list;

static void dof_list_free(dof_list *l) {
  free(l->v);
  idmap_free(&l->at);
  memset(l, 0, sizeof(*l));
}

static int dof_list_set(dof_list *l, int node, int dof, double value, ff_ctx *ctx) {
  int err = FF_OK;
  int k = 3 * node + dof;
  int i = idmap_get(&l->at, k);
  if (i >= 0) {
    l->v[i].value = value;
    return FF_OK;
  }
  FF_TRY(grow(&l->v, &l->cap, l->n + 1, sizeof(*l->v), ctx));
  l->v[l->n] = (ff_dof_value){node, dof, value};
  FF_TRY(idmap_put(&l->at, k, l->n, ctx));
  l->n++;
cleanup:
  return err;
}

static void dof_list_clear(dof_list *l) {
  l->n = 0;
  idmap_clear(&l->at);
}

static int dof_list_copy(dof_list *dst, const dof_list *src, ff_ctx *ctx) {
  int err = FF_OK;
  dof_list_clear(dst);
  for (int i = 0; i < src->n; i++) FF_TRY(dof_list_set(dst, src->v[i].node, src->v[i].dof, src->v[i].value, ctx));
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * Lines, keyword cards and data records. */
enum { KW_MAXPARAM = 16 };

typedef struct kw_param {
  char *key;   /* upper case, inner blanks collapsed */
  char *value; /* trimmed, NULL for a flag */
  int used;
} kw_param;

typedef struct keyword {
  char *name; /* upper case without '*', inner blanks collapsed: "SOLID SECTION" */
  int line;
  int np;
  kw_param p[KW_MAXPARAM];
} keyword;

typedef struct field {
  char *s;  /* trimmed text */
  int line; /* line it came from */
} field;

/* Per-material reading state beside ff_material. */
typedef struct mat_info {
  int line;       /* *MATERIAL line */
  int solid_line; /* line of the card that gave the solid law, 0 if none */
  int rod_line;   /* line of the card that gave the rod law, 0 if none */
  int rod_implicit; /* 1: the rod law came from *ELASTIC and an explicit *FOOTFE ROD LAW may replace it */
} mat_info;

typedef struct reader {
  const char *path;
  ff_ctx *ctx;
  ff_model *m;
  char *buf;
  char *cur;     /* next unread character of buf */
  int lineno;    /* number of the last line read */
  char *pending; /* a significant line read ahead, or NULL */
  int pending_line;
  int eof;
  char *kwbuf;   /* copy of the current keyword line(s) that kw points into */
  size_t kwcap;
  keyword kw;
  field *fld;    /* fields of the current data record */
  int nfld, capfld;
  /* capacities of the model's growing arrays */
  int cap_node, cap_hex, cap_rod, cap_mat, cap_nset, cap_elset, cap_step;
  int *cap_nset_item, *cap_elset_item;
  int *hex_line, *rod_line; /* line of each element's definition */
  mat_info *mi;
  idmap node_at; /* node id -> index */
  idmap elem_at; /* element id -> 2*hex or 2*rod + 1 */
  int cur_mat;   /* material that *ELASTIC etc. apply to, -1 if none */
  int heading_line;
  int in_step;   /* 1 between *STEP and *END STEP */
  int step_line;
  int nsteps_seen;
  int have_static;
  int model_bc_line; /* line of the first model-level *BOUNDARY, 0 if none */
  dof_list model_bc, cur_bc, cur_load;
  int cap_req;
} reader;

/* Record "<file>:<line>: message" as FF_ERR_INPUT. */
static int rd_error(reader *r, int line, int src_line, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int rd_error(reader *r, int line, int src_line, const char *fmt, ...) {
  char msg[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  return ff_error(r->ctx, FF_ERR_INPUT, __FILE__, src_line, "%s:%d: %s", r->path, line, msg);
}
#define RD_FAIL(r, line, ...)                                 \
  do {                                                        \
    err = rd_error((r), (line), __LINE__, __VA_ARGS__);       \
    goto cleanup;                                             \
  } while (0)

static char *trim(char *s) {
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r')) s[--n] = '\0';
  return s;
}

/* Upper-case s in place and collapse runs of blanks into one space. */
static void normalize(char *s) {
  char *w = s;
  int blank = 0;
  for (char *p = s; *p; p++) {
    if (*p == ' ' || *p == '\t') {
      blank = 1;
      continue;
    }
    if (blank && w != s) *w++ = ' ';
    blank = 0;
    *w++ = (char)toupper((unsigned char)*p);
  }
  *w = '\0';
}

/* Next significant line (not blank, not a ** comment), or NULL at the end. The line is
 * trimmed and NUL-terminated in place. */
static char *raw_next(reader *r, int *line) {
  while (*r->cur) {
    char *s = r->cur;
    char *e = strchr(s, '\n');
    if (e) {
      *e = '\0';
      r->cur = e + 1;
    } else {
      r->cur = s + strlen(s);
    }
    r->lineno++;
    s = trim(s);
    if (s[0] == '\0') continue;
    if (s[0] == '*' && s[1] == '*') continue;
    *line = r->lineno;
    return s;
  }
  return NULL;
}

static char *peek_line(reader *r, int *line) {
  if (!r->pending && !r->eof) {
    r->pending = raw_next(r, &r->pending_line);
    if (!r->pending) r->eof = 1;
  }
  *line = r->pending_line;
  return r->pending;
}

static void take_line(reader *r) { r->pending = NULL; }

static int is_keyword_line(const char *s) { return s[0] == '*' && s[1] != '*'; }

/* Parse the keyword line(s) at the read position into r->kw. A keyword line that ends with a
 * comma continues on the next line. */
static int read_keyword(reader *r) {
  int err = FF_OK;
  int line;
  char *s = peek_line(r, &line);
  size_t len = strlen(s);
  size_t used = 0;
  int first = line;
  for (;;) {
    if (used + len + 2 > r->kwcap) {
      size_t ncap = 2 * (used + len + 2);
      char *q = realloc(r->kwbuf, ncap);
      FF_CHECK(r->ctx, q, FF_ERR_MEMORY, "out of memory");
      r->kwbuf = q;
      r->kwcap = ncap;
    }
    memcpy(r->kwbuf + used, s, len + 1);
    used += len;
    take_line(r);
    if (r->kwbuf[used - 1] != ',') break;
    s = peek_line(r, &line);
    if (!s || is_keyword_line(s)) break;
    len = strlen(s);
  }
  memset(&r->kw, 0, sizeof(r->kw));
  r->kw.line = first;
  char *p = r->kwbuf + 1;
  char *comma = strchr(p, ',');
  if (comma) *comma = '\0';
  r->kw.name = trim(p);
  normalize(r->kw.name);
  if (r->kw.name[0] == '\0') RD_FAIL(r, first, "expected a keyword name after '*'");
  while (comma) {
    p = comma + 1;
    comma = strchr(p, ',');
    if (comma) *comma = '\0';
    char *item = trim(p);
    if (item[0] == '\0') continue; /* trailing comma */
    if (r->kw.np >= KW_MAXPARAM) RD_FAIL(r, first, "too many parameters on *%s", r->kw.name);
    kw_param *kp = &r->kw.p[r->kw.np++];
    char *eq = strchr(item, '=');
    if (eq) {
      *eq = '\0';
      kp->value = trim(eq + 1);
      if (kp->value[0] == '\0') RD_FAIL(r, first, "*%s: expected a value after '%s='", r->kw.name, trim(item));
    }
    kp->key = trim(item);
    normalize(kp->key);
    if (kp->key[0] == '\0') RD_FAIL(r, first, "*%s: expected a parameter name before '='", r->kw.name);
    for (int i = 0; i < r->kw.np - 1; i++)
      if (strcmp(r->kw.p[i].key, kp->key) == 0) RD_FAIL(r, first, "*%s: parameter %s given twice", r->kw.name, kp->key);
  }
cleanup:
  return err;
}

/* The value of parameter key (NULL if absent) and whether it is there at all. */
static kw_param *kw_find(reader *r, const char *key) {
  for (int i = 0; i < r->kw.np; i++)
    if (strcmp(r->kw.p[i].key, key) == 0) {
      r->kw.p[i].used = 1;
      return &r->kw.p[i];
    }
  return NULL;
}

/* A parameter that must carry a value; NULL (and no error) if absent. FF_ERR_INPUT if it is a flag. */
static int kw_value(reader *r, const char *key, int required, const char **value) {
  int err = FF_OK;
  *value = NULL;
  kw_param *p = kw_find(r, key);
  if (!p) {
    if (required) RD_FAIL(r, r->kw.line, "*%s: expected parameter %s=", r->kw.name, key);
    return FF_OK;
  }
  if (!p->value) RD_FAIL(r, r->kw.line, "*%s: expected a value for parameter %s (%s=...)", r->kw.name, key, key);
  *value = p->value;
cleanup:
  return err;
}

/* A flag parameter: absent -> 0, present without value -> 1. */
static int kw_flag(reader *r, const char *key, int *on) {
  int err = FF_OK;
  kw_param *p = kw_find(r, key);
  *on = p != NULL;
  if (p && p->value) RD_FAIL(r, r->kw.line, "*%s: parameter %s takes no value", r->kw.name, key);
cleanup:
  return err;
}

static int kw_check_used(reader *r) {
  int err = FF_OK;
  for (int i = 0; i < r->kw.np; i++)
    if (!r->kw.p[i].used) RD_FAIL(r, r->kw.line, "*%s: unknown or unsupported parameter %s", r->kw.name, r->kw.p[i].key);
cleanup:
  return err;
}

/* Read the next data record into r->fld: 1 if there is one, 0 if the next line is a keyword or
 * the end. With cont, a line ending with a comma continues on the next data line. Empty fields
 * (",,") are kept as "", a trailing comma adds no field. */
static int read_record(reader *r, int cont, int *got) {
  int err = FF_OK;
  int line;
  *got = 0;
  r->nfld = 0;
  char *s = peek_line(r, &line);
  if (!s || is_keyword_line(s)) return FF_OK;
  for (;;) {
    take_line(r);
    size_t len = strlen(s);
    int ends_comma = len > 0 && s[len - 1] == ',';
    if (ends_comma) s[len - 1] = '\0';
    char *p = s;
    for (;;) {
      char *comma = strchr(p, ',');
      if (comma) *comma = '\0';
      FF_TRY(grow(&r->fld, &r->capfld, r->nfld + 1, sizeof(*r->fld), r->ctx));
      r->fld[r->nfld++] = (field){trim(p), line};
      if (!comma) break;
      p = comma + 1;
    }
    if (!(cont && ends_comma)) break;
    s = peek_line(r, &line);
    if (!s || is_keyword_line(s)) break;
  }
  *got = 1;
cleanup:
  return err;
}

/* Fields: numbers and integers that must fill the whole field. */
static int fld_double(reader *r, int i, const char *what, double *v) {
  int err = FF_OK;
  const field *f = &r->fld[i];
  char *end;
  errno = 0;
  *v = strtod(f->s, &end);
  if (f->s[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(*v))
    RD_FAIL(r, f->line, "*%s: expected a number for %s (field %d), got '%s'", r->kw.name, what, i + 1, f->s);
cleanup:
  return err;
}

static int parse_int(const char *s, int *v) {
  char *end;
  errno = 0;
  long x = strtol(s, &end, 10);
  if (s[0] == '\0' || *end != '\0' || errno == ERANGE || x < INT_MIN || x > INT_MAX) return 0;
  *v = (int)x;
  return 1;
}

static int fld_int(reader *r, int i, const char *what, int *v) {
  int err = FF_OK;
  const field *f = &r->fld[i];
  if (!parse_int(f->s, v)) RD_FAIL(r, f->line, "*%s: expected an integer for %s (field %d), got '%s'", r->kw.name, what, i + 1, f->s);
cleanup:
  return err;
}

static int fld_id(reader *r, int i, const char *what, int *v) {
  int err = FF_OK;
  FF_TRY(fld_int(r, i, what, v));
  if (*v <= 0) RD_FAIL(r, r->fld[i].line, "*%s: expected a positive id for %s (field %d), got %d", r->kw.name, what, i + 1, *v);
cleanup:
  return err;
}

static int kw_int(reader *r, const char *key, int *v, int minv) {
  int err = FF_OK;
  const char *s;
  FF_TRY(kw_value(r, key, 0, &s));
  if (!s) return FF_OK;
  if (!parse_int(s, v) || *v < minv) RD_FAIL(r, r->kw.line, "*%s: expected an integer >= %d for %s=, got '%s'", r->kw.name, minv, key, s);
cleanup:
  return err;
}

/* A card that takes no data lines. */
static int no_data(reader *r) {
  int err = FF_OK;
  int line;
  char *s = peek_line(r, &line);
  if (s && !is_keyword_line(s)) RD_FAIL(r, line, "*%s takes no data lines; expected a keyword line, got '%s'", r->kw.name, s);
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * Sets. */

/* Index of set name, creating it if absent. */
static int set_get(reader *r, int elements, const char *name, int *index) {
  int err = FF_OK;
  ff_model *m = r->m;
  int i = elements ? ff_model_find_elset(m, name) : ff_model_find_nset(m, name);
  if (i < 0) {
    ff_set **sets = elements ? &m->elset : &m->nset;
    int *n = elements ? &m->nelset : &m->nnset;
    int *cap = elements ? &r->cap_elset : &r->cap_nset;
    int **icap = elements ? &r->cap_elset_item : &r->cap_nset_item;
    int oldcap = *cap;
    FF_TRY(grow(sets, cap, *n + 1, sizeof(ff_set), r->ctx));
    if (*cap != oldcap) FF_TRY(grow_beside(icap, oldcap, *cap, sizeof(int), r->ctx));
    i = *n;
    FF_TRY(ff_strdup(name, &(*sets)[i].name, r->ctx));
    (*icap)[i] = 0;
    (*n)++;
  }
  *index = i;
cleanup:
  return err;
}

static int set_add(reader *r, int elements, int s, int item) {
  int err = FF_OK;
  ff_set *set = elements ? &r->m->elset[s] : &r->m->nset[s];
  int *cap = elements ? &r->cap_elset_item[s] : &r->cap_nset_item[s];
  FF_TRY(grow(&set->item, cap, set->n + 1, sizeof(int), r->ctx));
  set->item[set->n++] = item;
cleanup:
  return err;
}

/* Node index of id (field i), FF_ERR_INPUT if not defined. */
static int fld_node(reader *r, int i, const char *what, int *node) {
  int err = FF_OK;
  int id;
  FF_TRY(fld_id(r, i, what, &id));
  *node = idmap_get(&r->node_at, id);
  if (*node < 0) RD_FAIL(r, r->fld[i].line, "*%s: node %d is not defined (nodes must be defined before they are used)", r->kw.name, id);
cleanup:
  return err;
}

/* A node reference that is either a node id or the name of a node set: fills nodes and n with
 * the node indices (pointing into the set, or at one). */
static int fld_nodes(reader *r, int i, int *one, const int **nodes, int *n) {
  int err = FF_OK;
  int id;
  if (parse_int(r->fld[i].s, &id)) {
    FF_TRY(fld_node(r, i, "the node", one));
    *nodes = one;
    *n = 1;
  } else {
    if (r->fld[i].s[0] == '\0') RD_FAIL(r, r->fld[i].line, "*%s: expected a node id or node set name in field %d", r->kw.name, i + 1);
    int s = ff_model_find_nset(r->m, r->fld[i].s);
    if (s < 0) RD_FAIL(r, r->fld[i].line, "*%s: node set '%s' is not defined", r->kw.name, r->fld[i].s);
    *nodes = r->m->nset[s].item;
    *n = r->m->nset[s].n;
  }
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * Model data cards. */

static int require_model_data(reader *r) {
  int err = FF_OK;
  if (r->in_step || r->nsteps_seen) RD_FAIL(r, r->kw.line, "*%s is model data; expected it before the first *STEP", r->kw.name);
cleanup:
  return err;
}

static int require_step(reader *r) {
  int err = FF_OK;
  if (!r->in_step) RD_FAIL(r, r->kw.line, "*%s is step data; expected it between *STEP and *END STEP", r->kw.name);
cleanup:
  return err;
}

static int card_heading(reader *r) {
  int err = FF_OK;
  int line;
  FF_TRY(require_model_data(r));
  if (r->heading_line) RD_FAIL(r, r->kw.line, "*HEADING given twice (first at line %d)", r->heading_line);
  r->heading_line = r->kw.line;
  /* Heading text is free text: keep the lines verbatim, commas included. */
  size_t len = 0;
  char *s;
  while ((s = peek_line(r, &line)) && !is_keyword_line(s)) {
    size_t k = strlen(s);
    char *q = realloc(r->m->heading, len + k + 2);
    FF_CHECK(r->ctx, q, FF_ERR_MEMORY, "out of memory");
    r->m->heading = q;
    if (len) q[len++] = '\n';
    memcpy(q + len, s, k + 1);
    len += k;
    take_line(r);
  }
  if (!r->m->heading) FF_TRY(ff_strdup("", &r->m->heading, r->ctx));
cleanup:
  return err;
}

static int card_node(reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *nset;
  int s = -1, got;
  FF_TRY(require_model_data(r));
  FF_TRY(kw_value(r, "NSET", 0, &nset));
  if (nset) FF_TRY(set_get(r, 0, nset, &s));
  for (;;) {
    FF_TRY(read_record(r, 0, &got));
    if (!got) break;
    if (r->nfld < 2 || r->nfld > 4)
      RD_FAIL(r, r->fld[0].line, "*NODE: expected 'id, x, y, z', got %d fields", r->nfld);
    int id;
    double x[3] = {0, 0, 0};
    FF_TRY(fld_id(r, 0, "the node id", &id));
    for (int k = 1; k < r->nfld; k++) {
      if (r->fld[k].s[0] == '\0') continue; /* an empty coordinate is 0 */
      FF_TRY(fld_double(r, k, k == 1 ? "x" : k == 2 ? "y" : "z", &x[k - 1]));
    }
    if (idmap_get(&r->node_at, id) >= 0) RD_FAIL(r, r->fld[0].line, "*NODE: node id %d defined twice", id);
    int c1 = r->cap_node;
    FF_TRY(grow(&m->node_id, &r->cap_node, m->nnode + 1, sizeof(int), r->ctx));
    if (r->cap_node != c1) {
      double *q = realloc(m->x, 3 * (size_t)r->cap_node * sizeof(double));
      FF_CHECK(r->ctx, q, FF_ERR_MEMORY, "out of memory (%d nodes)", r->cap_node);
      m->x = q;
    }
    memcpy(&m->x[3 * m->nnode], x, sizeof(x));
    m->node_id[m->nnode] = id;
    FF_TRY(idmap_put(&r->node_at, id, m->nnode, r->ctx));
    if (s >= 0) FF_TRY(set_add(r, 0, s, m->nnode));
    m->nnode++;
  }
cleanup:
  return err;
}

static int card_element(reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *type, *elset;
  int s = -1, got;
  FF_TRY(require_model_data(r));
  FF_TRY(kw_value(r, "TYPE", 1, &type));
  FF_TRY(kw_value(r, "ELSET", 0, &elset));
  int rod;
  if (ff_strcasecmp(type, "C3D8") == 0)
    rod = 0;
  else if (ff_strcasecmp(type, "T3D2") == 0)
    rod = 1;
  else
    RD_FAIL(r, r->kw.line, "*ELEMENT: unsupported element type '%s'; expected TYPE=C3D8 or TYPE=T3D2", type);
  if (elset) FF_TRY(set_get(r, 1, elset, &s));
  int nn = rod ? 2 : 8;
  for (;;) {
    FF_TRY(read_record(r, 1, &got));
    if (!got) break;
    if (r->nfld != nn + 1)
      RD_FAIL(r, r->fld[0].line, "*ELEMENT: expected an element id and %d node ids for %s, got %d fields", nn,
              rod ? "T3D2" : "C3D8", r->nfld);
    int id, conn[8];
    FF_TRY(fld_id(r, 0, "the element id", &id));
    for (int k = 0; k < nn; k++) FF_TRY(fld_node(r, k + 1, "a node id", &conn[k]));
    if (idmap_get(&r->elem_at, id) >= 0) RD_FAIL(r, r->fld[0].line, "*ELEMENT: element id %d defined twice", id);
    if (!rod) {
      int c = r->cap_hex, e = m->nhex;
      FF_TRY(grow(&m->hex_id, &r->cap_hex, e + 1, sizeof(int), r->ctx));
      if (r->cap_hex != c) {
        FF_TRY(grow_beside(&m->hex, 8 * c, 8 * r->cap_hex, sizeof(int), r->ctx)); /* capacity in ints */
        FF_TRY(grow_beside(&m->hex_mat, c, r->cap_hex, sizeof(int), r->ctx));
        FF_TRY(grow_beside(&m->hex_form, c, r->cap_hex, sizeof(int), r->ctx));
        FF_TRY(grow_beside(&r->hex_line, c, r->cap_hex, sizeof(int), r->ctx));
      }
      memcpy(&m->hex[8 * e], conn, 8 * sizeof(int));
      m->hex_id[e] = id;
      m->hex_mat[e] = -1;
      m->hex_form[e] = FF_HEX_DEFAULT;
      r->hex_line[e] = r->fld[0].line;
      FF_TRY(idmap_put(&r->elem_at, id, 2 * e, r->ctx));
      if (s >= 0) FF_TRY(set_add(r, 1, s, 2 * e));
      m->nhex++;
    } else {
      int c = r->cap_rod, e = m->nrod;
      if (conn[0] == conn[1]) RD_FAIL(r, r->fld[0].line, "*ELEMENT: T3D2 element %d has the same node at both ends", id);
      FF_TRY(grow(&m->rod_id, &r->cap_rod, e + 1, sizeof(int), r->ctx));
      if (r->cap_rod != c) {
        FF_TRY(grow_beside(&m->rod, 2 * c, 2 * r->cap_rod, sizeof(int), r->ctx)); /* capacity in ints */
        FF_TRY(grow_beside(&m->rod_mat, c, r->cap_rod, sizeof(int), r->ctx));
        FF_TRY(grow_beside(&m->rod_area, c, r->cap_rod, sizeof(double), r->ctx));
        FF_TRY(grow_beside(&m->rod_share, c, r->cap_rod, sizeof(double), r->ctx));
        FF_TRY(grow_beside(&r->rod_line, c, r->cap_rod, sizeof(int), r->ctx));
      }
      m->rod[2 * e] = conn[0];
      m->rod[2 * e + 1] = conn[1];
      m->rod_id[e] = id;
      m->rod_mat[e] = -1;
      m->rod_area[e] = 0.0;
      m->rod_share[e] = 1.0;
      r->rod_line[e] = r->fld[0].line;
      FF_TRY(idmap_put(&r->elem_at, id, 2 * e + 1, r->ctx));
      if (s >= 0) FF_TRY(set_add(r, 1, s, 2 * e + 1));
      m->nrod++;
    }
  }
cleanup:
  return err;
}

/* *NSET / *ELSET: members are ids or names of sets defined before; GENERATE gives
 * "first, last[, step]" ranges. */
static int card_set(reader *r, int elements) {
  int err = FF_OK;
  const char *name;
  int generate, got, s;
  const char *what = elements ? "element" : "node";
  FF_TRY(require_model_data(r));
  FF_TRY(kw_value(r, elements ? "ELSET" : "NSET", 1, &name));
  FF_TRY(kw_flag(r, "GENERATE", &generate));
  FF_TRY(set_get(r, elements, name, &s));
  const idmap *at = elements ? &r->elem_at : &r->node_at;
  for (;;) {
    FF_TRY(read_record(r, !generate, &got));
    if (!got) break;
    if (generate) {
      if (r->nfld < 2 || r->nfld > 3)
        RD_FAIL(r, r->fld[0].line, "*%s, GENERATE: expected 'first, last[, increment]', got %d fields", r->kw.name, r->nfld);
      int a, b, inc = 1;
      FF_TRY(fld_id(r, 0, "the first id", &a));
      FF_TRY(fld_id(r, 1, "the last id", &b));
      if (r->nfld == 3 && r->fld[2].s[0]) FF_TRY(fld_id(r, 2, "the increment", &inc));
      if (b < a) RD_FAIL(r, r->fld[0].line, "*%s, GENERATE: expected last id >= first id, got %d < %d", r->kw.name, b, a);
      for (long id = a; id <= b; id += inc) {
        int v = idmap_get(at, (int)id);
        if (v < 0) RD_FAIL(r, r->fld[0].line, "*%s, GENERATE: %s %ld in %d-%d is not defined", r->kw.name, what, id, a, b);
        FF_TRY(set_add(r, elements, s, v));
      }
      continue;
    }
    for (int k = 0; k < r->nfld; k++) {
      const field *f = &r->fld[k];
      int id;
      if (f->s[0] == '\0') RD_FAIL(r, f->line, "*%s: empty member in field %d; expected an id or a set name", r->kw.name, k + 1);
      if (parse_int(f->s, &id)) {
        int v = id > 0 ? idmap_get(at, id) : -1;
        if (v < 0) RD_FAIL(r, f->line, "*%s: %s %d is not defined", r->kw.name, what, id);
        FF_TRY(set_add(r, elements, s, v));
      } else {
        int t = elements ? ff_model_find_elset(r->m, f->s) : ff_model_find_nset(r->m, f->s);
        if (t < 0) RD_FAIL(r, f->line, "*%s: '%s' is neither a %s id nor a defined %s set", r->kw.name, f->s, what, what);
        if (t == s) RD_FAIL(r, f->line, "*%s: set '%s' cannot contain itself", r->kw.name, f->s);
        const ff_set *src = elements ? &r->m->elset[t] : &r->m->nset[t];
        for (int j = 0; j < src->n; j++) FF_TRY(set_add(r, elements, s, src->item[j]));
      }
    }
  }
cleanup:
  return err;
}

static int card_material(reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *name;
  FF_TRY(require_model_data(r));
  FF_TRY(kw_value(r, "NAME", 1, &name));
  int prev = ff_model_find_material(m, name);
  if (prev >= 0) RD_FAIL(r, r->kw.line, "*MATERIAL: material '%s' defined twice (first at line %d)", name, r->mi[prev].line);
  int c = r->cap_mat;
  FF_TRY(grow(&m->mat, &r->cap_mat, m->nmat + 1, sizeof(ff_material), r->ctx));
  if (r->cap_mat != c) FF_TRY(grow(&r->mi, &c, r->cap_mat, sizeof(mat_info), r->ctx));
  ff_material *mat = &m->mat[m->nmat];
  memset(mat, 0, sizeof(*mat));
  mat->rod_scale = 1.0;
  FF_TRY(ff_strdup(name, &mat->name, r->ctx));
  r->mi[m->nmat] = (mat_info){r->kw.line, 0, 0, 0};
  r->cur_mat = m->nmat;
  m->nmat++;
cleanup:
  return err;
}

/* The list of registered names, for "expected one of" messages. */
static void law_names(int rod, char *out, size_t n) {
  out[0] = '\0';
  if (rod) {
    const ff_rod_ops *const *l = ff_rod_list();
    for (int i = 0; l && l[i]; i++) {
      strncat(out, i ? ", " : "", n - strlen(out) - 1);
      strncat(out, l[i]->name, n - strlen(out) - 1);
    }
  } else {
    const ff_solid_ops *const *l = ff_solid_list();
    for (int i = 0; l && l[i]; i++) {
      strncat(out, i ? ", " : "", n - strlen(out) - 1);
      strncat(out, l[i]->name, n - strlen(out) - 1);
    }
  }
}

static int current_material(reader *r, ff_material **mat) {
  int err = FF_OK;
  FF_TRY(require_model_data(r));
  if (r->cur_mat < 0) RD_FAIL(r, r->kw.line, "*%s must follow *MATERIAL, NAME=...", r->kw.name);
  *mat = &r->m->mat[r->cur_mat];
cleanup:
  return err;
}

/* The parameter block of a law (param_size bytes) filled by its create from p, with p->where
 * set to "<file>:<line>" so that the law's own range checks name the deck line. */
static int create_params(reader *r, int line, size_t param_size, int (*create)(const ff_params *, void *, ff_ctx *),
                         ff_params *p, void **out) {
  int err = FF_OK;
  char where[1100];
  snprintf(where, sizeof(where), "%s:%d", r->path, line);
  void *blk = calloc(1, param_size ? param_size : 1);
  FF_CHECK(r->ctx, blk, FF_ERR_MEMORY, "out of memory");
  p->where = where;
  err = create(p, blk, r->ctx);
  p->where = NULL;
  if (err) {
    free(blk);
    goto cleanup;
  }
  *out = blk;
cleanup:
  return err;
}

/* Give material mat the solid law `name` created from p. */
static int set_solid(reader *r, ff_material *mat, const char *name, ff_params *p, int line) {
  int err = FF_OK;
  char list[512];
  mat_info *mi = &r->mi[mat - r->m->mat];
  if (mat->solid) RD_FAIL(r, line, "*%s: material '%s' already has a solid law (from line %d)", r->kw.name, mat->name, mi->solid_line);
  const ff_solid_ops *ops = ff_solid_find(name);
  if (!ops) {
    law_names(0, list, sizeof(list));
    RD_FAIL(r, line, "*%s: unknown solid law '%s'; expected one of: %s", r->kw.name, name, list);
  }
  FF_TRY(create_params(r, line, ops->param_size, ops->create, p, &mat->solid_params));
  mat->solid = ops;
  mi->solid_line = line;
cleanup:
  return err;
}

static int set_rod(reader *r, ff_material *mat, const char *name, ff_params *p, int line, int implicit) {
  int err = FF_OK;
  char list[512];
  void *blk = NULL;
  mat_info *mi = &r->mi[mat - r->m->mat];
  if (mat->rod && !mi->rod_implicit)
    RD_FAIL(r, line, "*%s: material '%s' already has a rod law (from line %d)", r->kw.name, mat->name, mi->rod_line);
  if (mat->rod && implicit) return FF_OK; /* an explicit rod law wins over *ELASTIC's */
  const ff_rod_ops *ops = ff_rod_find(name);
  if (!ops) {
    law_names(1, list, sizeof(list));
    RD_FAIL(r, line, "*%s: unknown rod law '%s'; expected one of: %s", r->kw.name, name, list);
  }
  FF_TRY(create_params(r, line, ops->param_size, ops->create, p, &blk));
  free(mat->rod_params);
  mat->rod = ops;
  mat->rod_params = blk;
  mi->rod_line = line;
  mi->rod_implicit = implicit;
cleanup:
  return err;
}

/* Exactly one data line of n numbers (the material constants of *ELASTIC and *HYPERELASTIC). */
static int constants_line(reader *r, int n, const char *const *names, double *v) {
  int err = FF_OK;
  int got;
  FF_TRY(read_record(r, 1, &got));
  if (!got) RD_FAIL(r, r->kw.line, "*%s: expected a data line '%s, %s'", r->kw.name, names[0], names[1]);
  if (r->nfld != n)
    RD_FAIL(r, r->fld[0].line, "*%s: expected %d values (%s, %s), got %d (temperature-dependent data is not supported)", r->kw.name, n,
            names[0], names[1], r->nfld);
  for (int k = 0; k < n; k++) FF_TRY(fld_double(r, k, names[k], &v[k]));
  FF_TRY(read_record(r, 1, &got));
  if (got) RD_FAIL(r, r->fld[0].line, "*%s: expected one data line (temperature tables are not supported)", r->kw.name);
cleanup:
  return err;
}

static int card_elastic(reader *r) {
  int err = FF_OK;
  ff_material *mat = NULL;
  const char *type;
  static const char *const names[] = {"E", "nu"};
  FF_TRY(current_material(r, &mat));
  FF_TRY(kw_value(r, "TYPE", 0, &type));
  if (type && ff_strcasecmp(type, "ISO") != 0) RD_FAIL(r, r->kw.line, "*ELASTIC: TYPE=%s is not supported; expected TYPE=ISO", type);
  int line = r->kw.line;
  double v[2];
  FF_TRY(constants_line(r, 2, names, v));
  line = r->fld[0].line;
  ff_params p = {0};
  FF_TRY(ff_params_set(&p, "E", v[0], r->ctx));
  FF_TRY(ff_params_set(&p, "nu", v[1], r->ctx));
  /* Under NLGEOM CalculiX takes *ELASTIC as St Venant-Kirchhoff; a linear step linearises it at
   * F = I, which is Hooke's law. T3D2 elements of the same material use E * area. */
  FF_TRY(set_solid(r, mat, "svk", &p, line));
  ff_params q = {0};
  FF_TRY(ff_params_set(&q, "E", v[0], r->ctx));
  FF_TRY(set_rod(r, mat, "linear", &q, line, 1));
cleanup:
  return err;
}

static int card_hyperelastic(reader *r) {
  int err = FF_OK;
  ff_material *mat = NULL;
  int neo;
  static const char *const names[] = {"C10", "D1"};
  FF_TRY(current_material(r, &mat));
  FF_TRY(kw_flag(r, "NEO HOOKE", &neo));
  if (!neo) {
    for (int i = 0; i < r->kw.np; i++)
      if (!r->kw.p[i].used) RD_FAIL(r, r->kw.line, "*HYPERELASTIC, %s is not supported; expected *HYPERELASTIC, NEO HOOKE", r->kw.p[i].key);
    RD_FAIL(r, r->kw.line, "*HYPERELASTIC: expected the parameter NEO HOOKE");
  }
  int n = 1;
  FF_TRY(kw_int(r, "N", &n, 1));
  if (n != 1) RD_FAIL(r, r->kw.line, "*HYPERELASTIC: N=%d is not supported; expected N=1", n);
  double v[2];
  FF_TRY(constants_line(r, 2, names, v));
  int line = r->fld[0].line;
  ff_params p = {0};
  FF_TRY(ff_params_set(&p, "C10", v[0], r->ctx));
  FF_TRY(ff_params_set(&p, "D1", v[1], r->ctx));
  FF_TRY(set_solid(r, mat, "neo_hookean", &p, line));
cleanup:
  return err;
}

/* Data lines of "name=value" pairs (any number of lines) into p; *line gets the first line. */
static int pairs(reader *r, ff_params *p, int *line) {
  int err = FF_OK;
  int got;
  char where[1100];
  snprintf(where, sizeof(where), "%s:%d", r->path, r->kw.line);
  p->where = where;
  *line = r->kw.line;
  int first = 1;
  for (;;) {
    FF_TRY(read_record(r, 1, &got));
    if (!got) break;
    if (first) *line = r->fld[0].line;
    first = 0;
    for (int k = 0; k < r->nfld; k++) {
      field *f = &r->fld[k];
      if (f->s[0] == '\0') continue;
      char *eq = strchr(f->s, '=');
      if (!eq) RD_FAIL(r, f->line, "*%s: expected 'name=value' in field %d, got '%s'", r->kw.name, k + 1, f->s);
      *eq = '\0';
      char *name = trim(f->s);
      char *val = trim(eq + 1);
      char *end;
      errno = 0;
      double v = strtod(val, &end);
      if (name[0] == '\0') RD_FAIL(r, f->line, "*%s: expected a parameter name before '=' in field %d", r->kw.name, k + 1);
      if (val[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(v))
        RD_FAIL(r, f->line, "*%s: expected a number for parameter '%s', got '%s'", r->kw.name, name, val);
      snprintf(where, sizeof(where), "%s:%d", r->path, f->line);
      FF_TRY(ff_params_set(p, name, v, r->ctx));
    }
  }
cleanup:
  p->where = NULL;
  return err;
}

static int card_footfe_law(reader *r, int rod) {
  int err = FF_OK;
  ff_material *mat = NULL;
  const char *name, *scale_s = NULL;
  double scale = 1.0;
  FF_TRY(current_material(r, &mat));
  FF_TRY(kw_value(r, "NAME", 1, &name));
  if (rod) {
    FF_TRY(kw_value(r, "SCALE", 0, &scale_s));
    if (scale_s) {
      char *end;
      scale = strtod(scale_s, &end);
      if (*end != '\0' || !(scale > 0.0) || !isfinite(scale))
        RD_FAIL(r, r->kw.line, "*FOOTFE ROD LAW: expected a positive number for SCALE=, got '%s'", scale_s);
    }
  }
  int kwline = r->kw.line;
  char list[512];
  if (rod ? !ff_rod_find(name) : !ff_solid_find(name)) {
    law_names(rod, list, sizeof(list));
    RD_FAIL(r, kwline, "*%s: unknown %s law '%s'; expected one of: %s", r->kw.name, rod ? "rod" : "solid", name, list);
  }
  ff_params p = {0};
  int line;
  FF_TRY(pairs(r, &p, &line));
  if (p.n == 0) line = kwline;
  if (rod) {
    FF_TRY(set_rod(r, mat, name, &p, line, 0));
    mat->rod_scale = scale;
  } else {
    FF_TRY(set_solid(r, mat, name, &p, line));
  }
cleanup:
  return err;
}

/* The set named by ELSET= (must exist). */
static int kw_elset(reader *r, int *s) {
  int err = FF_OK;
  const char *name;
  FF_TRY(kw_value(r, "ELSET", 1, &name));
  *s = ff_model_find_elset(r->m, name);
  if (*s < 0) RD_FAIL(r, r->kw.line, "*%s: element set '%s' is not defined", r->kw.name, name);
cleanup:
  return err;
}

static int card_solid_section(reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *mname;
  int s, got;
  FF_TRY(require_model_data(r));
  FF_TRY(kw_elset(r, &s));
  FF_TRY(kw_value(r, "MATERIAL", 1, &mname));
  int im = ff_model_find_material(m, mname);
  if (im < 0) RD_FAIL(r, r->kw.line, "*SOLID SECTION: material '%s' is not defined (materials must be defined before their sections)", mname);
  const ff_material *mat = &m->mat[im];
  double area = 0.0;
  int have_area = 0;
  FF_TRY(read_record(r, 0, &got));
  if (got) {
    if (r->nfld > 1) RD_FAIL(r, r->fld[0].line, "*SOLID SECTION: expected one value (the T3D2 cross-section area), got %d", r->nfld);
    if (r->fld[0].s[0]) {
      FF_TRY(fld_double(r, 0, "the cross-section area", &area));
      have_area = 1;
    }
    FF_TRY(read_record(r, 0, &got));
    if (got) RD_FAIL(r, r->fld[0].line, "*SOLID SECTION: expected at most one data line");
  }
  const ff_set *set = &m->elset[s];
  for (int k = 0; k < set->n; k++) {
    int code = set->item[k], e = code >> 1;
    if ((code & 1) == 0) {
      if (!mat->solid)
        RD_FAIL(r, r->kw.line, "*SOLID SECTION: material '%s' has no solid law for C3D8 element %d (expected *ELASTIC, *HYPERELASTIC or *FOOTFE LAW)",
                mname, m->hex_id[e]);
      if (m->hex_mat[e] >= 0) RD_FAIL(r, r->kw.line, "*SOLID SECTION: element %d already has a section", m->hex_id[e]);
      m->hex_mat[e] = im;
    } else {
      if (!mat->rod)
        RD_FAIL(r, r->kw.line, "*SOLID SECTION: material '%s' has no rod law for T3D2 element %d (expected *ELASTIC or *FOOTFE ROD LAW)",
                mname, m->rod_id[e]);
      if (!have_area)
        RD_FAIL(r, r->kw.line, "*SOLID SECTION: expected a data line with the cross-section area of the T3D2 elements of set '%s'", set->name);
      if (!(area > 0.0)) RD_FAIL(r, r->kw.line + 1, "*SOLID SECTION: expected a positive cross-section area, got %.17g", area);
      if (m->rod_mat[e] >= 0) RD_FAIL(r, r->kw.line, "*SOLID SECTION: element %d already has a section", m->rod_id[e]);
      m->rod_mat[e] = im;
      m->rod_area[e] = area;
    }
  }
cleanup:
  return err;
}

/* *FOOTFE SECTION CONTROLS, ELSET=..., FORMULATION=FULL|DEFAULT: hex formulation (rods unaffected). */
static int card_section_controls(reader *r) {
  int err = FF_OK;
  const char *form;
  int s;
  FF_TRY(require_model_data(r));
  FF_TRY(kw_elset(r, &s));
  FF_TRY(kw_value(r, "FORMULATION", 1, &form));
  int f;
  if (ff_strcasecmp(form, "FULL") == 0)
    f = FF_HEX_FULL;
  else if (ff_strcasecmp(form, "DEFAULT") == 0)
    f = FF_HEX_DEFAULT;
  else
    RD_FAIL(r, r->kw.line, "*FOOTFE SECTION CONTROLS: expected FORMULATION=FULL or FORMULATION=DEFAULT, got '%s'", form);
  const ff_set *set = &r->m->elset[s];
  for (int k = 0; k < set->n; k++)
    if ((set->item[k] & 1) == 0) r->m->hex_form[set->item[k] >> 1] = f;
cleanup:
  return err;
}

/* *FOOTFE ROD SHARE, ELSET=...  with a data line: the fraction of its bundle law each rod carries. */
static int card_rod_share(reader *r) {
  int err = FF_OK;
  int s, got;
  double v;
  FF_TRY(require_model_data(r));
  FF_TRY(kw_elset(r, &s));
  FF_TRY(read_record(r, 0, &got));
  if (!got || r->nfld != 1) RD_FAIL(r, got ? r->fld[0].line : r->kw.line, "*FOOTFE ROD SHARE: expected one data line with the share (0 < share <= 1)");
  FF_TRY(fld_double(r, 0, "the share", &v));
  if (!(v > 0.0 && v <= 1.0)) RD_FAIL(r, r->fld[0].line, "*FOOTFE ROD SHARE: expected 0 < share <= 1, got %.17g", v);
  FF_TRY(read_record(r, 0, &got));
  if (got) RD_FAIL(r, r->fld[0].line, "*FOOTFE ROD SHARE: expected one data line");
  const ff_set *set = &r->m->elset[s];
  for (int k = 0; k < set->n; k++)
    if (set->item[k] & 1) r->m->rod_share[set->item[k] >> 1] = v;
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * Steps. */

static ff_step *cur_step(reader *r) { return &r->m->step[r->m->nstep - 1]; }

static int kw_op_new(reader *r, int *op_new) {
  int err = FF_OK;
  const char *op;
  FF_TRY(kw_value(r, "OP", 0, &op));
  *op_new = 0;
  if (!op || ff_strcasecmp(op, "MOD") == 0) return FF_OK;
  if (ff_strcasecmp(op, "NEW") == 0)
    *op_new = 1;
  else
    RD_FAIL(r, r->kw.line, "*%s: expected OP=MOD or OP=NEW, got OP=%s", r->kw.name, op);
cleanup:
  return err;
}

static int fld_dof(reader *r, int i, int *dof) {
  int err = FF_OK;
  FF_TRY(fld_int(r, i, "the degree of freedom", dof));
  if (*dof < 1 || *dof > 3)
    RD_FAIL(r, r->fld[i].line, "*%s: expected a degree of freedom 1, 2 or 3 (x, y, z displacement) in field %d, got %d (rotations 4-6 do not exist on C3D8/T3D2)",
            r->kw.name, i + 1, *dof);
cleanup:
  return err;
}

static int card_boundary(reader *r) {
  int err = FF_OK;
  int op_new, got;
  const char *type;
  FF_TRY(kw_op_new(r, &op_new));
  FF_TRY(kw_value(r, "TYPE", 0, &type));
  if (type && ff_strcasecmp(type, "DISPLACEMENT") != 0) RD_FAIL(r, r->kw.line, "*BOUNDARY: TYPE=%s is not supported; expected TYPE=DISPLACEMENT", type);
  dof_list *l;
  if (r->in_step) {
    l = &r->cur_bc;
    /* As in CalculiX (checked with ccx 2.20): OP=NEW removes every boundary condition in
     * effect, the model-level ones included. */
    if (op_new) dof_list_clear(l);
  } else {
    if (r->nsteps_seen) RD_FAIL(r, r->kw.line, "*BOUNDARY after the first step must be inside *STEP ... *END STEP");
    if (op_new) RD_FAIL(r, r->kw.line, "*BOUNDARY: OP=NEW is only allowed inside a step");
    l = &r->model_bc;
    if (!r->model_bc_line) r->model_bc_line = r->kw.line;
  }
  int any = 0;
  for (;;) {
    FF_TRY(read_record(r, 0, &got));
    if (!got) break;
    any = 1;
    if (r->nfld < 2 || r->nfld > 4)
      RD_FAIL(r, r->fld[0].line, "*BOUNDARY: expected 'node or node set, first dof[, last dof[, value]]', got %d fields", r->nfld);
    int one, n, d0, d1;
    const int *nodes;
    double value = 0.0;
    FF_TRY(fld_nodes(r, 0, &one, &nodes, &n));
    FF_TRY(fld_dof(r, 1, &d0));
    d1 = d0;
    if (r->nfld >= 3 && r->fld[2].s[0]) FF_TRY(fld_dof(r, 2, &d1));
    if (d1 < d0) RD_FAIL(r, r->fld[0].line, "*BOUNDARY: expected last dof >= first dof, got %d < %d", d1, d0);
    if (r->nfld == 4 && r->fld[3].s[0]) FF_TRY(fld_double(r, 3, "the prescribed value", &value));
    for (int k = 0; k < n; k++)
      for (int d = d0; d <= d1; d++) FF_TRY(dof_list_set(l, nodes[k], d - 1, value, r->ctx));
  }
  if (!any && !op_new) RD_FAIL(r, r->kw.line, "*BOUNDARY: expected data lines 'node or node set, first dof, last dof, value'");
cleanup:
  return err;
}

static int card_cload(reader *r) {
  int err = FF_OK;
  int op_new, got;
  FF_TRY(require_step(r));
  FF_TRY(kw_op_new(r, &op_new));
  if (op_new) dof_list_clear(&r->cur_load);
  int any = 0;
  for (;;) {
    FF_TRY(read_record(r, 0, &got));
    if (!got) break;
    any = 1;
    if (r->nfld != 3) RD_FAIL(r, r->fld[0].line, "*CLOAD: expected 'node or node set, dof, magnitude', got %d fields", r->nfld);
    int one, n, d;
    const int *nodes;
    double value;
    FF_TRY(fld_nodes(r, 0, &one, &nodes, &n));
    FF_TRY(fld_dof(r, 1, &d));
    FF_TRY(fld_double(r, 2, "the magnitude", &value));
    for (int k = 0; k < n; k++) FF_TRY(dof_list_set(&r->cur_load, nodes[k], d - 1, value, r->ctx));
  }
  if (!any && !op_new) RD_FAIL(r, r->kw.line, "*CLOAD: expected data lines 'node or node set, dof, magnitude'");
cleanup:
  return err;
}

static int card_step(reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *nl, *name;
  char buf[32];
  if (r->in_step) RD_FAIL(r, r->kw.line, "*STEP inside the step of line %d; expected *END STEP first", r->step_line);
  kw_param *p = kw_find(r, "NLGEOM");
  int nlgeom = 0;
  if (p) {
    nl = p->value;
    if (!nl || ff_strcasecmp(nl, "YES") == 0)
      nlgeom = 1;
    else if (ff_strcasecmp(nl, "NO") != 0)
      RD_FAIL(r, r->kw.line, "*STEP: expected NLGEOM, NLGEOM=YES or NLGEOM=NO, got NLGEOM=%s", nl);
  }
  int inc = 100;
  FF_TRY(kw_int(r, "INC", &inc, 1));
  FF_TRY(kw_value(r, "NAME", 0, &name));
  FF_TRY(grow(&m->step, &r->cap_step, m->nstep + 1, sizeof(ff_step), r->ctx));
  ff_step *st = &m->step[m->nstep++];
  memset(st, 0, sizeof(*st));
  if (!name) {
    snprintf(buf, sizeof(buf), "Step-%d", m->nstep);
    name = buf;
  }
  FF_TRY(ff_strdup(name, &st->name, r->ctx));
  st->nlgeom = nlgeom;
  st->max_inc = inc;
  st->max_iter = 25;
  st->dt0 = st->period = st->dtmax = 1.0;
  st->dtmin = 1e-5;
  r->in_step = 1;
  r->step_line = r->kw.line;
  r->have_static = 0;
  r->cap_req = 0;
  if (r->nsteps_seen == 0) FF_TRY(dof_list_copy(&r->cur_bc, &r->model_bc, r->ctx));
  r->nsteps_seen++;
  FF_TRY(no_data(r));
cleanup:
  return err;
}

static int card_static(reader *r) {
  int err = FF_OK;
  int got;
  FF_TRY(require_step(r));
  ff_step *st = cur_step(r);
  if (r->have_static) RD_FAIL(r, r->kw.line, "*STATIC given twice in the step of line %d", r->step_line);
  r->have_static = 1;
  FF_TRY(kw_flag(r, "DIRECT", &st->direct));
  FF_TRY(read_record(r, 0, &got));
  double v[4] = {1.0, 1.0, 0.0, 0.0};
  int set[4] = {0, 0, 0, 0};
  static const char *const what[] = {"the initial increment", "the step period", "the minimum increment", "the maximum increment"};
  if (got) {
    if (r->nfld > 4) RD_FAIL(r, r->fld[0].line, "*STATIC: expected 'initial increment, period, minimum, maximum', got %d fields", r->nfld);
    for (int k = 0; k < r->nfld; k++) {
      if (r->fld[k].s[0] == '\0') continue;
      FF_TRY(fld_double(r, k, what[k], &v[k]));
      if (!(v[k] > 0.0)) RD_FAIL(r, r->fld[k].line, "*STATIC: expected a positive value for %s, got %.17g", what[k], v[k]);
      set[k] = 1;
    }
  }
  int line = got ? r->fld[0].line : r->kw.line;
  st->dt0 = v[0];
  st->period = v[1];
  st->dtmin = set[2] ? v[2] : 1e-5 * st->period;
  st->dtmax = set[3] ? v[3] : st->period;
  if (st->dt0 > st->period) RD_FAIL(r, line, "*STATIC: expected initial increment <= period, got %.17g > %.17g", st->dt0, st->period);
  if (st->dtmin > st->dtmax) RD_FAIL(r, line, "*STATIC: expected minimum increment <= maximum increment, got %.17g > %.17g", st->dtmin, st->dtmax);
  if (got) {
    FF_TRY(read_record(r, 0, &got));
    if (got) RD_FAIL(r, r->fld[0].line, "*STATIC: expected one data line");
  }
cleanup:
  return err;
}

static int card_print(reader *r, int elements) {
  int err = FF_OK;
  const char *setname;
  int got;
  FF_TRY(require_step(r));
  ff_step *st = cur_step(r);
  ff_output_request q = {elements, -1, 0, 1};
  FF_TRY(kw_value(r, elements ? "ELSET" : "NSET", 0, &setname));
  if (setname) {
    q.set = elements ? ff_model_find_elset(r->m, setname) : ff_model_find_nset(r->m, setname);
    if (q.set < 0) RD_FAIL(r, r->kw.line, "*%s: %s set '%s' is not defined", r->kw.name, elements ? "element" : "node", setname);
  }
  FF_TRY(kw_int(r, "FREQUENCY", &q.frequency, 0));
  for (;;) {
    FF_TRY(read_record(r, 0, &got));
    if (!got) break;
    for (int k = 0; k < r->nfld; k++) {
      const field *f = &r->fld[k];
      unsigned bit = 0;
      if (f->s[0] == '\0') continue;
      if (!elements) {
        if (ff_strcasecmp(f->s, "U") == 0) bit = FF_OUT_U;
        if (ff_strcasecmp(f->s, "RF") == 0) bit = FF_OUT_RF;
        if (!bit) RD_FAIL(r, f->line, "*NODE PRINT: unknown variable '%s'; expected U or RF", f->s);
      } else {
        if (ff_strcasecmp(f->s, "S") == 0) bit = FF_OUT_S;
        if (ff_strcasecmp(f->s, "E") == 0) bit = FF_OUT_E;
        if (ff_strcasecmp(f->s, "SF") == 0) bit = FF_OUT_AXIAL;
        if (!bit) RD_FAIL(r, f->line, "*%s: unknown variable '%s'; expected S, E or SF (rod axial force)", r->kw.name, f->s);
      }
      q.fields |= bit;
    }
  }
  if (!q.fields) RD_FAIL(r, r->kw.line, "*%s: expected a data line with the variables (%s)", r->kw.name, elements ? "S, E, SF" : "U, RF");
  FF_TRY(grow(&st->req, &r->cap_req, st->nreq + 1, sizeof(*st->req), r->ctx));
  st->req[st->nreq++] = q;
cleanup:
  return err;
}

/* *FOOTFE STEP CONTROLS, ITERATIONS=n: Newton iterations per increment (default 25). */
static int card_step_controls(reader *r) {
  int err = FF_OK;
  FF_TRY(require_step(r));
  int n = -1;
  FF_TRY(kw_int(r, "ITERATIONS", &n, 1));
  if (n < 0) RD_FAIL(r, r->kw.line, "*FOOTFE STEP CONTROLS: expected parameter ITERATIONS=");
  cur_step(r)->max_iter = n;
cleanup:
  return err;
}

/* ccx's .frd requests: footfe writes its own VTU, so the data lines are skipped, with a note. */
static int card_skip(reader *r) {
  int err = FF_OK;
  int got, n = 0, line = r->kw.line;
  FF_TRY(require_step(r));
  for (int i = 0; i < r->kw.np; i++) r->kw.p[i].used = 1;
  for (;;) {
    FF_TRY(read_record(r, 0, &got));
    if (!got) break;
    n++;
  }
  ff_log(r->ctx, FF_LOG_INFO, "%s:%d: *%s skipped with its %d data line(s): footfe writes its own VTU output", r->path, line,
         r->kw.name, n);
cleanup:
  return err;
}

static int copy_dofs(const dof_list *l, ff_dof_value **out, int *n, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, *out, l->n);
  if (l->n) memcpy(*out, l->v, (size_t)l->n * sizeof(**out));
  *n = l->n;
cleanup:
  return err;
}

static int card_end_step(reader *r) {
  int err = FF_OK;
  if (!r->in_step) RD_FAIL(r, r->kw.line, "*END STEP without a *STEP");
  if (!r->have_static) RD_FAIL(r, r->kw.line, "*END STEP: the step of line %d has no procedure; expected *STATIC", r->step_line);
  ff_step *st = cur_step(r);
  FF_TRY(copy_dofs(&r->cur_bc, &st->bc, &st->nbc, r->ctx));
  FF_TRY(copy_dofs(&r->cur_load, &st->load, &st->nload, r->ctx));
  r->in_step = 0;
  FF_TRY(no_data(r));
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * The end of the deck: unified element indices, unique set members, completeness checks. */
static int finish(reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  char *mark = NULL;
  if (r->in_step) RD_FAIL(r, r->step_line, "*STEP has no *END STEP (end of file at line %d)", r->lineno);
  if (m->nstep == 0 && r->model_bc_line)
    RD_FAIL(r, r->model_bc_line, "*BOUNDARY applies to the steps, but the deck has no *STEP; expected a *STEP ... *END STEP");
  for (int e = 0; e < m->nhex; e++)
    if (m->hex_mat[e] < 0) RD_FAIL(r, r->hex_line[e], "element %d has no section; expected a *SOLID SECTION for a set containing it", m->hex_id[e]);
  for (int e = 0; e < m->nrod; e++)
    if (m->rod_mat[e] < 0) RD_FAIL(r, r->rod_line[e], "element %d has no section; expected a *SOLID SECTION for a set containing it", m->rod_id[e]);
  int nmax = m->nnode > m->nhex + m->nrod ? m->nnode : m->nhex + m->nrod;
  FF_CALLOC(r->ctx, mark, nmax);
  for (int pass = 0; pass < 2; pass++) {
    ff_set *sets = pass ? m->elset : m->nset;
    int ns = pass ? m->nelset : m->nnset;
    for (int s = 0; s < ns; s++) {
      ff_set *set = &sets[s];
      if (pass)
        for (int k = 0; k < set->n; k++) {
          int code = set->item[k];
          set->item[k] = (code & 1) ? m->nhex + (code >> 1) : code >> 1;
        }
      /* A member listed twice (through two named sets, say) counts once; order of first mention. */
      int w = 0;
      for (int k = 0; k < set->n; k++)
        if (!mark[set->item[k]]) {
          mark[set->item[k]] = 1;
          set->item[w++] = set->item[k];
        }
      for (int k = 0; k < w; k++) mark[set->item[k]] = 0;
      set->n = w;
    }
  }
  FF_TRY(ff_strdup(r->path, &m->source, r->ctx));
cleanup:
  free(mark);
  return err;
}

/* Cards that one handler serves in two variants. */
static int card_nset(reader *r) { return card_set(r, 0); }
static int card_elset(reader *r) { return card_set(r, 1); }
static int card_solid_law(reader *r) { return card_footfe_law(r, 0); }
static int card_rod_law(reader *r) { return card_footfe_law(r, 1); }
static int card_node_print(reader *r) { return card_print(r, 0); }
static int card_el_print(reader *r) { return card_print(r, 1); }

/* Every keyword footfe reads (as read_keyword normalises it: upper case, inner blanks
 * collapsed) and its handler; docs/deck.md lists the same subset. */
static const struct {
  const char *name;
  int (*card)(reader *r);
} cards[] = {
    {"HEADING", card_heading},
    {"NODE", card_node},
    {"ELEMENT", card_element},
    {"NSET", card_nset},
    {"ELSET", card_elset},
    {"MATERIAL", card_material},
    {"ELASTIC", card_elastic},
    {"HYPERELASTIC", card_hyperelastic},
    {"FOOTFE LAW", card_solid_law},
    {"FOOTFE ROD LAW", card_rod_law},
    {"SOLID SECTION", card_solid_section},
    {"FOOTFE SECTION CONTROLS", card_section_controls},
    {"FOOTFE ROD SHARE", card_rod_share},
    {"BOUNDARY", card_boundary},
    {"CLOAD", card_cload},
    {"STEP", card_step},
    {"STATIC", card_static},
    {"FOOTFE STEP CONTROLS", card_step_controls},
    {"NODE PRINT", card_node_print},
    {"EL PRINT", card_el_print},
    {"FOOTFE EL PRINT", card_el_print},
    /* ccx's .frd and Abaqus' .odb requests: skipped (footfe writes its own VTU). */
    {"NODE FILE", card_skip},
    {"EL FILE", card_skip},
    {"NODE OUTPUT", card_skip},
    {"ELEMENT OUTPUT", card_skip},
    {"OUTPUT", card_skip},
    {"END STEP", card_end_step},
};

static int dispatch(reader *r) {
  int err = FF_OK;
  const char *k = r->kw.name;
  size_t i = 0, n = sizeof(cards) / sizeof(cards[0]);
  while (i < n && strcmp(k, cards[i].name) != 0) i++;
  if (i == n) RD_FAIL(r, r->kw.line, "unknown or unsupported keyword *%s (see docs/deck.md for the supported subset)", k);
  FF_TRY(cards[i].card(r));
  FF_TRY(kw_check_used(r));
  /* A card whose handler stopped at a data line it does not take. */
  FF_TRY(no_data(r));
cleanup:
  return err;
}

static int read_file(const char *path, char **out, ff_ctx *ctx) {
  int err = FF_OK;
  FILE *fp = NULL;
  char *buf = NULL;
  errno = 0;
  fp = fopen(path, "rb");
  FF_CHECK(ctx, fp, FF_ERR_IO, "%s: cannot open (%s)", path, errno ? strerror(errno) : "unknown error");
  size_t cap = 1 << 16, n = 0;
  buf = malloc(cap);
  FF_CHECK(ctx, buf, FF_ERR_MEMORY, "out of memory");
  for (;;) {
    if (n + 1 >= cap) {
      char *q = realloc(buf, 2 * cap);
      FF_CHECK(ctx, q, FF_ERR_MEMORY, "out of memory (%zu bytes)", 2 * cap);
      buf = q;
      cap *= 2;
    }
    size_t k = fread(buf + n, 1, cap - n - 1, fp);
    n += k;
    if (k == 0) break;
  }
  FF_CHECK(ctx, !ferror(fp), FF_ERR_IO, "%s: read error", path);
  buf[n] = '\0';
  FF_CHECK(ctx, strlen(buf) == n, FF_ERR_INPUT, "%s: the file contains a NUL byte; expected a text deck", path);
  *out = buf;
  buf = NULL;
cleanup:
  if (fp) fclose(fp);
  free(buf);
  return err;
}

int ff_inp_read(const char *path, ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  reader r;
  memset(&r, 0, sizeof(r));
  r.path = path;
  r.ctx = ctx;
  r.m = m;
  r.cur_mat = -1;
  ff_model_free(m);
  ff_model_init(m);
  FF_TRY(read_file(path, &r.buf, ctx));
  r.cur = r.buf;
  for (;;) {
    int line;
    char *s = peek_line(&r, &line);
    if (!s) break;
    if (!is_keyword_line(s)) RD_FAIL(&r, line, "expected a keyword line starting with '*', got '%s'", s);
    FF_TRY(read_keyword(&r));
    FF_TRY(dispatch(&r));
  }
  FF_TRY(finish(&r));
cleanup:
  if (err) {
    ff_model_free(m);
    ff_model_init(m);
  }
  free(r.buf);
  free(r.kwbuf);
  free(r.fld);
  free(r.cap_nset_item);
  free(r.cap_elset_item);
  free(r.hex_line);
  free(r.rod_line);
  free(r.mi);
  idmap_free(&r.node_at);
  idmap_free(&r.elem_at);
  dof_list_free(&r.model_bc);
  dof_list_free(&r.cur_bc);
  dof_list_free(&r.cur_load);
  return err;
}
