/* tools/footgen is deterministic and meshes/ is up to date: re-running it into a temporary
 * directory reproduces every committed file (17 OBJ surfaces and foot.yaml) byte for byte.
 * ctest-label: unit
 * ctest-timeout: 60 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_geometry_obj.h"

static long read_all(const char *path, char **buf)
{
  FILE *fp = fopen(path, "rb");
  if (!fp) return -1;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  *buf = malloc((size_t)n + 1);
  if (fread(*buf, 1, (size_t)n, fp) != (size_t)n) n = -1;
  fclose(fp);
  return n;
}

int main(void)
{
  const char *src = getenv("FF_SOURCE_DIR");
  if (!src) src = FF_SOURCE_DIR;
  char tmpl[] = "/tmp/ff_footgen_XXXXXX";
  if (!mkdtemp(tmpl)) {
    printf("cannot create a temporary directory\n");
    return 1;
  }
  char cmd[8192];
  snprintf(cmd, sizeof(cmd), "'%s/footgen' '%s' > '%s/footgen.log' 2>&1", FF_BINARY_DIR, tmpl, tmpl);
  int rc = system(cmd);
  if (rc != 0) {
    printf("footgen failed (status %d): %s (log in %s/footgen.log)\n", rc, cmd, tmpl);
    return 1;
  }
  int fail = 0;
  for (int i = 0; i <= GEO_NBONE; i++) {
    char name[128], a[4300], b[4300];
    if (i < GEO_NBONE) snprintf(name, sizeof(name), "%s.obj", geo_bone_names[i]);
    else snprintf(name, sizeof(name), "foot.yaml");
    snprintf(a, sizeof(a), "%.4000s/meshes/%s", src, name);
    snprintf(b, sizeof(b), "%s/%s", tmpl, name);
    char *x = NULL, *y = NULL;
    long nx = read_all(a, &x), ny = read_all(b, &y);
    if (nx < 0 || ny < 0) {
      printf("cannot read %s or %s\n", a, b);
      fail = 1;
    } else if (nx != ny || memcmp(x, y, (size_t)nx) != 0) {
      long at = 0;
      while (at < nx && at < ny && x[at] == y[at]) at++;
      printf("%s differs from a fresh footgen run (first difference at byte %ld); re-run footgen meshes/\n", a, at);
      fail = 1;
    }
    free(x);
    free(y);
    remove(b);
  }
  snprintf(cmd, sizeof(cmd), "%s/footgen.log", tmpl);
  remove(cmd);
  rmdir(tmpl);
  return fail;
}
