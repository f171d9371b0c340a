/* ff_outfile_* (the atomic writing every writer uses): a commit makes the file appear complete
 * under its name; an abort, a file that cannot be opened (missing directory), a full disk
 * (/dev/full swapped in as the stream) and a failed rename all return FF_ERR_IO (or nothing, for
 * abort), leave no temporary file and leave an existing target untouched. Then every writer
 * (VTU, nodes.csv, PVD) runs into a file-size limit (RLIMIT_FSIZE, a full disk as the process
 * sees it) and must fail the same way.
 * ctest-label: unit */
#define _POSIX_C_SOURCE 200809L
#include "test_io_vtu_common.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static int content_is(const char *path, const char *want) {
  char buf[256] = {0};
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  size_t n = fread(buf, 1, sizeof(buf) - 1, f);
  fclose(f);
  return n == strlen(want) && memcmp(buf, want, n) == 0;
}

static int write_text(const char *path, const char *s) {
  FILE *f = fopen(path, "wb");
  if (!f) return 1;
  fputs(s, f);
  return fclose(f) != 0;
}

int main(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_outfile f;
  char tmp[512];

  /* Commit. */
  const char *p = "test_io_csv_atomic.txt";
  remove(p);
  if (ff_outfile_open(&f, p, &ctx) != FF_OK) TFAIL("open: %s", ctx.err_msg);
  snprintf(tmp, sizeof(tmp), "%s.tmp-%ld", p, (long)getpid());
  if (strcmp(f.tmp_path, tmp) != 0) TFAIL("temporary name '%s', expected '%s'", f.tmp_path, tmp);
  fputs("new\n", (FILE *)f.fp);
  if (exists(p)) TFAIL("%s visible before commit", p);
  if (ff_outfile_commit(&f, &ctx) != FF_OK) TFAIL("commit: %s", ctx.err_msg);
  if (!content_is(p, "new\n")) TFAIL("%s: wrong content after commit", p);
  if (exists(tmp)) TFAIL("%s left after commit", tmp);
  if (f.fp || f.path || f.tmp_path) TFAIL("outfile not reset after commit");

  /* Abort keeps the old file. */
  if (ff_outfile_open(&f, p, &ctx) != FF_OK) TFAIL("open: %s", ctx.err_msg);
  fputs("half", (FILE *)f.fp);
  ff_outfile_abort(&f);
  ff_outfile_abort(&f); /* twice is harmless */
  if (!content_is(p, "new\n")) TFAIL("abort changed %s", p);
  if (exists(tmp)) TFAIL("%s left after abort", tmp);
  ff_outfile zero;
  memset(&zero, 0, sizeof(zero));
  ff_outfile_abort(&zero);

  /* Missing directory. */
  const char *bad = "no_such_dir_ffatomic/x.csv";
  if (ff_outfile_open(&f, bad, &ctx) != FF_ERR_IO) TFAIL("open in a missing directory is not FF_ERR_IO");
  if (f.fp || f.path || f.tmp_path) TFAIL("failed open left state behind");
  if (!strstr(ctx.err_msg, "no_such_dir_ffatomic")) TFAIL("message does not name the file: %s", ctx.err_msg);
  ff_error_clear(&ctx);
  ff_outfile_abort(&f);

  /* Full disk: ENOSPC appears at flush/close, after the writes "succeeded". */
  FILE *full = fopen("/dev/full", "wb");
  if (full) {
    if (ff_outfile_open(&f, p, &ctx) != FF_OK) TFAIL("open: %s", ctx.err_msg);
    fclose((FILE *)f.fp);
    remove(f.tmp_path);
    f.fp = full;
    for (int i = 0; i < 1000; i++) fprintf(full, "%d,%.17g\n", i, i / 7.0);
    if (ff_outfile_commit(&f, &ctx) != FF_ERR_IO) TFAIL("commit on a full disk is not FF_ERR_IO");
    ff_error_clear(&ctx);
    if (!content_is(p, "new\n")) TFAIL("failed commit changed %s", p);
    if (exists(tmp)) TFAIL("%s left after failed commit", tmp);
    /* The same for a small write that sits in the stdio buffer until the flush. */
    full = fopen("/dev/full", "wb");
    if (ff_outfile_open(&f, p, &ctx) != FF_OK) TFAIL("open: %s", ctx.err_msg);
    fclose((FILE *)f.fp);
    remove(f.tmp_path);
    f.fp = full;
    fputs("x", full);
    if (ff_outfile_commit(&f, &ctx) != FF_ERR_IO) TFAIL("buffered write to a full disk is not FF_ERR_IO");
    ff_error_clear(&ctx);
    if (!content_is(p, "new\n")) TFAIL("failed commit changed %s", p);
  }

  /* Rename failure: the target is a directory. */
  const char *d = "test_io_csv_atomic_dir";
  mkdir(d, 0777);
  char inner[256];
  snprintf(inner, sizeof(inner), "%s/keep", d);
  if (write_text(inner, "k")) TFAIL("cannot write %s", inner);
  if (ff_outfile_open(&f, d, &ctx) != FF_OK) TFAIL("open: %s", ctx.err_msg);
  snprintf(tmp, sizeof(tmp), "%s", f.tmp_path);
  fputs("data\n", (FILE *)f.fp);
  if (ff_outfile_commit(&f, &ctx) != FF_ERR_IO) TFAIL("rename onto a non-empty directory is not FF_ERR_IO");
  ff_error_clear(&ctx);
  if (exists(tmp)) TFAIL("%s left after failed rename", tmp);

  /* A writer through it: missing directory gives FF_ERR_IO and no file. */
  ff_model m;
  fixture_model(&m);
  if (ff_csv_write_nodes(bad, &m, NULL, &ctx) != FF_ERR_IO) TFAIL("ff_csv_write_nodes into a missing directory");
  ff_error_clear(&ctx);
  if (ff_csv_write_elements(bad, &m, NULL, &ctx) != FF_ERR_IO) TFAIL("ff_csv_write_elements into a missing directory");
  ff_error_clear(&ctx);
  if (exists(bad)) TFAIL("%s exists", bad);

  /* Every writer on a "full disk": RLIMIT_FSIZE makes writes past 1 KiB fail (EFBIG; SIGXFSZ
   * ignored), partway through the data as on a disk that fills up. Each must report FF_ERR_IO
   * and leave neither the target nor its temporary file. */
  ff_result r;
  fixture_result(&m, &r, &ctx);
  static double wide[13 * 400];
  ff_field big = {"big", 0, 400, 0, wide}; /* makes the VTU well over the limit */
  struct rlimit old_lim, lim;
  signal(SIGXFSZ, SIG_IGN);
  if (getrlimit(RLIMIT_FSIZE, &old_lim) == 0) {
    lim = old_lim;
    lim.rlim_cur = 1024;
    if (setrlimit(RLIMIT_FSIZE, &lim) == 0) {
      const char *names[4] = {"test_io_csv_atomic_full.vtu", "test_io_csv_atomic_full_nodes.csv",
                              "test_io_csv_atomic_full_el.csv", "test_io_csv_atomic_full.pvd"};
      const char *files[64];
      double times[64];
      for (int i = 0; i < 64; i++) files[i] = "a_rather_long_file_name_for_a_series_member_0000.vtu", times[i] = i;
      int rc[4];
      for (int i = 0; i < 4; i++) remove(names[i]); /* from an earlier run: a failure keeps them */
      rc[0] = ff_vtu_write(names[0], &m, &r, &big, 1, &ctx);
      ff_error_clear(&ctx);
      rc[1] = ff_csv_write_nodes(names[1], &m, &r, &ctx);
      ff_error_clear(&ctx);
      rc[2] = ff_csv_write_elements(names[2], &m, &r, &ctx);
      ff_error_clear(&ctx);
      rc[3] = ff_pvd_write(names[3], 64, files, times, &ctx);
      ff_error_clear(&ctx);
      setrlimit(RLIMIT_FSIZE, &old_lim);
      for (int i = 0; i < 4; i++) {
        if (i == 2) continue; /* elements.csv of the fixture is below 1 KiB and may succeed */
        if (rc[i] != FF_ERR_IO) TFAIL("%s on a full disk: %d, expected FF_ERR_IO", names[i], rc[i]);
        snprintf(tmp, sizeof(tmp), "%s.tmp-%ld", names[i], (long)getpid());
        if (exists(names[i]) || exists(tmp)) TFAIL("%s (or its temporary) exists after a failed write", names[i]);
      }
    }
  }
  signal(SIGXFSZ, SIG_DFL);
  ff_result_free(&r);
  ff_model_free(&m);
  return 0;
}
