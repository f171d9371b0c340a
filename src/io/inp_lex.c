/* The deck reader's lexer and field parsing (see inp_private.h for how the reader is split).
 *
 * The deck is read whole and checked to be text: a UTF-8 byte-order mark at the start is
 * skipped (editors on Windows write one), a NUL byte or any other control character than tab,
 * line feed and a carriage return before a line feed is an error naming its line and column.
 * Then it is cut into lines: a keyword line ("*NAME, PARAM=VALUE, FLAG") opens a card and the
 * data lines below it belong to that card; a data line is a record of comma-separated fields.
 * Blank lines and ** comments are skipped; every message names "<file>:<line>: ". */
#include "io/inp_private.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


int ff_inp_error(ff_inp_reader *r, int line, const char *src, int src_line, const char *fmt, ...) {
  char msg[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  return ff_error(r->ctx, FF_ERR_INPUT, src, src_line, "%s:%d: %s", r->path, line, msg);
}

char *ff_inp_trim(char *s) {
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
static char *raw_next(ff_inp_reader *r, int *line) {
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
    s = ff_inp_trim(s);
    if (s[0] == '\0') continue;
    if (s[0] == '*' && s[1] == '*') continue;
    *line = r->lineno;
    return s;
  }
  return NULL;
}

char *ff_inp_peek(ff_inp_reader *r, int *line) {
  if (!r->pending && !r->eof) {
    r->pending = raw_next(r, &r->pending_line);
    if (!r->pending) r->eof = 1;
  }
  *line = r->pending_line;
  return r->pending;
}

void ff_inp_take(ff_inp_reader *r) { r->pending = NULL; }

int ff_inp_is_keyword(const char *s) { return s[0] == '*' && s[1] != '*'; }

/* Parse the keyword line(s) at the read position into r->kw. A keyword line that ends with a
 * comma continues on the next line. */
int ff_inp_read_keyword(ff_inp_reader *r) {
  int err = FF_OK;
  int line;
  char *s = ff_inp_peek(r, &line);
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
    ff_inp_take(r);
    if (r->kwbuf[used - 1] != ',') break;
    s = ff_inp_peek(r, &line);
    if (!s || ff_inp_is_keyword(s)) break;
    len = strlen(s);
  }
  memset(&r->kw, 0, sizeof(r->kw));
  r->kw.line = first;
  char *p = r->kwbuf + 1;
  char *comma = strchr(p, ',');
  if (comma) *comma = '\0';
  r->kw.name = ff_inp_trim(p);
  normalize(r->kw.name);
  if (r->kw.name[0] == '\0') FF_INP_FAIL(r, first, "expected a keyword name after '*'");
  while (comma) {
    p = comma + 1;
    comma = strchr(p, ',');
    if (comma) *comma = '\0';
    char *item = ff_inp_trim(p);
    if (item[0] == '\0') continue; /* trailing comma */
    if (r->kw.np >= FF_INP_MAXPARAM) FF_INP_FAIL(r, first, "too many parameters on *%s", r->kw.name);
    ff_inp_param *kp = &r->kw.p[r->kw.np++];
    char *eq = strchr(item, '=');
    if (eq) {
      *eq = '\0';
      kp->value = ff_inp_trim(eq + 1);
      if (kp->value[0] == '\0') FF_INP_FAIL(r, first, "*%s: expected a value after '%s='", r->kw.name, ff_inp_trim(item));
    }
    kp->key = ff_inp_trim(item);
    normalize(kp->key);
    if (kp->key[0] == '\0') FF_INP_FAIL(r, first, "*%s: expected a parameter name before '='", r->kw.name);
    for (int i = 0; i < r->kw.np - 1; i++)
      if (strcmp(r->kw.p[i].key, kp->key) == 0) FF_INP_FAIL(r, first, "*%s: parameter %s given twice", r->kw.name, kp->key);
  }
cleanup:
  return err;
}

/* The value of parameter key (NULL if absent) and whether it is there at all. */
ff_inp_param *ff_inp_kw_find(ff_inp_reader *r, const char *key) {
  for (int i = 0; i < r->kw.np; i++)
    if (strcmp(r->kw.p[i].key, key) == 0) {
      r->kw.p[i].used = 1;
      return &r->kw.p[i];
    }
  return NULL;
}

/* A parameter that must carry a value; NULL (and no error) if absent. FF_ERR_INPUT if it is a flag. */
int ff_inp_kw_value(ff_inp_reader *r, const char *key, int required, const char **value) {
  int err = FF_OK;
  *value = NULL;
  ff_inp_param *p = ff_inp_kw_find(r, key);
  if (!p) {
    if (required) FF_INP_FAIL(r, r->kw.line, "*%s: expected parameter %s=", r->kw.name, key);
    return FF_OK;
  }
  if (!p->value) FF_INP_FAIL(r, r->kw.line, "*%s: expected a value for parameter %s (%s=...)", r->kw.name, key, key);
  *value = p->value;
cleanup:
  return err;
}

/* A flag parameter: absent -> 0, present without value -> 1. */
int ff_inp_kw_flag(ff_inp_reader *r, const char *key, int *on) {
  int err = FF_OK;
  ff_inp_param *p = ff_inp_kw_find(r, key);
  *on = p != NULL;
  if (p && p->value) FF_INP_FAIL(r, r->kw.line, "*%s: parameter %s takes no value", r->kw.name, key);
cleanup:
  return err;
}

int ff_inp_kw_check_used(ff_inp_reader *r) {
  int err = FF_OK;
  for (int i = 0; i < r->kw.np; i++)
    if (!r->kw.p[i].used) FF_INP_FAIL(r, r->kw.line, "*%s: unknown or unsupported parameter %s", r->kw.name, r->kw.p[i].key);
cleanup:
  return err;
}

/* Read the next data record into r->fld: 1 if there is one, 0 if the next line is a keyword or
 * the end. With cont, a line ending with a comma continues on the next data line. Empty fields
 * (",,") are kept as "", a trailing comma adds no field. */
int ff_inp_record(ff_inp_reader *r, int cont, int *got) {
  int err = FF_OK;
  int line;
  *got = 0;
  r->nfld = 0;
  char *s = ff_inp_peek(r, &line);
  if (!s || ff_inp_is_keyword(s)) return FF_OK;
  for (;;) {
    ff_inp_take(r);
    size_t len = strlen(s);
    int ends_comma = len > 0 && s[len - 1] == ',';
    if (ends_comma) s[len - 1] = '\0';
    char *p = s;
    for (;;) {
      char *comma = strchr(p, ',');
      if (comma) *comma = '\0';
      FF_TRY(ff_inp_grow(&r->fld, &r->capfld, r->nfld + 1, sizeof(*r->fld), r->ctx));
      r->fld[r->nfld++] = (ff_inp_field){ff_inp_trim(p), line};
      if (!comma) break;
      p = comma + 1;
    }
    if (!(cont && ends_comma)) break;
    s = ff_inp_peek(r, &line);
    if (!s || ff_inp_is_keyword(s)) break;
  }
  *got = 1;
cleanup:
  return err;
}

/* Fields: numbers and integers that must fill the whole field. */
int ff_inp_fld_double(ff_inp_reader *r, int i, const char *what, double *v) {
  int err = FF_OK;
  const ff_inp_field *f = &r->fld[i];
  char *end;
  errno = 0;
  *v = strtod(f->s, &end);
  if (f->s[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(*v))
    FF_INP_FAIL(r, f->line, "*%s: expected a number for %s (field %d), got '%s'", r->kw.name, what, i + 1, f->s);
cleanup:
  return err;
}

int ff_inp_parse_int(const char *s, int *v) {
  char *end;
  errno = 0;
  long x = strtol(s, &end, 10);
  if (s[0] == '\0' || *end != '\0' || errno == ERANGE || x < INT_MIN || x > INT_MAX) return 0;
  *v = (int)x;
  return 1;
}

int ff_inp_fld_int(ff_inp_reader *r, int i, const char *what, int *v) {
  int err = FF_OK;
  const ff_inp_field *f = &r->fld[i];
  if (!ff_inp_parse_int(f->s, v)) FF_INP_FAIL(r, f->line, "*%s: expected an integer for %s (field %d), got '%s'", r->kw.name, what, i + 1, f->s);
cleanup:
  return err;
}

int ff_inp_fld_id(ff_inp_reader *r, int i, const char *what, int *v) {
  int err = FF_OK;
  FF_TRY(ff_inp_fld_int(r, i, what, v));
  if (*v <= 0) FF_INP_FAIL(r, r->fld[i].line, "*%s: expected a positive id for %s (field %d), got %d", r->kw.name, what, i + 1, *v);
cleanup:
  return err;
}

int ff_inp_kw_int(ff_inp_reader *r, const char *key, int *v, int minv) {
  int err = FF_OK;
  const char *s;
  FF_TRY(ff_inp_kw_value(r, key, 0, &s));
  if (!s) return FF_OK;
  if (!ff_inp_parse_int(s, v) || *v < minv) FF_INP_FAIL(r, r->kw.line, "*%s: expected an integer >= %d for %s=, got '%s'", r->kw.name, minv, key, s);
cleanup:
  return err;
}

/* A card that takes no data lines. */
int ff_inp_no_data(ff_inp_reader *r) {
  int err = FF_OK;
  int line;
  char *s = ff_inp_peek(r, &line);
  if (s && !ff_inp_is_keyword(s)) FF_INP_FAIL(r, line, "*%s takes no data lines; expected a keyword line, got '%s'", r->kw.name, s);
cleanup:
  return err;
}


int ff_inp_where(ff_inp_reader *r, int line, const char **out) {
  int err = FF_OK;
  size_t n = strlen(r->path) + 24;
  if (n > r->cap_where) {
    char *q = realloc(r->where, n);
    FF_CHECK(r->ctx, q, FF_ERR_MEMORY, "out of memory");
    r->where = q;
    r->cap_where = n;
  }
  snprintf(r->where, r->cap_where, "%s:%d", r->path, line);
  *out = r->where;
cleanup:
  return err;
}

/* The first byte of buf[0..n) that is not text, or n: NUL and the C0 controls other than tab
 * and line feed, DEL, and a carriage return that does not end a line. */
static size_t first_non_text(const char *buf, size_t n) {
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)buf[i];
    if (c == '\t' || c == '\n') continue;
    if (c == '\r' && (i + 1 == n || buf[i + 1] == '\n')) continue;
    if (c < 0x20 || c == 0x7f) return i;
  }
  return n;
}

/* FF_ERR_INPUT naming the line and column of the byte at buf[at]. */
static int non_text_error(ff_inp_reader *r, const char *buf, size_t at) {
  int line = 1;
  size_t bol = 0;
  for (size_t i = 0; i < at; i++)
    if (buf[i] == '\n') {
      line++;
      bol = i + 1;
    }
  unsigned char c = (unsigned char)buf[at];
  const char *what = c == 0 ? "a NUL byte" : c == '\r' ? "a carriage return that does not end the line" : "a control character";
  return ff_inp_error(r, line, __FILE__, __LINE__, "%s (0x%02X) in column %zu; expected a text deck (tabs, line ends and printable characters)",
                      what, c, at - bol + 1);
}

static int slurp(const char *path, char **out, size_t *len, ff_ctx *ctx) {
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
      FF_CHECK(ctx, cap <= SIZE_MAX / 4, FF_ERR_MEMORY, "%s: file too large", path);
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
  *out = buf;
  *len = n;
  buf = NULL;
cleanup:
  if (fp) fclose(fp);
  free(buf);
  return err;
}

int ff_inp_load(ff_inp_reader *r) {
  int err = FF_OK;
  size_t n = 0;
  FF_TRY(slurp(r->path, &r->buf, &n, r->ctx));
  r->cur = r->buf;
  /* A UTF-8 byte-order mark is no character of the deck: skip it (line 1 stays line 1). */
  if (n >= 3 && memcmp(r->buf, "\xEF\xBB\xBF", 3) == 0) r->cur += 3;
  size_t bad = first_non_text(r->buf, n);
  if (bad < n) err = non_text_error(r, r->buf, bad);
cleanup:
  return err;
}
