/* The deck reader's model data cards: *HEADING, *NODE, *ELEMENT, *NSET and *ELSET, *MATERIAL with
 * *ELASTIC, *HYPERELASTIC, *FOOTFE LAW and *FOOTFE ROD LAW, *SOLID SECTION, *FOOTFE SECTION
 * CONTROLS, *FOOTFE ROD SHARE and *BOUNDARY before the first step (inp_private.h).
 *
 * Element indices: hexes and rods are read into separate blocks, so the final unified element
 * index (hex e -> e, rod r -> nhex + r, footfe/model.h) is known only at the end; element sets
 * hold the code 2*e (hex) or 2*r + 1 (rod) while reading and are converted when the deck ends
 * (inp_read.c). */
#include "io/inp_private.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * Sets. */

/* Index of set name, creating it if absent. */
static int set_get(ff_inp_reader *r, int elements, const char *name, int *index) {
  int err = FF_OK;
  ff_model *m = r->m;
  int i = elements ? ff_model_find_elset(m, name) : ff_model_find_nset(m, name);
  if (i < 0) {
    ff_set **sets = elements ? &m->elset : &m->nset;
    int *n = elements ? &m->nelset : &m->nnset;
    int *cap = elements ? &r->cap_elset : &r->cap_nset;
    int **icap = elements ? &r->cap_elset_item : &r->cap_nset_item;
    int oldcap = *cap;
    FF_TRY(ff_inp_grow(sets, cap, *n + 1, sizeof(ff_set), r->ctx));
    if (*cap != oldcap) FF_TRY(ff_inp_grow_beside(icap, oldcap, *cap, sizeof(int), r->ctx));
    i = *n;
    FF_TRY(ff_strdup(name, &(*sets)[i].name, r->ctx));
    (*icap)[i] = 0;
    (*n)++;
  }
  *index = i;
cleanup:
  return err;
}

static int set_add(ff_inp_reader *r, int elements, int s, int item) {
  int err = FF_OK;
  ff_set *set = elements ? &r->m->elset[s] : &r->m->nset[s];
  int *cap = elements ? &r->cap_elset_item[s] : &r->cap_nset_item[s];
  FF_TRY(ff_inp_grow(&set->item, cap, set->n + 1, sizeof(int), r->ctx));
  set->item[set->n++] = item;
cleanup:
  return err;
}

/* *NSET and *ELSET keep each member once, at its first mention, as they read: a set built of
 * copies of copies of a set would otherwise grow exponentially with the lines of the deck.
 * r->member marks the members of the set being extended (indexed by node index or element
 * code); it is all zero between cards. */
static int members_mark(ff_inp_reader *r, int elements, int s) {
  int err = FF_OK;
  const ff_model *m = r->m;
  int n = elements ? 2 * (m->nhex > m->nrod ? m->nhex : m->nrod) + 2 : m->nnode;
  FF_TRY(ff_inp_grow(&r->member, &r->cap_member, n, 1, r->ctx));
  const ff_set *set = elements ? &m->elset[s] : &m->nset[s];
  for (int k = 0; k < set->n; k++) r->member[set->item[k]] = 1;
cleanup:
  return err;
}

static void members_unmark(ff_inp_reader *r, int elements, int s) {
  const ff_set *set = elements ? &r->m->elset[s] : &r->m->nset[s];
  if (r->member)
    for (int k = 0; k < set->n; k++)
      if (set->item[k] < r->cap_member) r->member[set->item[k]] = 0;
}

static int member_add(ff_inp_reader *r, int elements, int s, int item) {
  if (r->member[item]) return FF_OK;
  r->member[item] = 1;
  return set_add(r, elements, s, item);
}

/* Node index of id (field i), FF_ERR_INPUT if not defined. */
int ff_inp_fld_node(ff_inp_reader *r, int i, const char *what, int *node) {
  int err = FF_OK;
  int id;
  FF_TRY(ff_inp_fld_id(r, i, what, &id));
  *node = ff_inp_idmap_get(&r->node_at, id);
  if (*node < 0) FF_INP_FAIL(r, r->fld[i].line, "*%s: node %d is not defined (nodes must be defined before they are used)", r->kw.name, id);
cleanup:
  return err;
}

/* A node reference that is either a node id or the name of a node set: fills nodes and n with
 * the node indices (pointing into the set, or at one). */
int ff_inp_fld_nodes(ff_inp_reader *r, int i, int *one, const int **nodes, int *n) {
  int err = FF_OK;
  int id;
  if (ff_inp_parse_int(r->fld[i].s, &id)) {
    FF_TRY(ff_inp_fld_node(r, i, "the node", one));
    *nodes = one;
    *n = 1;
  } else {
    if (r->fld[i].s[0] == '\0') FF_INP_FAIL(r, r->fld[i].line, "*%s: expected a node id or node set name in field %d", r->kw.name, i + 1);
    int s = ff_model_find_nset(r->m, r->fld[i].s);
    if (s < 0) FF_INP_FAIL(r, r->fld[i].line, "*%s: node set '%s' is not defined", r->kw.name, r->fld[i].s);
    *nodes = r->m->nset[s].item;
    *n = r->m->nset[s].n;
  }
cleanup:
  return err;
}

/* ---------------------------------------------------------------------------------------------
 * Model data cards. */

int ff_inp_card_heading(ff_inp_reader *r) {
  int err = FF_OK;
  int line;
  if (r->heading_line) FF_INP_FAIL(r, r->kw.line, "*HEADING given twice (first at line %d)", r->heading_line);
  r->heading_line = r->kw.line;
  /* Heading text is free text: keep the lines verbatim, commas included. */
  size_t len = 0;
  char *s;
  while ((s = ff_inp_peek(r, &line)) && !ff_inp_is_keyword(s)) {
    size_t k = strlen(s);
    char *q = realloc(r->m->heading, len + k + 2);
    FF_CHECK(r->ctx, q, FF_ERR_MEMORY, "out of memory");
    r->m->heading = q;
    if (len) q[len++] = '\n';
    memcpy(q + len, s, k + 1);
    len += k;
    ff_inp_take(r);
  }
  if (!r->m->heading) FF_TRY(ff_strdup("", &r->m->heading, r->ctx));
cleanup:
  return err;
}

int ff_inp_card_node(ff_inp_reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *nset;
  int s = -1, got;
  FF_TRY(ff_inp_kw_value(r, "NSET", 0, &nset));
  if (nset) FF_TRY(set_get(r, 0, nset, &s));
  for (;;) {
    FF_TRY(ff_inp_record(r, 0, &got));
    if (!got) break;
    if (r->nfld < 2 || r->nfld > 4)
      FF_INP_FAIL(r, r->fld[0].line, "*NODE: expected 'id, x, y, z', got %d fields", r->nfld);
    int id;
    double x[3] = {0, 0, 0};
    FF_TRY(ff_inp_fld_id(r, 0, "the node id", &id));
    for (int k = 1; k < r->nfld; k++) {
      if (r->fld[k].s[0] == '\0') continue; /* an empty coordinate is 0 */
      FF_TRY(ff_inp_fld_double(r, k, k == 1 ? "x" : k == 2 ? "y" : "z", &x[k - 1]));
    }
    if (ff_inp_idmap_get(&r->node_at, id) >= 0) FF_INP_FAIL(r, r->fld[0].line, "*NODE: node id %d defined twice", id);
    int c1 = r->cap_node;
    FF_TRY(ff_inp_grow(&m->node_id, &r->cap_node, m->nnode + 1, sizeof(int), r->ctx));
    if (r->cap_node != c1) {
      double *q = realloc(m->x, 3 * (size_t)r->cap_node * sizeof(double));
      FF_CHECK(r->ctx, q, FF_ERR_MEMORY, "out of memory (%d nodes)", r->cap_node);
      m->x = q;
    }
    memcpy(&m->x[3 * m->nnode], x, sizeof(x));
    m->node_id[m->nnode] = id;
    FF_TRY(ff_inp_idmap_put(&r->node_at, id, m->nnode, r->ctx));
    if (s >= 0) FF_TRY(set_add(r, 0, s, m->nnode));
    m->nnode++;
  }
cleanup:
  return err;
}

int ff_inp_card_element(ff_inp_reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *type, *elset;
  int s = -1, got;
  FF_TRY(ff_inp_kw_value(r, "TYPE", 1, &type));
  FF_TRY(ff_inp_kw_value(r, "ELSET", 0, &elset));
  int rod;
  if (ff_strcasecmp(type, "C3D8") == 0)
    rod = 0;
  else if (ff_strcasecmp(type, "T3D2") == 0)
    rod = 1;
  else
    FF_INP_FAIL(r, r->kw.line, "*ELEMENT: unsupported element type '%s'; expected TYPE=C3D8 or TYPE=T3D2", type);
  if (elset) FF_TRY(set_get(r, 1, elset, &s));
  int nn = rod ? 2 : 8;
  for (;;) {
    FF_TRY(ff_inp_record(r, 1, &got));
    if (!got) break;
    if (r->nfld != nn + 1)
      FF_INP_FAIL(r, r->fld[0].line, "*ELEMENT: expected an element id and %d node ids for %s, got %d fields", nn,
              rod ? "T3D2" : "C3D8", r->nfld);
    int id, conn[8];
    FF_TRY(ff_inp_fld_id(r, 0, "the element id", &id));
    for (int k = 0; k < nn; k++) FF_TRY(ff_inp_fld_node(r, k + 1, "a node id", &conn[k]));
    if (ff_inp_idmap_get(&r->elem_at, id) >= 0) FF_INP_FAIL(r, r->fld[0].line, "*ELEMENT: element id %d defined twice", id);
    if (!rod) {
      int c = r->cap_hex, e = m->nhex;
      FF_TRY(ff_inp_grow(&m->hex_id, &r->cap_hex, e + 1, sizeof(int), r->ctx));
      if (r->cap_hex != c) {
        FF_TRY(ff_inp_grow_beside(&m->hex, 8 * c, 8 * r->cap_hex, sizeof(int), r->ctx)); /* capacity in ints */
        FF_TRY(ff_inp_grow_beside(&m->hex_mat, c, r->cap_hex, sizeof(int), r->ctx));
        FF_TRY(ff_inp_grow_beside(&m->hex_form, c, r->cap_hex, sizeof(int), r->ctx));
        FF_TRY(ff_inp_grow_beside(&r->hex_line, c, r->cap_hex, sizeof(int), r->ctx));
      }
      memcpy(&m->hex[8 * e], conn, 8 * sizeof(int));
      m->hex_id[e] = id;
      m->hex_mat[e] = -1;
      m->hex_form[e] = FF_HEX_DEFAULT;
      r->hex_line[e] = r->fld[0].line;
      FF_TRY(ff_inp_idmap_put(&r->elem_at, id, 2 * e, r->ctx));
      if (s >= 0) FF_TRY(set_add(r, 1, s, 2 * e));
      m->nhex++;
    } else {
      int c = r->cap_rod, e = m->nrod;
      if (conn[0] == conn[1]) FF_INP_FAIL(r, r->fld[0].line, "*ELEMENT: T3D2 element %d has the same node at both ends", id);
      FF_TRY(ff_inp_grow(&m->rod_id, &r->cap_rod, e + 1, sizeof(int), r->ctx));
      if (r->cap_rod != c) {
        FF_TRY(ff_inp_grow_beside(&m->rod, 2 * c, 2 * r->cap_rod, sizeof(int), r->ctx)); /* capacity in ints */
        FF_TRY(ff_inp_grow_beside(&m->rod_mat, c, r->cap_rod, sizeof(int), r->ctx));
        FF_TRY(ff_inp_grow_beside(&m->rod_area, c, r->cap_rod, sizeof(double), r->ctx));
        FF_TRY(ff_inp_grow_beside(&m->rod_share, c, r->cap_rod, sizeof(double), r->ctx));
        FF_TRY(ff_inp_grow_beside(&r->rod_line, c, r->cap_rod, sizeof(int), r->ctx));
      }
      m->rod[2 * e] = conn[0];
      m->rod[2 * e + 1] = conn[1];
      m->rod_id[e] = id;
      m->rod_mat[e] = -1;
      m->rod_area[e] = 0.0;
      m->rod_share[e] = 1.0;
      r->rod_line[e] = r->fld[0].line;
      FF_TRY(ff_inp_idmap_put(&r->elem_at, id, 2 * e + 1, r->ctx));
      if (s >= 0) FF_TRY(set_add(r, 1, s, 2 * e + 1));
      m->nrod++;
    }
  }
cleanup:
  return err;
}

/* *NSET / *ELSET: members are ids or names of sets defined before; GENERATE gives
 * "first, last[, step]" ranges. */
static int card_set(ff_inp_reader *r, int elements) {
  int err = FF_OK;
  const char *name;
  int generate, got, s = -1;
  const char *what = elements ? "element" : "node";
  FF_TRY(ff_inp_kw_value(r, elements ? "ELSET" : "NSET", 1, &name));
  FF_TRY(ff_inp_kw_flag(r, "GENERATE", &generate));
  FF_TRY(set_get(r, elements, name, &s));
  FF_TRY(members_mark(r, elements, s));
  const ff_inp_idmap *at = elements ? &r->elem_at : &r->node_at;
  for (;;) {
    FF_TRY(ff_inp_record(r, !generate, &got));
    if (!got) break;
    if (generate) {
      if (r->nfld < 2 || r->nfld > 3)
        FF_INP_FAIL(r, r->fld[0].line, "*%s, GENERATE: expected 'first, last[, increment]', got %d fields", r->kw.name, r->nfld);
      int a, b, inc = 1;
      FF_TRY(ff_inp_fld_id(r, 0, "the first id", &a));
      FF_TRY(ff_inp_fld_id(r, 1, "the last id", &b));
      if (r->nfld == 3 && r->fld[2].s[0]) FF_TRY(ff_inp_fld_id(r, 2, "the increment", &inc));
      if (b < a) FF_INP_FAIL(r, r->fld[0].line, "*%s, GENERATE: expected last id >= first id, got %d < %d", r->kw.name, b, a);
      for (long id = a; id <= b; id += inc) {
        int v = ff_inp_idmap_get(at, (int)id);
        if (v < 0) FF_INP_FAIL(r, r->fld[0].line, "*%s, GENERATE: %s %ld in %d-%d is not defined", r->kw.name, what, id, a, b);
        FF_TRY(member_add(r, elements, s, v));
      }
      continue;
    }
    for (int k = 0; k < r->nfld; k++) {
      const ff_inp_field *f = &r->fld[k];
      int id;
      if (f->s[0] == '\0') FF_INP_FAIL(r, f->line, "*%s: empty member in field %d; expected an id or a set name", r->kw.name, k + 1);
      if (ff_inp_parse_int(f->s, &id)) {
        int v = id > 0 ? ff_inp_idmap_get(at, id) : -1;
        if (v < 0) FF_INP_FAIL(r, f->line, "*%s: %s %d is not defined", r->kw.name, what, id);
        FF_TRY(member_add(r, elements, s, v));
      } else {
        int t = elements ? ff_model_find_elset(r->m, f->s) : ff_model_find_nset(r->m, f->s);
        if (t < 0) FF_INP_FAIL(r, f->line, "*%s: '%s' is neither a %s id nor a defined %s set", r->kw.name, f->s, what, what);
        if (t == s) FF_INP_FAIL(r, f->line, "*%s: set '%s' cannot contain itself", r->kw.name, f->s);
        const ff_set *src = elements ? &r->m->elset[t] : &r->m->nset[t];
        for (int j = 0; j < src->n; j++) FF_TRY(member_add(r, elements, s, src->item[j]));
      }
    }
  }
cleanup:
  if (s >= 0) members_unmark(r, elements, s);
  return err;
}

int ff_inp_card_material(ff_inp_reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *name;
  FF_TRY(ff_inp_kw_value(r, "NAME", 1, &name));
  int prev = ff_model_find_material(m, name);
  if (prev >= 0) FF_INP_FAIL(r, r->kw.line, "*MATERIAL: material '%s' defined twice (first at line %d)", name, r->mi[prev].line);
  int c = r->cap_mat;
  FF_TRY(ff_inp_grow(&m->mat, &r->cap_mat, m->nmat + 1, sizeof(ff_material), r->ctx));
  if (r->cap_mat != c) FF_TRY(ff_inp_grow(&r->mi, &c, r->cap_mat, sizeof(ff_inp_mat_info), r->ctx));
  ff_material *mat = &m->mat[m->nmat];
  memset(mat, 0, sizeof(*mat));
  mat->rod_scale = 1.0;
  FF_TRY(ff_strdup(name, &mat->name, r->ctx));
  r->mi[m->nmat] = (ff_inp_mat_info){r->kw.line, 0, 0, 0};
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

static int current_material(ff_inp_reader *r, ff_material **mat) {
  int err = FF_OK;
  if (r->cur_mat < 0) FF_INP_FAIL(r, r->kw.line, "*%s must follow *MATERIAL, NAME=...", r->kw.name);
  *mat = &r->m->mat[r->cur_mat];
cleanup:
  return err;
}

/* The parameter block of a law (param_size bytes) filled by its create from p, with p->where
 * set to "<file>:<line>" so that the law's own range checks name the deck line. */
static int create_params(ff_inp_reader *r, int line, size_t param_size, int (*create)(const ff_params *, void *, ff_ctx *),
                         ff_params *p, void **out) {
  int err = FF_OK;
  const char *where;
  FF_TRY(ff_inp_where(r, line, &where));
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
static int set_solid(ff_inp_reader *r, ff_material *mat, const char *name, ff_params *p, int line) {
  int err = FF_OK;
  char list[512];
  ff_inp_mat_info *mi = &r->mi[mat - r->m->mat];
  if (mat->solid) FF_INP_FAIL(r, line, "*%s: material '%s' already has a solid law (from line %d)", r->kw.name, mat->name, mi->solid_line);
  const ff_solid_ops *ops = ff_solid_find(name);
  if (!ops) {
    law_names(0, list, sizeof(list));
    FF_INP_FAIL(r, line, "*%s: unknown solid law '%s'; expected one of: %s", r->kw.name, name, list);
  }
  FF_TRY(create_params(r, line, ops->param_size, ops->create, p, &mat->solid_params));
  mat->solid = ops;
  mi->solid_line = line;
cleanup:
  return err;
}

static int set_rod(ff_inp_reader *r, ff_material *mat, const char *name, ff_params *p, int line, int implicit) {
  int err = FF_OK;
  char list[512];
  void *blk = NULL;
  ff_inp_mat_info *mi = &r->mi[mat - r->m->mat];
  if (mat->rod && !mi->rod_implicit)
    FF_INP_FAIL(r, line, "*%s: material '%s' already has a rod law (from line %d)", r->kw.name, mat->name, mi->rod_line);
  if (mat->rod && implicit) return FF_OK; /* an explicit rod law wins over *ELASTIC's */
  const ff_rod_ops *ops = ff_rod_find(name);
  if (!ops) {
    law_names(1, list, sizeof(list));
    FF_INP_FAIL(r, line, "*%s: unknown rod law '%s'; expected one of: %s", r->kw.name, name, list);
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
static int constants_line(ff_inp_reader *r, int n, const char *const *names, double *v) {
  int err = FF_OK;
  int got;
  FF_TRY(ff_inp_record(r, 1, &got));
  if (!got) FF_INP_FAIL(r, r->kw.line, "*%s: expected a data line '%s, %s'", r->kw.name, names[0], names[1]);
  if (r->nfld != n)
    FF_INP_FAIL(r, r->fld[0].line, "*%s: expected %d values (%s, %s), got %d (temperature-dependent data is not supported)", r->kw.name, n,
            names[0], names[1], r->nfld);
  for (int k = 0; k < n; k++) FF_TRY(ff_inp_fld_double(r, k, names[k], &v[k]));
  FF_TRY(ff_inp_record(r, 1, &got));
  if (got) FF_INP_FAIL(r, r->fld[0].line, "*%s: expected one data line (temperature tables are not supported)", r->kw.name);
cleanup:
  return err;
}

int ff_inp_card_elastic(ff_inp_reader *r) {
  int err = FF_OK;
  ff_material *mat = NULL;
  const char *type;
  static const char *const names[] = {"E", "nu"};
  FF_TRY(current_material(r, &mat));
  FF_TRY(ff_inp_kw_value(r, "TYPE", 0, &type));
  if (type && ff_strcasecmp(type, "ISO") != 0) FF_INP_FAIL(r, r->kw.line, "*ELASTIC: TYPE=%s is not supported; expected TYPE=ISO", type);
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

int ff_inp_card_hyperelastic(ff_inp_reader *r) {
  int err = FF_OK;
  ff_material *mat = NULL;
  int neo;
  static const char *const names[] = {"C10", "D1"};
  FF_TRY(current_material(r, &mat));
  FF_TRY(ff_inp_kw_flag(r, "NEO HOOKE", &neo));
  if (!neo) {
    for (int i = 0; i < r->kw.np; i++)
      if (!r->kw.p[i].used) FF_INP_FAIL(r, r->kw.line, "*HYPERELASTIC, %s is not supported; expected *HYPERELASTIC, NEO HOOKE", r->kw.p[i].key);
    FF_INP_FAIL(r, r->kw.line, "*HYPERELASTIC: expected the parameter NEO HOOKE");
  }
  int n = 1;
  FF_TRY(ff_inp_kw_int(r, "N", &n, 1));
  if (n != 1) FF_INP_FAIL(r, r->kw.line, "*HYPERELASTIC: N=%d is not supported; expected N=1", n);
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
static int pairs(ff_inp_reader *r, ff_params *p, int *line) {
  int err = FF_OK;
  int got;
  const char *where;
  FF_TRY(ff_inp_where(r, r->kw.line, &where));
  p->where = where;
  *line = r->kw.line;
  int first = 1;
  for (;;) {
    FF_TRY(ff_inp_record(r, 1, &got));
    if (!got) break;
    if (first) *line = r->fld[0].line;
    first = 0;
    for (int k = 0; k < r->nfld; k++) {
      ff_inp_field *f = &r->fld[k];
      if (f->s[0] == '\0') continue;
      char *eq = strchr(f->s, '=');
      if (!eq) FF_INP_FAIL(r, f->line, "*%s: expected 'name=value' in field %d, got '%s'", r->kw.name, k + 1, f->s);
      *eq = '\0';
      char *name = ff_inp_trim(f->s);
      char *val = ff_inp_trim(eq + 1);
      char *end;
      errno = 0;
      double v = strtod(val, &end);
      if (name[0] == '\0') FF_INP_FAIL(r, f->line, "*%s: expected a parameter name before '=' in field %d", r->kw.name, k + 1);
      if (val[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(v))
        FF_INP_FAIL(r, f->line, "*%s: expected a number for parameter '%s', got '%s'", r->kw.name, name, val);
      FF_TRY(ff_inp_where(r, f->line, &where));
      p->where = where;
      FF_TRY(ff_params_set(p, name, v, r->ctx));
    }
  }
cleanup:
  p->where = NULL;
  return err;
}

static int card_footfe_law(ff_inp_reader *r, int rod) {
  int err = FF_OK;
  ff_material *mat = NULL;
  const char *name, *scale_s = NULL;
  double scale = 1.0;
  FF_TRY(current_material(r, &mat));
  FF_TRY(ff_inp_kw_value(r, "NAME", 1, &name));
  if (rod) {
    FF_TRY(ff_inp_kw_value(r, "SCALE", 0, &scale_s));
    if (scale_s) {
      char *end;
      scale = strtod(scale_s, &end);
      if (*end != '\0' || !(scale > 0.0) || !isfinite(scale))
        FF_INP_FAIL(r, r->kw.line, "*FOOTFE ROD LAW: expected a positive number for SCALE=, got '%s'", scale_s);
    }
  }
  int kwline = r->kw.line;
  char list[512];
  if (rod ? !ff_rod_find(name) : !ff_solid_find(name)) {
    law_names(rod, list, sizeof(list));
    FF_INP_FAIL(r, kwline, "*%s: unknown %s law '%s'; expected one of: %s", r->kw.name, rod ? "rod" : "solid", name, list);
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
static int kw_elset(ff_inp_reader *r, int *s) {
  int err = FF_OK;
  const char *name;
  FF_TRY(ff_inp_kw_value(r, "ELSET", 1, &name));
  *s = ff_model_find_elset(r->m, name);
  if (*s < 0) FF_INP_FAIL(r, r->kw.line, "*%s: element set '%s' is not defined", r->kw.name, name);
cleanup:
  return err;
}

int ff_inp_card_solid_section(ff_inp_reader *r) {
  int err = FF_OK;
  ff_model *m = r->m;
  const char *mname;
  int s, got;
  FF_TRY(kw_elset(r, &s));
  FF_TRY(ff_inp_kw_value(r, "MATERIAL", 1, &mname));
  int im = ff_model_find_material(m, mname);
  if (im < 0) FF_INP_FAIL(r, r->kw.line, "*SOLID SECTION: material '%s' is not defined (materials must be defined before their sections)", mname);
  const ff_material *mat = &m->mat[im];
  double area = 0.0;
  int have_area = 0;
  FF_TRY(ff_inp_record(r, 0, &got));
  if (got) {
    if (r->nfld > 1) FF_INP_FAIL(r, r->fld[0].line, "*SOLID SECTION: expected one value (the T3D2 cross-section area), got %d", r->nfld);
    if (r->fld[0].s[0]) {
      FF_TRY(ff_inp_fld_double(r, 0, "the cross-section area", &area));
      have_area = 1;
    }
    FF_TRY(ff_inp_record(r, 0, &got));
    if (got) FF_INP_FAIL(r, r->fld[0].line, "*SOLID SECTION: expected at most one data line");
  }
  const ff_set *set = &m->elset[s];
  for (int k = 0; k < set->n; k++) {
    int code = set->item[k], e = code >> 1;
    if ((code & 1) == 0) {
      if (!mat->solid)
        FF_INP_FAIL(r, r->kw.line, "*SOLID SECTION: material '%s' has no solid law for C3D8 element %d (expected *ELASTIC, *HYPERELASTIC or *FOOTFE LAW)",
                mname, m->hex_id[e]);
      if (m->hex_mat[e] >= 0) FF_INP_FAIL(r, r->kw.line, "*SOLID SECTION: element %d already has a section", m->hex_id[e]);
      m->hex_mat[e] = im;
    } else {
      if (!mat->rod)
        FF_INP_FAIL(r, r->kw.line, "*SOLID SECTION: material '%s' has no rod law for T3D2 element %d (expected *ELASTIC or *FOOTFE ROD LAW)",
                mname, m->rod_id[e]);
      if (!have_area)
        FF_INP_FAIL(r, r->kw.line, "*SOLID SECTION: expected a data line with the cross-section area of the T3D2 elements of set '%s'", set->name);
      if (!(area > 0.0)) FF_INP_FAIL(r, r->kw.line + 1, "*SOLID SECTION: expected a positive cross-section area, got %.17g", area);
      if (m->rod_mat[e] >= 0) FF_INP_FAIL(r, r->kw.line, "*SOLID SECTION: element %d already has a section", m->rod_id[e]);
      m->rod_mat[e] = im;
      m->rod_area[e] = area;
    }
  }
cleanup:
  return err;
}

/* *FOOTFE SECTION CONTROLS, ELSET=..., FORMULATION=FULL|DEFAULT: hex formulation (rods unaffected). */
int ff_inp_card_section_controls(ff_inp_reader *r) {
  int err = FF_OK;
  const char *form;
  int s;
  FF_TRY(kw_elset(r, &s));
  FF_TRY(ff_inp_kw_value(r, "FORMULATION", 1, &form));
  int f;
  if (ff_strcasecmp(form, "FULL") == 0)
    f = FF_HEX_FULL;
  else if (ff_strcasecmp(form, "DEFAULT") == 0)
    f = FF_HEX_DEFAULT;
  else
    FF_INP_FAIL(r, r->kw.line, "*FOOTFE SECTION CONTROLS: expected FORMULATION=FULL or FORMULATION=DEFAULT, got '%s'", form);
  const ff_set *set = &r->m->elset[s];
  for (int k = 0; k < set->n; k++)
    if ((set->item[k] & 1) == 0) r->m->hex_form[set->item[k] >> 1] = f;
cleanup:
  return err;
}

/* *FOOTFE ROD SHARE, ELSET=...  with a data line: the fraction of its bundle law each rod carries. */
int ff_inp_card_rod_share(ff_inp_reader *r) {
  int err = FF_OK;
  int s, got;
  double v;
  FF_TRY(kw_elset(r, &s));
  FF_TRY(ff_inp_record(r, 0, &got));
  if (!got || r->nfld != 1) FF_INP_FAIL(r, got ? r->fld[0].line : r->kw.line, "*FOOTFE ROD SHARE: expected one data line with the share (0 < share <= 1)");
  FF_TRY(ff_inp_fld_double(r, 0, "the share", &v));
  if (!(v > 0.0 && v <= 1.0)) FF_INP_FAIL(r, r->fld[0].line, "*FOOTFE ROD SHARE: expected 0 < share <= 1, got %.17g", v);
  FF_TRY(ff_inp_record(r, 0, &got));
  if (got) FF_INP_FAIL(r, r->fld[0].line, "*FOOTFE ROD SHARE: expected one data line");
  const ff_set *set = &r->m->elset[s];
  for (int k = 0; k < set->n; k++)
    if (set->item[k] & 1) r->m->rod_share[set->item[k] >> 1] = v;
cleanup:
  return err;
}


/* *BOUNDARY before the first step: the supports every step starts from (inp_step.c). */
int ff_inp_card_model_boundary(ff_inp_reader *r) {
  int err = FF_OK;
  int op_new;
  FF_TRY(ff_inp_boundary_params(r, &op_new));
  if (r->nsteps_seen) FF_INP_FAIL(r, r->kw.line, "*BOUNDARY after the first step must be inside *STEP ... *END STEP");
  if (op_new) FF_INP_FAIL(r, r->kw.line, "*BOUNDARY: OP=NEW is only allowed inside a step");
  if (!r->model_bc_line) r->model_bc_line = r->kw.line;
  FF_TRY(ff_inp_boundary_lines(r, &r->model_bc, op_new));
cleanup:
  return err;
}

/* Cards that one handler serves in two variants. */
int ff_inp_card_nset(ff_inp_reader *r) { return card_set(r, 0); }
int ff_inp_card_elset(ff_inp_reader *r) { return card_set(r, 1); }
int ff_inp_card_solid_law(ff_inp_reader *r) { return card_footfe_law(r, 0); }
int ff_inp_card_rod_law(ff_inp_reader *r) { return card_footfe_law(r, 1); }
