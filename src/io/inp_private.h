/* What the parts of the deck reader share, and the deck writer's number formatting (exposed for
 * its tests).
 *
 * The reader is split along its seams: inp_lex.c (the text, its lines, keyword lines, data
 * records and fields), inp_model.c (model data cards), inp_step.c (step data cards) and
 * inp_read.c (the containers, the keyword table that dispatches cards to their handlers, the
 * end-of-deck checks and ff_inp_read). A card handler reads the keyword's parameters and the
 * data lines it understands from an ff_inp_reader and fails with FF_INP_FAIL on anything else. */
#ifndef FOOTFE_INP_PRIVATE_H
#define FOOTFE_INP_PRIVATE_H

#include <stddef.h>

#include "footfe/model.h"

/* CalculiX reads a number from at most 20 characters of a field. */
enum { FF_INP_FIELD_WIDTH = 20 };

/* Write x into buf (at least 32 bytes) as the shortest decimal text that reads back to exactly x
 * (at most 17 significant digits, compact exponent). If that text is longer than
 * FF_INP_FIELD_WIDTH, write instead the most precise text that fits (relative change below 5e-15
 * for magnitudes above 1e-85, below 5e-14 under it). Returns 1 if the text reads back exactly,
 * 0 if it was rounded. */
int ff_inp_format_double(double x, char *buf);

/* ---------------------------------------------------------------------------------------------
 * Containers (inp_read.c). */

/* An int -> int hash map (open addressing, linear probing) for user ids and (node, dof) keys.
 * Keys are >= 0. */
typedef struct ff_inp_idmap {
  int cap; /* power of two, 0 when empty */
  int n;
  int *key;
  int *val;
} ff_inp_idmap;

void ff_inp_idmap_free(ff_inp_idmap *h);
/* Value for key k, or -1. */
int ff_inp_idmap_get(const ff_inp_idmap *h, int k);
int ff_inp_idmap_put(ff_inp_idmap *h, int k, int v, ff_ctx *ctx);
void ff_inp_idmap_clear(ff_inp_idmap *h);

/* Grow *p (elements of size sz, capacity *cap) to hold at least n; new elements are zeroed. */
int ff_inp_grow(void *p, int *cap, int n, size_t sz, ff_ctx *ctx);
/* Grow *p, an array kept beside another whose capacity went from old to n elements, to n. */
int ff_inp_grow_beside(void *p, int old, int n, size_t sz, ff_ctx *ctx);

/* A list of (node, dof) values in which a repeated key replaces the earlier value in place. */
typedef struct ff_inp_dofs {
  int n, cap;
  ff_dof_value *v;
  ff_inp_idmap at; /* 3*node + dof -> index in v */
} ff_inp_dofs;

void ff_inp_dofs_free(ff_inp_dofs *l);
int ff_inp_dofs_set(ff_inp_dofs *l, int node, int dof, double value, ff_ctx *ctx);
void ff_inp_dofs_clear(ff_inp_dofs *l);
int ff_inp_dofs_copy(ff_inp_dofs *dst, const ff_inp_dofs *src, ff_ctx *ctx);

/* ---------------------------------------------------------------------------------------------
 * The reading state. */
enum { FF_INP_MAXPARAM = 16 };

typedef struct ff_inp_param {
  char *key;   /* upper case, inner blanks collapsed */
  char *value; /* trimmed, NULL for a flag */
  int used;
} ff_inp_param;

typedef struct ff_inp_keyword {
  char *name; /* upper case without '*', inner blanks collapsed: "SOLID SECTION" */
  int line;
  int np;
  ff_inp_param p[FF_INP_MAXPARAM];
} ff_inp_keyword;

typedef struct ff_inp_field {
  char *s;  /* trimmed text */
  int line; /* line it came from */
} ff_inp_field;

/* Per-material reading state beside ff_material. */
typedef struct ff_inp_mat_info {
  int line;       /* *MATERIAL line */
  int solid_line; /* line of the card that gave the solid law, 0 if none */
  int rod_line;   /* line of the card that gave the rod law, 0 if none */
  int rod_implicit; /* 1: the rod law came from *ELASTIC and an explicit *FOOTFE ROD LAW may replace it */
} ff_inp_mat_info;

typedef struct ff_inp_reader {
  const char *path;
  ff_ctx *ctx;
  ff_model *m;
  char *buf;     /* the whole deck, NUL-terminated (ff_inp_load) */
  char *cur;     /* next unread character of buf */
  int lineno;    /* number of the last line read */
  char *pending; /* a significant line read ahead, or NULL */
  int pending_line;
  int eof;
  char *kwbuf;   /* copy of the current keyword line(s) that kw points into */
  size_t kwcap;
  ff_inp_keyword kw;
  ff_inp_field *fld;    /* fields of the current data record */
  int nfld, capfld;
  /* capacities of the model's growing arrays */
  int cap_node, cap_hex, cap_rod, cap_mat, cap_nset, cap_elset, cap_step;
  int *cap_nset_item, *cap_elset_item;
  int *hex_line, *rod_line; /* line of each element's definition */
  unsigned char *member; /* marks of the set *NSET / *ELSET extends (inp_model.c) */
  char *where;   /* "<file>:<line>" for ff_params.where (ff_inp_where) */
  size_t cap_where;
  int cap_member;
  ff_inp_mat_info *mi;
  ff_inp_idmap node_at; /* node id -> index */
  ff_inp_idmap elem_at; /* element id -> 2*hex or 2*rod + 1 */
  int cur_mat;   /* material that *ELASTIC etc. apply to, -1 if none */
  int heading_line;
  int in_step;   /* 1 between *STEP and *END STEP */
  int step_line;
  int nsteps_seen;
  int have_static;
  int model_bc_line; /* line of the first model-level *BOUNDARY, 0 if none */
  ff_inp_dofs model_bc, cur_bc, cur_load;
  int cap_req;
} ff_inp_reader;

/* Record "<file>:<line>: message" as FF_ERR_INPUT (src, src_line: the footfe source that
 * raised it). */
int ff_inp_error(ff_inp_reader *r, int line, const char *src, int src_line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
#define FF_INP_FAIL(r, line, ...)                                     \
  do {                                                                \
    err = ff_inp_error((r), (line), __FILE__, __LINE__, __VA_ARGS__); \
    goto cleanup;                                                     \
  } while (0)

/* ---------------------------------------------------------------------------------------------
 * The lexer and field parsing (inp_lex.c). */

/* Read the deck at r->path into r->buf and check that it is text (module comment of inp_lex.c). */
int ff_inp_load(ff_inp_reader *r);
char *ff_inp_trim(char *s);
/* The next significant line (not blank, not a ** comment), trimmed, without consuming it; NULL
 * at the end. *line gets its number. */
char *ff_inp_peek(ff_inp_reader *r, int *line);
/* Consume the line ff_inp_peek returned. */
void ff_inp_take(ff_inp_reader *r);
int ff_inp_is_keyword(const char *s);
/* Parse the keyword line(s) at the read position into r->kw. */
int ff_inp_read_keyword(ff_inp_reader *r);
/* Parameter key of the current keyword (marked used), NULL if absent. */
ff_inp_param *ff_inp_kw_find(ff_inp_reader *r, const char *key);
/* A parameter that must carry a value; *value NULL (and no error) if absent and not required. */
int ff_inp_kw_value(ff_inp_reader *r, const char *key, int required, const char **value);
/* A flag parameter: absent -> 0, present without value -> 1. */
int ff_inp_kw_flag(ff_inp_reader *r, const char *key, int *on);
/* An optional integer parameter >= minv (*v unchanged if absent). */
int ff_inp_kw_int(ff_inp_reader *r, const char *key, int *v, int minv);
/* FF_ERR_INPUT naming the first parameter no handler asked for. */
int ff_inp_kw_check_used(ff_inp_reader *r);
/* The next data record into r->fld: *got = 1 if there is one, 0 if the next line is a keyword
 * or the end. With cont, a line ending with a comma continues on the next data line. */
int ff_inp_record(ff_inp_reader *r, int cont, int *got);
/* Field i of the record as a finite number / an integer / a positive id (what names it in the
 * message). */
int ff_inp_fld_double(ff_inp_reader *r, int i, const char *what, double *v);
int ff_inp_fld_int(ff_inp_reader *r, int i, const char *what, int *v);
int ff_inp_fld_id(ff_inp_reader *r, int i, const char *what, int *v);
/* 1 and *v if s is a whole int, 0 otherwise. */
int ff_inp_parse_int(const char *s, int *v);
/* FF_ERR_INPUT if a data line follows (a card that takes none). */
int ff_inp_no_data(ff_inp_reader *r);
/* "<file>:<line>" in r->where (valid until the next call), for ff_params.where. */
int ff_inp_where(ff_inp_reader *r, int line, const char **out);

/* ---------------------------------------------------------------------------------------------
 * Model data cards (inp_model.c). Each is called by the dispatch in inp_read.c, which has
 * already checked that the card stands before the first *STEP. */

/* Node index of the id in field i; FF_ERR_INPUT if not defined. */
int ff_inp_fld_node(ff_inp_reader *r, int i, const char *what, int *node);
/* Field i as a node id or a node set name: *nodes, *n the node indices (into the set, or one). */
int ff_inp_fld_nodes(ff_inp_reader *r, int i, int *one, const int **nodes, int *n);

int ff_inp_card_heading(ff_inp_reader *r);
int ff_inp_card_node(ff_inp_reader *r);
int ff_inp_card_element(ff_inp_reader *r);
int ff_inp_card_nset(ff_inp_reader *r);
int ff_inp_card_elset(ff_inp_reader *r);
int ff_inp_card_material(ff_inp_reader *r);
int ff_inp_card_elastic(ff_inp_reader *r);
int ff_inp_card_hyperelastic(ff_inp_reader *r);
int ff_inp_card_solid_law(ff_inp_reader *r);
int ff_inp_card_rod_law(ff_inp_reader *r);
int ff_inp_card_solid_section(ff_inp_reader *r);
int ff_inp_card_section_controls(ff_inp_reader *r);
int ff_inp_card_rod_share(ff_inp_reader *r);
/* *BOUNDARY before the first *STEP (any position outside a step; it rejects those after one). */
int ff_inp_card_model_boundary(ff_inp_reader *r);

/* ---------------------------------------------------------------------------------------------
 * Step data cards (inp_step.c). The dispatch has checked that the card stands between *STEP and
 * *END STEP, except for *STEP and *END STEP themselves. */

/* *BOUNDARY's parameters (OP=, TYPE=) and its data lines into l. */
int ff_inp_boundary_params(ff_inp_reader *r, int *op_new);
int ff_inp_boundary_lines(ff_inp_reader *r, ff_inp_dofs *l, int op_new);

int ff_inp_card_step(ff_inp_reader *r);
int ff_inp_card_static(ff_inp_reader *r);
int ff_inp_card_step_boundary(ff_inp_reader *r);
int ff_inp_card_cload(ff_inp_reader *r);
int ff_inp_card_node_print(ff_inp_reader *r);
int ff_inp_card_el_print(ff_inp_reader *r);
int ff_inp_card_step_controls(ff_inp_reader *r);
int ff_inp_card_skip(ff_inp_reader *r);
int ff_inp_card_end_step(ff_inp_reader *r);

#endif
