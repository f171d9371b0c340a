/* CalculiX reads a deck written by ff_inp_write: a 1 x 1 x 2 mm column of two C3D8 elements of
 * *ELASTIC bone (E = 7300 MPa, nu = 0.3), bottom face held in z (and two nodes in x, y against
 * rigid motion), 100 N compression spread over the four top nodes, one linear step with a
 * *NODE PRINT of U and RF on the top nodes. ccx must exit 0 and its .dat must list the top nodes'
 * displacements: uniform uniaxial stress, which trilinear hexes represent exactly, so
 * uz = -F L / (E A) and ux = nu F x / (E A) (to 1e-5 relative: ccx prints 7 digits), and the
 * reactions of the top nodes equal the applied loads. Skipped (77) without ccx on PATH.
 * ctest-label: verification */
#define _POSIX_C_SOURCE 200809L
#include "footfe/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const double E = 7300.0, NU = 0.3, F = 100.0, L = 2.0;

static int build(ff_model *m, ff_ctx *ctx) {
  int err = FF_OK;
  m->nnode = 12;
  FF_CALLOC(ctx, m->x, 36);
  FF_CALLOC(ctx, m->node_id, 12);
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 4; j++) {
      int i = 4 * k + j;
      m->x[3 * i] = (j == 1 || j == 2) ? 1.0 : 0.0;
      m->x[3 * i + 1] = (j >= 2) ? 1.0 : 0.0;
      m->x[3 * i + 2] = k;
      m->node_id[i] = 10 * (k + 1) + j + 1; /* ids 11-14, 21-24, 31-34 */
    }
  m->nhex = 2;
  FF_CALLOC(ctx, m->hex, 16);
  FF_CALLOC(ctx, m->hex_id, 2);
  FF_CALLOC(ctx, m->hex_mat, 2);
  FF_CALLOC(ctx, m->hex_form, 2);
  for (int e = 0; e < 2; e++) {
    for (int j = 0; j < 4; j++) {
      m->hex[8 * e + j] = 4 * e + j;
      m->hex[8 * e + 4 + j] = 4 * (e + 1) + j;
    }
    m->hex_id[e] = 100 + e;
  }
  m->nmat = 1;
  FF_CALLOC(ctx, m->mat, 1);
  FF_TRY(ff_strdup("BONE", &m->mat[0].name, ctx));
  m->mat[0].rod_scale = 1.0;
  ff_params p = {0};
  p.where = "test";
  FF_TRY(ff_params_set(&p, "E", E, ctx));
  FF_TRY(ff_params_set(&p, "nu", NU, ctx));
  m->mat[0].solid = ff_solid_find("svk");
  FF_CHECK(ctx, m->mat[0].solid, FF_ERR_INTERNAL, "no svk law");
  FF_CALLOC(ctx, m->mat[0].solid_params, m->mat[0].solid->param_size);
  FF_TRY(m->mat[0].solid->create(&p, m->mat[0].solid_params, ctx));
  m->nnset = 1;
  FF_CALLOC(ctx, m->nset, 1);
  FF_TRY(ff_strdup("TOP", &m->nset[0].name, ctx));
  m->nset[0].n = 4;
  FF_CALLOC(ctx, m->nset[0].item, 4);
  for (int j = 0; j < 4; j++) m->nset[0].item[j] = 8 + j;
  m->nelset = 1;
  FF_CALLOC(ctx, m->elset, 1);
  FF_TRY(ff_strdup("COLUMN", &m->elset[0].name, ctx));
  m->elset[0].n = 2;
  FF_CALLOC(ctx, m->elset[0].item, 2);
  m->elset[0].item[1] = 1;
  m->nstep = 1;
  FF_CALLOC(ctx, m->step, 1);
  ff_step *s = &m->step[0];
  FF_TRY(ff_strdup("Step-1", &s->name, ctx));
  s->dt0 = s->period = s->dtmax = 1.0;
  s->dtmin = 1e-5;
  s->max_inc = 100;
  s->max_iter = 25;
  s->nbc = 7;
  FF_CALLOC(ctx, s->bc, 7);
  for (int j = 0; j < 4; j++) s->bc[j] = (ff_dof_value){j, 2, 0.0};
  s->bc[4] = (ff_dof_value){0, 0, 0.0};
  s->bc[5] = (ff_dof_value){0, 1, 0.0};
  s->bc[6] = (ff_dof_value){1, 1, 0.0};
  s->nload = 4;
  FF_CALLOC(ctx, s->load, 4);
  for (int j = 0; j < 4; j++) s->load[j] = (ff_dof_value){8 + j, 2, -F / 4.0};
  s->nreq = 1;
  FF_CALLOC(ctx, s->req, 1);
  s->req[0] = (ff_output_request){0, 0, FF_OUT_U | FF_OUT_RF, 1};
cleanup:
  return err;
}

/* Rows "id a b c" following the header line containing `title` in the .dat; returns rows read. */
static int read_block(const char *dat, const char *title, int *id, double (*v)[3], int max) {
  FILE *fp = fopen(dat, "r");
  if (!fp) return -1;
  char line[512];
  int n = 0, in = 0;
  while (fgets(line, sizeof(line), fp)) {
    if (!in) {
      in = strstr(line, title) != NULL;
      continue;
    }
    int k;
    double a, b, c;
    if (sscanf(line, "%d %lf %lf %lf", &k, &a, &b, &c) == 4) {
      if (n < max) {
        id[n] = k;
        v[n][0] = a;
        v[n][1] = b;
        v[n][2] = c;
      }
      n++;
    } else if (n > 0) {
      break;
    }
  }
  fclose(fp);
  return n;
}

int main(void) {
  if (!tu_have("ccx")) {
    printf("ccx (CalculiX) is not on PATH; skipping\n");
    return 77;
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_model m;
  ff_model_init(&m);
  char dir[64];
  if (build(&m, &ctx)) {
    fprintf(stderr, "build: %s\n", ctx.err_msg);
    return 1;
  }
  if (tu_mkdtemp(dir, sizeof(dir), "footfe_ccx")) {
    perror("mkdtemp");
    return 1;
  }
  char path[256], cmd[1024], dat[256];
  snprintf(path, sizeof(path), "%s/job.inp", dir);
  snprintf(dat, sizeof(dat), "%s/job.dat", dir);
  if (ff_inp_write(path, &m, &ctx)) {
    fprintf(stderr, "ff_inp_write: %s\n", ctx.err_msg);
    return 1;
  }
  snprintf(cmd, sizeof(cmd), "cd %s && OMP_NUM_THREADS=1 CCX_NPROC_STIFFNESS=1 ccx -i job > ccx.log 2>&1", dir);
  int rc = tu_run(cmd);
  CHECK(rc == 0, "ccx exited with status %d (see %s/ccx.log)", rc, dir);
  int id[8];
  double u[8][3], rf[8][3];
  int n = read_block(dat, "displacements (vx,vy,vz) for set TOP", id, u, 8);
  CHECK(n == 4, "%s: %d displacement rows for set TOP, expected 4", dat, n);
  double uz = -F * L / (E * 1.0), ux1 = NU * F / (E * 1.0);
  for (int i = 0; i < n && i < 4; i++) {
    int j = id[i] - 31; /* 0..3 */
    CHECK(j >= 0 && j < 4, "unexpected node %d", id[i]);
    if (j < 0 || j >= 4) continue;
    double x = (j == 1 || j == 2) ? 1.0 : 0.0;
    CHECK(fabs(u[i][2] - uz) <= 1e-5 * fabs(uz), "node %d: uz = %.7g, expected %.7g", id[i], u[i][2], uz);
    CHECK(fabs(u[i][0] - ux1 * x) <= 1e-5 * ux1, "node %d: ux = %.7g, expected %.7g", id[i], u[i][0], ux1 * x);
  }
  int nr = read_block(dat, "forces (fx,fy,fz) for set TOP", id, rf, 8);
  CHECK(nr == 4, "%s: %d force rows for set TOP, expected 4", dat, nr);
  for (int i = 0; i < nr && i < 4; i++)
    CHECK(fabs(rf[i][2] + F / 4.0) <= 1e-5 * F, "node %d: fz = %.7g, expected %.7g", id[i], rf[i][2], -F / 4.0);
  ff_model_free(&m);
  if (!fails) {
    if (tu_rmrf(dir) != 0) fprintf(stderr, "could not remove %s\n", dir);
  } else {
    fprintf(stderr, "%d check(s) failed; deck and ccx output kept in %s\n", fails, dir);
  }
  return fails ? 1 : 0;
}
