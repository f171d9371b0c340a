/* Reading YAML documents with libyaml's document API, for footfe's own formats (model file,
 * tissue set, case files, tendon lines): typed getters that report every problem as
 * FF_ERR_INPUT "file:line:col: message" at the offending node (libyaml's marks, 1-based), and a
 * map reader that rejects unknown and duplicate keys, listing the keys expected. */
#ifndef FF_YAML_READ_H
#define FF_YAML_READ_H

#include <yaml.h>

#include "footfe/core.h"

typedef struct ff_yaml {
  const char *path;   /* the file, as given (not owned) */
  char *dir;          /* directory of path, for relative file names ("" if none) */
  yaml_document_t doc;
  int loaded;         /* 1 once doc holds a document (ff_yaml_close deletes it) */
  ff_ctx *ctx;
} ff_yaml;

/* The largest integer ff_yaml_int accepts (counts in the files: rods of a bundle, parts,
 * increments). */
enum { FF_YAML_INT_MAX = 1000000 };

/* Parse the file into y (FF_ERR_IO if it cannot be opened, FF_ERR_INPUT on a syntax error or an
 * empty document); *root gets the root node. ff_yaml_close frees y in any case. */
int ff_yaml_open(ff_yaml *y, const char *path, yaml_node_t **root, ff_ctx *ctx);
void ff_yaml_close(ff_yaml *y);

/* Record FF_ERR_INPUT "path:line:col: message" at node n (line 1 if n is NULL); returns it. */
int ff_yaml_error(ff_yaml *y, const yaml_node_t *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* ff_yaml_error into err, then goto cleanup (the FF_RAISE of a reader; see core.h). */
#define FF_YAML_FAIL(y, n, ...)               \
  do {                                        \
    err = ff_yaml_error((y), (n), __VA_ARGS__); \
    goto cleanup;                             \
  } while (0)

/* n must be of type t ("expected <what>, found a list" otherwise). */
int ff_yaml_want(ff_yaml *y, const yaml_node_t *n, yaml_node_type_t t, const char *what);
/* Scalars: a non-empty string, a finite number, an integer in [lo, FF_YAML_INT_MAX], a boolean
 * (true/false/yes/no). */
int ff_yaml_string(ff_yaml *y, const yaml_node_t *n, const char *what, const char **out);
int ff_yaml_double(ff_yaml *y, const yaml_node_t *n, const char *what, double *out);
int ff_yaml_int(ff_yaml *y, const yaml_node_t *n, const char *what, int lo, int *out);
int ff_yaml_bool(ff_yaml *y, const yaml_node_t *n, const char *what, int *out);
/* A list of exactly count numbers. */
int ff_yaml_vec(ff_yaml *y, const yaml_node_t *n, const char *what, int count, double *out);
/* 1 if n is the scalar s. */
int ff_yaml_is(const yaml_node_t *n, const char *s);

/* The node of an id (a sequence item, a pair's key or value). */
yaml_node_t *ff_yaml_node(ff_yaml *y, int id);
int ff_yaml_len(const yaml_node_t *seq);
yaml_node_t *ff_yaml_at(ff_yaml *y, const yaml_node_t *seq, int i);
/* The values of a map's keys into val[] (NULL where absent) in the order of keys[]
 * (NULL-terminated). Unknown keys (the message lists the expected ones), duplicate keys and keys
 * that are not scalars are errors. */
int ff_yaml_map(ff_yaml *y, const yaml_node_t *m, const char *what, const char *const *keys, yaml_node_t **val);
/* v must be present: "missing key '<key>' in <what>" at the map m otherwise. */
int ff_yaml_required(ff_yaml *y, const yaml_node_t *m, const yaml_node_t *v, const char *key, const char *what);
/* A file name resolved against the document's directory (absolute names kept); malloc'd. */
int ff_yaml_resolve(ff_yaml *y, const char *file, char **out);

#endif
