/* ff_pvd_write: a collection of three VTU files (one in a subdirectory, to check that names are
 * relative to the .pvd) at given times is written and checked with tests/vtk_check.py: the XML
 * must list the files with their timesteps (exactly, they are written with 17 digits) and VTK's
 * generic XML reader must load every file. Invalid input (a NaN time) is refused and leaves no file.
 * ctest-label: unit */
#define _POSIX_C_SOURCE 200809L
#include "test_io_vtu_common.h"

#include <sys/stat.h>
#include <unistd.h>

#include "ff_test_util.h"

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_result r;
  fixture_model(&m);
  fixture_result(&m, &r, &ctx);

  mkdir("test_io_vtu_pvd_dir", 0777);
  mkdir("test_io_vtu_pvd_dir/steps", 0777);
  const char *files[3] = {"steps/inc_0.vtu", "steps/inc_1.vtu", "steps/inc_2.vtu"};
  double times[3] = {0.1, 1.0 / 3.0, 1.0};
  for (int i = 0; i < 3; i++) {
    char path[256];
    snprintf(path, sizeof(path), "test_io_vtu_pvd_dir/%s", files[i]);
    r.time = times[i];
    if (ff_vtu_write(path, &m, &r, NULL, 0, &ctx)) TFAIL("ff_vtu_write: %s", ctx.err_msg);
  }
  const char *pvd = "test_io_vtu_pvd_dir/run.pvd";
  if (ff_pvd_write(pvd, 3, files, times, &ctx)) TFAIL("ff_pvd_write: %s", ctx.err_msg);

  double bad_t[1] = {NAN};
  const char *bad_pvd = "test_io_vtu_pvd_dir/bad.pvd";
  remove(bad_pvd);
  if (ff_pvd_write(bad_pvd, 1, files, bad_t, &ctx) != FF_ERR_INPUT) TFAIL("a NaN time was accepted");
  ff_error_clear(&ctx);
  if (tu_exists(bad_pvd)) TFAIL("%s written despite the error", bad_pvd);
  if (ff_pvd_write("no_such_dir_ffpvd/x.pvd", 3, files, times, &ctx) != FF_ERR_IO) TFAIL("missing directory not FF_ERR_IO");
  ff_error_clear(&ctx);

  const char *json = "test_io_vtu_pvd_dir/expected.json";
  char expected[512];
  snprintf(expected, sizeof(expected), "{\"npoints\": %d, \"files\": [\"%s\", \"%s\", \"%s\"], \"times\": [%.17g, %.17g, %.17g]}\n",
           m.nnode, files[0], files[1], files[2], times[0], times[1], times[2]);
  if (tu_write_text(json, expected)) TFAIL("cannot write %s", json);

  int rc = 0;
  const char *py = "/usr/bin/python3";
  if (access(py, X_OK) != 0) {
    fprintf(stderr, "skipped: %s not found\n", py);
    rc = 77;
  } else {
    char cmd[1024];
    snprintf(cmd, sizeof(cmd), "%s %s/tests/vtk_check.py pvd %s %s", py, FF_SOURCE_DIR, pvd, json);
    int code = tu_run(cmd);
    if (code == 77) rc = 77, fprintf(stderr, "skipped: VTK python module not available\n");
    else if (code != 0) rc = 1, fprintf(stderr, "%s: vtk_check.py rejected %s (exit %d)\n", __FILE__, pvd, code);
  }
  ff_result_free(&r);
  ff_model_free(&m);
  return rc;
}
