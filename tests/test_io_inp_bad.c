/* The corpus of defective decks tests/decks/bad/<name>.inp, one defect each. The first line of each
 * file is "** expect: <line>: <substring>"; ff_inp_read must fail with FF_ERR_INPUT, its message
 * must begin with "<path>:<line>: " and contain the substring, and the model must be left empty.
 * A deck may start with a UTF-8 byte-order mark (text_bom_accepted.inp: the reader skips it and
 * stops at the defect after it), so the expect line is read after one.
 * ctest-label: unit */
#include "footfe/io.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

int main(void) {
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src || !src[0]) src = FF_SOURCE_DIR;
  char dir[4096];
  snprintf(dir, sizeof(dir), "%s/tests/decks/bad", src);
  DIR *d = opendir(dir);
  if (!d) {
    fprintf(stderr, "cannot open %s\n", dir);
    return 1;
  }
  char *names[512];
  int n = 0;
  struct dirent *de;
  while ((de = readdir(d)) && n < 512) {
    size_t len = strlen(de->d_name);
    if (len > 4 && strcmp(de->d_name + len - 4, ".inp") == 0) names[n++] = strdup(de->d_name);
  }
  closedir(d);
  qsort(names, (size_t)n, sizeof(names[0]), by_name);
  int fails = 0;
  if (n < 20) {
    fprintf(stderr, "%s: %d decks, expected at least 20\n", dir, n);
    fails++;
  }
  for (int i = 0; i < n; i++) {
    char path[8192], first[1024] = "", want[256];
    snprintf(path, sizeof(path), "%s/%s", dir, names[i]);
    FILE *fp = fopen(path, "r");
    if (!fp || !fgets(first, sizeof(first), fp)) {
      fprintf(stderr, "%s: cannot read\n", path);
      fails++;
      if (fp) fclose(fp);
      continue;
    }
    fclose(fp);
    first[strcspn(first, "\r\n")] = '\0';
    const char *head = strncmp(first, "\xEF\xBB\xBF", 3) == 0 ? first + 3 : first;
    int line = 0, off = 0;
    if (sscanf(head, "** expect: %d: %n", &line, &off) != 1 || off == 0 || line <= 0) {
      fprintf(stderr, "%s: first line '%s' is not '** expect: <line>: <substring>'\n", path, first);
      fails++;
      continue;
    }
    const char *sub = head + off;
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_model m;
    ff_model_init(&m);
    int err = ff_inp_read(path, &m, &ctx);
    snprintf(want, sizeof(want), ":%d: ", line);
    size_t plen = strlen(path);
    if (err != FF_ERR_INPUT) {
      fprintf(stderr, "%s: returned %d, expected FF_ERR_INPUT (%d); message: %s\n", names[i], err, FF_ERR_INPUT, ctx.err_msg);
      fails++;
    } else if (strncmp(ctx.err_msg, path, plen) != 0 || strncmp(ctx.err_msg + plen, want, strlen(want)) != 0) {
      fprintf(stderr, "%s: message does not begin with '%s%s': %s\n", names[i], path, want, ctx.err_msg);
      fails++;
    } else if (!strstr(ctx.err_msg, sub)) {
      fprintf(stderr, "%s: message lacks '%s': %s\n", names[i], sub, ctx.err_msg);
      fails++;
    }
    if (m.nnode || m.nhex || m.nmat || m.nstep || m.nnset) {
      fprintf(stderr, "%s: model not left empty after the error\n", names[i]);
      fails++;
    }
    ff_model_free(&m);
    free(names[i]);
  }
  if (fails) fprintf(stderr, "%d of %d bad decks failed\n", fails, n);
  return fails ? 1 : 0;
}
