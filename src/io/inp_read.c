/* Reader of Abaqus/CalculiX decks (the subset documented in docs/deck.md) into ff_model: the
 * keyword table, the dispatch of each card to its handler, the checks at the end of the deck,
 * and the containers the parts share (inp_private.h says how the reader is split).
 *
 * A keyword line opens a card and the data lines below it belong to that card. Each card has one
 * handler; a handler takes the data lines it understands and everything it does not understand
 * is an FF_ERR_INPUT error that names "<file>:<line>: " and what was expected (never a silent
 * skip). Every keyword parameter must be consumed by the handler, so a misspelt or unsupported
 * parameter is an error too. */
#include "footfe/io.h"
#include "io/inp_private.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * An int -> int hash map (open addressing, linear probing) for user ids and (node, dof) keys. */
void ff_inp_idmap_free(ff_inp_idmap *h) {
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
int ff_inp_idmap_get(const ff_inp_idmap *h, int k) {
  if (h->cap == 0) return -1;
  unsigned mask = (unsigned)h->cap - 1u;
  for (unsigned i = idmap_hash(k) & mask;; i = (i + 1u) & mask) {
    if (h->key[i] == k) return h->val[i];
    if (h->key[i] < 0) return -1;
  }
}

int ff_inp_idmap_put(ff_inp_idmap *h, int k, int v, ff_ctx *ctx) {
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

void ff_inp_idmap_clear(ff_inp_idmap *h) {
  for (int i = 0; i < h->cap; i++) h->key[i] = -1;
  h->n = 0;
}

/* Grow *p (elements of size sz, capacity *cap) to hold at least n. */
int ff_inp_grow(void *p, int *cap, int n, size_t sz, ff_ctx *ctx) {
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
int ff_inp_grow_beside(void *p, int old, int n, size_t sz, ff_ctx *ctx) { return ff_inp_grow(p, &old, n, sz, ctx); }

/* ---------------------------------------------------------------------------------------------
 * A list of (node, dof) values with replacement of repeated keys. */
void ff_inp_dofs_free(ff_inp_dofs *l) {
  free(l->v);
  ff_inp_idmap_free(&l->at);
  memset(l, 0, sizeof(*l));
}

int ff_inp_dofs_set(ff_inp_dofs *l, int node, int dof, double value, ff_ctx *ctx) {
  int err = FF_OK;
  int k = 3 * node + dof;
  int i = ff_inp_idmap_get(&l->at, k);
  if (i >= 0) {
    l->v[i].value = value;
    return FF_OK;
  }
  FF_TRY(ff_inp_grow(&l->v, &l->cap, l->n + 1, sizeof(*l->v), ctx));
  l->v[l->n] = (ff_dof_value){node, dof, value};
  FF_TRY(ff_inp_idmap_put(&l->at, k, l->n, ctx));
  l->n++;
cleanup:
  return err;
}

void ff_inp_dofs_clear(ff_inp_dofs *l) {
  l->n = 0;
  ff_inp_idmap_clear(&l->at);
}

int ff_inp_dofs_copy(ff_inp_dofs *dst, const ff_inp_dofs *src, ff_ctx *ctx) {
  int err = FF_OK;
  ff_inp_dofs_clear(dst);
  for (int i = 0; i < src->n; i++) FF_TRY(ff_inp_dofs_set(dst, src->v[i].node, src->v[i].dof, src->v[i].value, ctx));
cleanup:
  return err;
}


/* ---------------------------------------------------------------------------------------------
 * The end of the deck: completeness and element shape checks, unified element indices, unique set
 * members. */
static int finish(ff_inp_reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  char *mark = NULL;
  if (r->in_step) FF_INP_FAIL(r, r->step_line, "*STEP has no *END STEP (end of file at line %d)", r->lineno);
  if (m->nstep == 0 && r->model_bc_line)
    FF_INP_FAIL(r, r->model_bc_line, "*BOUNDARY applies to the steps, but the deck has no *STEP; expected a *STEP ... *END STEP");
  for (int e = 0; e < m->nhex; e++)
    if (m->hex_mat[e] < 0) FF_INP_FAIL(r, r->hex_line[e], "element %d has no section; expected a *SOLID SECTION for a set containing it", m->hex_id[e]);
  for (int e = 0; e < m->nrod; e++)
    if (m->rod_mat[e] < 0) FF_INP_FAIL(r, r->rod_line[e], "element %d has no section; expected a *SOLID SECTION for a set containing it", m->rod_id[e]);
  FF_TRY(ff_strdup(r->path, &m->source, r->ctx));
  /* Inverted, flat or degenerate elements, named with the line that defined them. */
  FF_TRY(ff_model_check_elements(m, r->hex_line, r->rod_line, r->ctx));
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
cleanup:
  free(mark);
  return err;
}

/* Where a card may stand. */
enum { IN_MODEL, /* before the first *STEP */
       IN_STEP,  /* between *STEP and *END STEP */
       ANYWHERE  /* the handler decides */ };

/* *BOUNDARY is model data before the first step and step data in a step. */
static int card_boundary(ff_inp_reader *r) {
  return r->in_step ? ff_inp_card_step_boundary(r) : ff_inp_card_model_boundary(r);
}

/* Every keyword footfe reads (as ff_inp_read_keyword normalises it: upper case, inner blanks
 * collapsed), where it may stand and its handler; docs/deck.md lists the same subset. */
static const struct {
  const char *name;
  int where;
  int (*card)(ff_inp_reader *r);
} cards[] = {
    {"HEADING", IN_MODEL, ff_inp_card_heading},
    {"NODE", IN_MODEL, ff_inp_card_node},
    {"ELEMENT", IN_MODEL, ff_inp_card_element},
    {"NSET", IN_MODEL, ff_inp_card_nset},
    {"ELSET", IN_MODEL, ff_inp_card_elset},
    {"MATERIAL", IN_MODEL, ff_inp_card_material},
    {"ELASTIC", IN_MODEL, ff_inp_card_elastic},
    {"HYPERELASTIC", IN_MODEL, ff_inp_card_hyperelastic},
    {"FOOTFE LAW", IN_MODEL, ff_inp_card_solid_law},
    {"FOOTFE ROD LAW", IN_MODEL, ff_inp_card_rod_law},
    {"SOLID SECTION", IN_MODEL, ff_inp_card_solid_section},
    {"FOOTFE SECTION CONTROLS", IN_MODEL, ff_inp_card_section_controls},
    {"FOOTFE ROD SHARE", IN_MODEL, ff_inp_card_rod_share},
    {"BOUNDARY", ANYWHERE, card_boundary},
    {"CLOAD", IN_STEP, ff_inp_card_cload},
    {"STEP", ANYWHERE, ff_inp_card_step},
    {"STATIC", IN_STEP, ff_inp_card_static},
    {"FOOTFE STEP CONTROLS", IN_STEP, ff_inp_card_step_controls},
    {"NODE PRINT", IN_STEP, ff_inp_card_node_print},
    {"EL PRINT", IN_STEP, ff_inp_card_el_print},
    {"FOOTFE EL PRINT", IN_STEP, ff_inp_card_el_print},
    /* ccx's .frd and Abaqus' .odb requests: skipped (footfe writes its own VTU). */
    {"NODE FILE", IN_STEP, ff_inp_card_skip},
    {"EL FILE", IN_STEP, ff_inp_card_skip},
    {"NODE OUTPUT", IN_STEP, ff_inp_card_skip},
    {"ELEMENT OUTPUT", IN_STEP, ff_inp_card_skip},
    {"OUTPUT", IN_STEP, ff_inp_card_skip},
    {"END STEP", ANYWHERE, ff_inp_card_end_step},
};

static int dispatch(ff_inp_reader *r) {
  int err = FF_OK;
  const char *k = r->kw.name;
  size_t i = 0, n = sizeof(cards) / sizeof(cards[0]);
  while (i < n && strcmp(k, cards[i].name) != 0) i++;
  if (i == n) FF_INP_FAIL(r, r->kw.line, "unknown or unsupported keyword *%s (see docs/deck.md for the supported subset)", k);
  if (cards[i].where == IN_MODEL && (r->in_step || r->nsteps_seen))
    FF_INP_FAIL(r, r->kw.line, "*%s is model data; expected it before the first *STEP", k);
  if (cards[i].where == IN_STEP && !r->in_step)
    FF_INP_FAIL(r, r->kw.line, "*%s is step data; expected it between *STEP and *END STEP", k);
  FF_TRY(cards[i].card(r));
  FF_TRY(ff_inp_kw_check_used(r));
  /* A card whose handler stopped at a data line it does not take. */
  FF_TRY(ff_inp_no_data(r));
cleanup:
  return err;
}

int ff_inp_read(const char *path, ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  ff_inp_reader r;
  memset(&r, 0, sizeof(r));
  r.path = path;
  r.ctx = ctx;
  r.m = m;
  r.cur_mat = -1;
  ff_model_free(m);
  ff_model_init(m);
  FF_TRY(ff_inp_load(&r));
  for (;;) {
    int line;
    char *s = ff_inp_peek(&r, &line);
    if (!s) break;
    if (!ff_inp_is_keyword(s)) FF_INP_FAIL(&r, line, "expected a keyword line starting with '*', got '%s'", s);
    FF_TRY(ff_inp_read_keyword(&r));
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
  free(r.member);
  free(r.where);
  free(r.mi);
  ff_inp_idmap_free(&r.node_at);
  ff_inp_idmap_free(&r.elem_at);
  ff_inp_dofs_free(&r.model_bc);
  ff_inp_dofs_free(&r.cur_bc);
  ff_inp_dofs_free(&r.cur_load);
  return err;
}
