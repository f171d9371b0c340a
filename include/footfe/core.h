/* footfe core: the context object, error codes, logging and named parameters.
 *
 * Every fallible library function returns an int error code (FF_OK on success) and takes an
 * ff_ctx as its last argument. The context records the first error's message, source file and
 * line, and carries the log callback that the front end installs; the library never prints or
 * exits on its own. Units throughout footfe: mm, N, MPa (N/mm^2), s. */
#ifndef FOOTFE_CORE_H
#define FOOTFE_CORE_H

#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Error codes. The command-line exit codes follow from them (see ff_error_exit_code). */
enum {
  FF_OK = 0,
  FF_ERR_INPUT = 1,    /* malformed or inconsistent user input (file, line, what was expected) */
  FF_ERR_IO = 2,       /* a file could not be opened, read or written */
  FF_ERR_MEMORY = 3,   /* an allocation failed */
  FF_ERR_NUMERIC = 4,  /* a numerical failure the caller may recover from (singular, NaN, det F <= 0) */
  FF_ERR_INTERNAL = 5  /* a broken invariant: a bug in footfe */
};

typedef enum { FF_LOG_ERROR = 0, FF_LOG_WARN = 1, FF_LOG_INFO = 2, FF_LOG_DEBUG = 3 } ff_log_level;

typedef void (*ff_log_fn)(void *data, ff_log_level level, const char *message);

typedef struct ff_ctx {
  ff_log_fn log;          /* log callback, NULL for silence */
  void *log_data;         /* passed to log */
  ff_log_level verbosity; /* messages above this level are dropped */
  int nthreads;           /* OpenMP threads for assembly; <= 0 means the runtime default */
  int err_code;           /* code of the first error recorded, FF_OK if none */
  char err_msg[2048];     /* its message */
  const char *err_src;    /* footfe source file that recorded it (for bug reports) */
  int err_line;           /* and its line */
} ff_ctx;

/* Initialise a context: silent, default threads, no error. */
void ff_ctx_init(ff_ctx *ctx);

/* Record an error (only the first one is kept, later ones are logged at debug level) and
 * return code, so that `return ff_error(ctx, FF_ERR_INPUT, ...)` reads naturally. */
int ff_error(ff_ctx *ctx, int code, const char *src, int line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
/* Forget a recorded error (after a recoverable failure was handled). */
void ff_error_clear(ff_ctx *ctx);

void ff_log(ff_ctx *ctx, ff_log_level level, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Error-handling macros. A function using them declares `int err = FF_OK;` and ends with a
 * `cleanup:` label that releases what it owns and returns err. */
#define FF_RAISE(ctx, code, ...)                                      \
  do {                                                                \
    err = ff_error((ctx), (code), __FILE__, __LINE__, __VA_ARGS__);   \
    goto cleanup;                                                     \
  } while (0)
#define FF_CHECK(ctx, cond, code, ...)                                \
  do {                                                                \
    if (!(cond)) FF_RAISE((ctx), (code), __VA_ARGS__);                \
  } while (0)
#define FF_TRY(expr)                                                  \
  do {                                                                \
    err = (expr);                                                     \
    if (err != FF_OK) goto cleanup;                                   \
  } while (0)
/* Allocate n zeroed elements into ptr, or raise FF_ERR_MEMORY. */
#define FF_CALLOC(ctx, ptr, n)                                                              \
  do {                                                                                      \
    size_t ff_n_ = (size_t)(n);                                                             \
    (ptr) = ff_calloc(ff_n_ ? ff_n_ : 1, sizeof(*(ptr)));                                   \
    FF_CHECK((ctx), (ptr) != NULL, FF_ERR_MEMORY, "out of memory (%zu bytes)", ff_n_ * sizeof(*(ptr))); \
  } while (0)

/* Named parameters "name = value", as read from a deck, a case file or a material file.
 * Names compare case-insensitively. */
typedef struct ff_param {
  char name[32];
  double value;
} ff_param;

typedef struct ff_params {
  int n;
  ff_param item[32];
  const char *where; /* "file:line" of the definition, for error messages */
} ff_params;

/* Append name=value; FF_ERR_INPUT if full or a duplicate. */
int ff_params_set(ff_params *p, const char *name, double value, ff_ctx *ctx);
/* Fetch a required parameter; FF_ERR_INPUT naming p->where if missing. */
int ff_params_get(const ff_params *p, const char *name, double *value, ff_ctx *ctx);
/* Fetch an optional parameter; returns 1 if present (value written), 0 if absent. */
int ff_params_find(const ff_params *p, const char *name, double *value);
/* FF_ERR_INPUT if p holds a name not in the NULL-terminated list `known`. */
int ff_params_check_known(const ff_params *p, const char *const *known, const char *law, ff_ctx *ctx);

/* Case-insensitive ASCII string compare (0 if equal). */
int ff_strcasecmp(const char *a, const char *b);
/* strdup that reports failure through ctx. */
int ff_strdup(const char *s, char **out, ff_ctx *ctx);

/* calloc, malloc and realloc that place a large block (1 MiB and up) on whole 2 MiB pages and
 * ask the kernel to back it with transparent huge pages (madvise MADV_HUGEPAGE; a no-op where
 * THP is off), so that a fresh block is faulted in 2 MiB at a time instead of 4 KiB (see
 * src/core/ctx.c for the measurements). Smaller blocks are plain calloc/malloc/realloc. Free
 * with free(). */
void *ff_calloc(size_t n, size_t size);
void *ff_malloc(size_t size);
void *ff_realloc(void *p, size_t size);

/* Wall-clock seconds since an arbitrary origin, and peak resident memory in bytes. */
double ff_wtime(void);
size_t ff_peak_rss(void);

#ifdef __cplusplus
}
#endif
#endif
