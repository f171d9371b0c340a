/* The context: first-error recording, logging and named parameters (see footfe/core.h). */
#include "footfe/core.h"

#include <ctype.h>
#include <malloc.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

void ff_ctx_init(ff_ctx *ctx) {
  memset(ctx, 0, sizeof(*ctx));
  ctx->verbosity = FF_LOG_INFO;
}

int ff_error(ff_ctx *ctx, int code, const char *src, int line, const char *fmt, ...) {
  char buf[sizeof(ctx->err_msg)];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  if (ctx->err_code == FF_OK) {
    ctx->err_code = code;
    memcpy(ctx->err_msg, buf, sizeof(buf));
    ctx->err_src = src;
    ctx->err_line = line;
  } else {
    ff_log(ctx, FF_LOG_DEBUG, "further error (%s:%d): %s", src, line, buf);
  }
  return code;
}

void ff_error_clear(ff_ctx *ctx) {
  ctx->err_code = FF_OK;
  ctx->err_msg[0] = '\0';
  ctx->err_src = NULL;
  ctx->err_line = 0;
}

void ff_log(ff_ctx *ctx, ff_log_level level, const char *fmt, ...) {
  if (!ctx || !ctx->log || level > ctx->verbosity) return;
  char buf[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  ctx->log(ctx->log_data, level, buf);
}

int ff_strcasecmp(const char *a, const char *b) {
  for (;; a++, b++) {
    int ca = tolower((unsigned char)*a), cb = tolower((unsigned char)*b);
    if (ca != cb) return ca - cb;
    if (ca == 0) return 0;
  }
}

int ff_strdup(const char *s, char **out, ff_ctx *ctx) {
  size_t n = strlen(s) + 1;
  *out = malloc(n);
  if (!*out) return ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (%zu bytes)", n);
  memcpy(*out, s, n);
  return FF_OK;
}

int ff_params_set(ff_params *p, const char *name, double value, ff_ctx *ctx) {
  const char *where = p->where ? p->where : "(parameters)";
  if (strlen(name) >= sizeof(p->item[0].name))
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: parameter name '%s' is too long", where, name);
  for (int i = 0; i < p->n; i++)
    if (ff_strcasecmp(p->item[i].name, name) == 0)
      return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: parameter '%s' given twice", where, name);
  if (p->n >= (int)(sizeof(p->item) / sizeof(p->item[0])))
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: too many parameters", where);
  strcpy(p->item[p->n].name, name);
  p->item[p->n].value = value;
  p->n++;
  return FF_OK;
}

int ff_params_find(const ff_params *p, const char *name, double *value) {
  for (int i = 0; i < p->n; i++)
    if (ff_strcasecmp(p->item[i].name, name) == 0) {
      *value = p->item[i].value;
      return 1;
    }
  return 0;
}

int ff_params_get(const ff_params *p, const char *name, double *value, ff_ctx *ctx) {
  if (ff_params_find(p, name, value)) return FF_OK;
  return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: missing parameter '%s'",
                  p->where ? p->where : "(parameters)", name);
}

int ff_params_check_known(const ff_params *p, const char *const *known, const char *law, ff_ctx *ctx) {
  for (int i = 0; i < p->n; i++) {
    int ok = 0;
    for (int k = 0; known[k]; k++)
      if (ff_strcasecmp(p->item[i].name, known[k]) == 0) ok = 1;
    if (!ok) {
      char list[512] = "";
      for (int k = 0; known[k]; k++) {
        strncat(list, k ? ", " : "", sizeof(list) - strlen(list) - 1);
        strncat(list, known[k], sizeof(list) - strlen(list) - 1);
      }
      return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s: unknown parameter '%s' for %s (expected: %s)",
                      p->where ? p->where : "(parameters)", p->item[i].name, law, list);
    }
  }
  return FF_OK;
}

/* Blocks of 1 MiB and up are placed on whole 2 MiB pages (aligned and rounded up) and advised
 * as huge: the memory is then faulted in a huge page at a time. On this project's 2-core VM a
 * first touch costs about 2.5 ms per MiB in 4 KiB pages and under 0.1 ms per MiB in huge pages,
 * which is most of what a first factorisation pays over a repeated one. At most 2 MiB of a block
 * goes unused. Where THP is off the advice is a no-op. */
#define FF_HUGE_PAGE ((size_t)2 << 20)
#define FF_HUGE_MIN ((size_t)1 << 20)

static void *alloc_huge(size_t size) {
  size_t r = (size + FF_HUGE_PAGE - 1) & ~(FF_HUGE_PAGE - 1);
  if (r < size) return NULL;
  void *p = aligned_alloc(FF_HUGE_PAGE, r);
#ifdef MADV_HUGEPAGE
  if (p) (void)madvise(p, r, MADV_HUGEPAGE); /* advice only: failure is harmless */
#endif
  return p;
}

void *ff_malloc(size_t size) { return size >= FF_HUGE_MIN ? alloc_huge(size) : malloc(size); }

void *ff_calloc(size_t n, size_t size) {
  if (size && n > SIZE_MAX / size) return NULL;
  size_t t = n * size;
  if (t < FF_HUGE_MIN) return calloc(n, size);
  void *p = alloc_huge(t);
  if (p) memset(p, 0, t);
  return p;
}

void *ff_realloc(void *p, size_t size) {
  if (!p) return ff_malloc(size);
  if (size < FF_HUGE_MIN) return realloc(p, size);
  size_t old = malloc_usable_size(p);
  if (old >= size && old - size < FF_HUGE_PAGE) return p;
  void *q = alloc_huge(size);
  if (!q) return NULL;
  memcpy(q, p, old < size ? old : size);
  free(p);
  return q;
}

double ff_wtime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

size_t ff_peak_rss(void) {
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return (size_t)ru.ru_maxrss * 1024u; /* Linux reports kilobytes */
}
