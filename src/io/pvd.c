/* ParaView collection (.pvd) writer (see footfe/io.h and docs/output.md): one DataSet entry per
 * VTU file with its time as the timestep attribute, so ParaView animates a load history.
 * Times are written in the shortest of %.15g / %.17g that reads back exactly. */
#include "footfe/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void put_attr(FILE *fp, const char *s) {
  for (; *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", fp); break;
    case '<': fputs("&lt;", fp); break;
    case '>': fputs("&gt;", fp); break;
    case '"': fputs("&quot;", fp); break;
    case '\'': fputs("&apos;", fp); break;
    default: fputc(*s, fp);
    }
  }
}

int ff_pvd_write(const char *path, int n, const char *const *files, const double *times, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile of;
  memset(&of, 0, sizeof(of));
  FF_CHECK(ctx, n >= 0 && (n == 0 || (files && times)), FF_ERR_INTERNAL, "%s: ff_pvd_write: %d files but no list", path, n);
  for (int i = 0; i < n; i++) {
    FF_CHECK(ctx, files[i] && files[i][0], FF_ERR_INPUT, "%s: data set %d has no file name", path, i);
    FF_CHECK(ctx, isfinite(times[i]), FF_ERR_INPUT, "%s: data set %s has time %g (expected a finite number)",
             path, files[i], times[i]);
  }
  FF_TRY(ff_outfile_open(&of, path, ctx));
  FILE *fp = of.fp;
  fputs("<?xml version=\"1.0\"?>\n"
        "<!-- Written by footfe " FF_VERSION ". timestep: the time the writer was given for each data\n"
        "     set (see docs/output.md). Units: mm, N, MPa, s. -->\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n", fp);
  for (int i = 0; i < n; i++) {
    char t[40];
    snprintf(t, sizeof(t), "%.15g", times[i]);
    if (strtod(t, NULL) != times[i]) snprintf(t, sizeof(t), "%.17g", times[i]);
    fprintf(fp, "    <DataSet timestep=\"%s\" group=\"\" part=\"0\" file=\"", t);
    put_attr(fp, files[i]);
    fputs("\"/>\n", fp);
  }
  fputs("  </Collection>\n</VTKFile>\n", fp);
  FF_TRY(ff_outfile_commit(&of, ctx));
cleanup:
  if (err) ff_outfile_abort(&of);
  return err;
}
