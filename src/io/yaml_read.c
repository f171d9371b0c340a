/* YAML reading helpers (see yaml_read.h): the one place footfe's YAML readers (foot_file.c,
 * case_file.c, tendons_file.c) turn libyaml's nodes into values and their problems into
 * "file:line:col" input errors. */
#include "io/yaml_read.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int ff_yaml_error(ff_yaml *y, const yaml_node_t *n, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  size_t line = n ? n->start_mark.line + 1 : 1, col = n ? n->start_mark.column + 1 : 1;
  return ff_error(y->ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s:%zu:%zu: %s", y->path, line, col, msg);
}

/* The parser's syntax error as FF_ERR_INPUT at its mark. */
static int syntax_error(const char *path, const yaml_parser_t *p, ff_ctx *ctx) {
  return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s:%zu:%zu: YAML syntax error: %s%s%s", path,
                  p->problem_mark.line + 1, p->problem_mark.column + 1, p->problem ? p->problem : "unknown",
                  p->context ? " " : "", p->context ? p->context : "");
}

int ff_yaml_open(ff_yaml *y, const char *path, yaml_node_t **root, ff_ctx *ctx) {
  int err = FF_OK, have_parser = 0;
  FILE *fp = NULL;
  yaml_parser_t parser;
  yaml_document_t next;
  memset(y, 0, sizeof(*y));
  y->path = path;
  y->ctx = ctx;
  *root = NULL;
  const char *slash = strrchr(path, '/');
  size_t nd = slash ? (size_t)(slash - path) : 0;
  FF_CALLOC(ctx, y->dir, nd + 2);
  memcpy(y->dir, path, nd);
  if (slash == path) strcpy(y->dir, "/");
  fp = fopen(path, "rb");
  FF_CHECK(ctx, fp != NULL, FF_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  FF_CHECK(ctx, yaml_parser_initialize(&parser), FF_ERR_MEMORY, "out of memory (YAML parser)");
  have_parser = 1;
  yaml_parser_set_input_file(&parser, fp);
  if (!yaml_parser_load(&parser, &y->doc)) FF_TRY(syntax_error(path, &parser, ctx));
  y->loaded = 1;
  *root = yaml_document_get_root_node(&y->doc);
  FF_CHECK(ctx, *root != NULL, FF_ERR_INPUT, "%s:1:1: expected a YAML map, found an empty file", path);
  /* One document per file: the rest of the stream is parsed too, so that a second document (or a
   * syntax error after the first) is an error rather than ignored. */
  if (!yaml_parser_load(&parser, &next)) FF_TRY(syntax_error(path, &parser, ctx));
  int second = yaml_document_get_root_node(&next) != NULL;
  yaml_mark_t at = next.start_mark;
  yaml_document_delete(&next);
  FF_CHECK(ctx, !second, FF_ERR_INPUT, "%s:%zu:%zu: a second YAML document (the file must hold one)", path, at.line + 1,
           at.column + 1);
cleanup:
  if (have_parser) yaml_parser_delete(&parser);
  if (fp) fclose(fp);
  return err;
}

void ff_yaml_close(ff_yaml *y) {
  if (!y) return;
  if (y->loaded) yaml_document_delete(&y->doc);
  free(y->dir);
  memset(y, 0, sizeof(*y));
}

static const char *type_name(const yaml_node_t *n) {
  if (!n) return "nothing";
  switch (n->type) {
    case YAML_SCALAR_NODE: return "a scalar";
    case YAML_SEQUENCE_NODE: return "a list";
    case YAML_MAPPING_NODE: return "a map";
    default: return "nothing";
  }
}

static const char *sval(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }

/* 1 if the scalar holds a NUL character: libyaml decodes the escape \0 of a double-quoted scalar
 * into one, where the C string of the value would silently end. */
static int has_nul(const yaml_node_t *n) { return strlen(sval(n)) != n->data.scalar.length; }

int ff_yaml_want(ff_yaml *y, const yaml_node_t *n, yaml_node_type_t t, const char *what) {
  if (n && n->type == t) {
    if (t == YAML_SCALAR_NODE && has_nul(n))
      return ff_yaml_error(y, n, "expected %s, found a value with a NUL character (\\0) in it", what);
    return FF_OK;
  }
  return ff_yaml_error(y, n, "expected %s, found %s", what, type_name(n));
}

int ff_yaml_string(ff_yaml *y, const yaml_node_t *n, const char *what, const char **out) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, n, YAML_SCALAR_NODE, what));
  if (!sval(n)[0]) FF_YAML_FAIL(y, n, "expected %s, found an empty value", what);
  *out = sval(n);
cleanup:
  return err;
}

int ff_yaml_double(ff_yaml *y, const yaml_node_t *n, const char *what, double *out) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, n, YAML_SCALAR_NODE, what));
  const char *s = sval(n);
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
    FF_YAML_FAIL(y, n, "expected %s (a number), found '%s'", what, s);
  *out = v;
cleanup:
  return err;
}

int ff_yaml_int(ff_yaml *y, const yaml_node_t *n, const char *what, int lo, int *out) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, n, YAML_SCALAR_NODE, what));
  const char *s = sval(n);
  char *end = NULL;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (end == s || *end != '\0' || (errno == ERANGE && v < 0) || v < lo)
    FF_YAML_FAIL(y, n, "expected %s (an integer >= %d), found '%s'", what, lo, s);
  if (errno == ERANGE || v > FF_YAML_INT_MAX)
    FF_YAML_FAIL(y, n, "expected %s of at most %d, found '%s'", what, FF_YAML_INT_MAX, s);
  *out = (int)v;
cleanup:
  return err;
}

int ff_yaml_bool(ff_yaml *y, const yaml_node_t *n, const char *what, int *out) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, n, YAML_SCALAR_NODE, what));
  const char *s = sval(n);
  if (!strcmp(s, "true") || !strcmp(s, "True") || !strcmp(s, "yes")) *out = 1;
  else if (!strcmp(s, "false") || !strcmp(s, "False") || !strcmp(s, "no")) *out = 0;
  else FF_YAML_FAIL(y, n, "expected %s (true or false), found '%s'", what, s);
cleanup:
  return err;
}

yaml_node_t *ff_yaml_node(ff_yaml *y, int id) { return yaml_document_get_node(&y->doc, id); }

int ff_yaml_len(const yaml_node_t *seq) { return (int)(seq->data.sequence.items.top - seq->data.sequence.items.start); }

yaml_node_t *ff_yaml_at(ff_yaml *y, const yaml_node_t *seq, int i) {
  return ff_yaml_node(y, seq->data.sequence.items.start[i]);
}

int ff_yaml_is(const yaml_node_t *n, const char *s) {
  return n && n->type == YAML_SCALAR_NODE && !has_nul(n) && !strcmp(sval(n), s);
}

int ff_yaml_vec(ff_yaml *y, const yaml_node_t *n, const char *what, int count, double *out) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, n, YAML_SEQUENCE_NODE, what));
  int k = ff_yaml_len(n);
  if (k != count) FF_YAML_FAIL(y, n, "expected %s as a list of %d numbers, found %d items", what, count, k);
  for (int i = 0; i < count; i++) FF_TRY(ff_yaml_double(y, ff_yaml_at(y, n, i), what, &out[i]));
cleanup:
  return err;
}

int ff_yaml_map(ff_yaml *y, const yaml_node_t *m, const char *what, const char *const *keys, yaml_node_t **val) {
  int err = FF_OK;
  FF_TRY(ff_yaml_want(y, m, YAML_MAPPING_NODE, what));
  int nk = 0;
  while (keys[nk]) val[nk++] = NULL;
  for (yaml_node_pair_t *p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++) {
    yaml_node_t *k = ff_yaml_node(y, p->key);
    if (!k || k->type != YAML_SCALAR_NODE) FF_YAML_FAIL(y, k, "expected a key name in %s, found %s", what, type_name(k));
    if (has_nul(k)) FF_YAML_FAIL(y, k, "expected a key name in %s, found one with a NUL character (\\0) in it", what);
    int i = 0;
    while (i < nk && strcmp(keys[i], sval(k))) i++;
    if (i == nk) {
      char list[768] = "";
      for (int j = 0; j < nk; j++) {
        strncat(list, j ? ", " : "", sizeof(list) - strlen(list) - 1);
        strncat(list, keys[j], sizeof(list) - strlen(list) - 1);
      }
      FF_YAML_FAIL(y, k, "unknown key '%s' in %s (expected one of: %s)", sval(k), what, list);
    }
    if (val[i]) FF_YAML_FAIL(y, k, "duplicate key '%s' in %s", sval(k), what);
    val[i] = ff_yaml_node(y, p->value);
  }
cleanup:
  return err;
}

int ff_yaml_required(ff_yaml *y, const yaml_node_t *m, const yaml_node_t *v, const char *key, const char *what) {
  if (v) return FF_OK;
  return ff_yaml_error(y, m, "missing key '%s' in %s", key, what);
}

int ff_yaml_resolve(ff_yaml *y, const char *file, char **out) {
  int err = FF_OK;
  if (file[0] == '/' || !y->dir[0]) return ff_strdup(file, out, y->ctx);
  size_t n = strlen(y->dir) + strlen(file) + 2;
  FF_CALLOC(y->ctx, *out, n);
  snprintf(*out, n, "%s/%s", y->dir, file);
cleanup:
  return err;
}
