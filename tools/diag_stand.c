/* diag_stand: why a static solve loses stability. Solves a deck like `footfe solve` and, at every
 * converged increment, factorises the consistent tangent at the converged state to count its
 * negative pivots (the inertia of K: a negative count at equilibrium means the state is
 * unstable under the dead loads). With --modes K it also computes the K lowest eigenpairs of the
 * pencil K phi = lambda D phi, D = diag(K) (scaling by each dof's own stiffness so that a soft
 * joint next to stiff bone is not hidden), by shifted subspace iteration (Bathe, Finite Element
 * Procedures, sec. 11.6): A = K - sigma D with sigma below the lowest eigenvalue is positive
 * definite, Y = A^-1 D X, Rayleigh-Ritz on span Y. For each mode it prints how every bone moves
 * as a rigid body (least-squares translation t and rotation w about the bone's centroid,
 * phi_i ~ t + w x (x_i - c)) and what share of the mode (D-norm) is on bone, cartilage/fat
 * nodes, so one sees which bone rocks or slides.
 *
 *   diag_stand DECK.inp [--modes K] [--from F] [--vtu PREFIX] [--hold SET:DOFS]... [--threads N]
 *
 * --from F: modes only at load factors >= F (inertia always). --vtu: write PREFIX_<inc>.vtu with
 * the modes as point fields. --hold REG_AJL:12 adds zero displacements on dofs 1 and 2 of the node
 * set to every step (an experiment without rewriting the deck). Development tool: it prints. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footfe/diag.h"
#include "footfe/footfe.h"
#include "footfe/io.h"
#include "footfe/runtime.h"
#include "footfe/solver.h"

typedef struct diag {
  int nmodes;
  double from;
  const char *vtu;
  int nthreads;
  int nbone;
  char **bone_name;
  int *node_bone; /* -1: not on a bone hex */
  ff_diag_assembler as;
  ff_csc K;          /* the tangent at the state analysed (values shifted while looking for a shift) */
  ff_diag_linsol ls;
  unsigned char *fixed;
  int last_step;
} diag;

static void logger(void *data, ff_log_level level, const char *msg) {
  (void)data;
  if (level <= FF_LOG_INFO) fprintf(stderr, "%s\n", msg);
}

static void progress(void *data, const ff_progress *p) {
  (void)data;
  fprintf(stderr, "  inc %3d load %.4f iter %2d residual %.3e ls %.2f %.1f s\n", p->increment, p->load_factor,
          p->iteration, p->residual, p->line_search, p->elapsed);
}

/* Cyclic Jacobi for a symmetric p x p matrix a (destroyed); eigenvalues in w, vectors in columns of v. */
static void jacobi(int p, double *a, double *w, double *v) {
  for (int i = 0; i < p * p; i++) v[i] = 0;
  for (int i = 0; i < p; i++) v[i * p + i] = 1;
  for (int sweep = 0; sweep < 100; sweep++) {
    double off = 0;
    for (int i = 0; i < p; i++)
      for (int j = i + 1; j < p; j++) off += a[i * p + j] * a[i * p + j];
    if (off < 1e-30) break;
    for (int i = 0; i < p; i++)
      for (int j = i + 1; j < p; j++) {
        double aij = a[i * p + j];
        if (fabs(aij) < 1e-300) continue;
        double th = (a[j * p + j] - a[i * p + i]) / (2 * aij);
        double t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < p; k++) {
          double aki = a[k * p + i], akj = a[k * p + j];
          a[k * p + i] = c * aki - s * akj;
          a[k * p + j] = s * aki + c * akj;
        }
        for (int k = 0; k < p; k++) {
          double aik = a[i * p + k], ajk = a[j * p + k];
          a[i * p + k] = c * aik - s * ajk;
          a[j * p + k] = s * aik + c * ajk;
        }
        for (int k = 0; k < p; k++) {
          double vki = v[k * p + i], vkj = v[k * p + j];
          v[k * p + i] = c * vki - s * vkj;
          v[k * p + j] = s * vki + c * vkj;
        }
      }
  }
  for (int i = 0; i < p; i++) w[i] = a[i * p + i];
}

/* Print the rigid motion of every bone in mode phi (normalised to max |phi_node| = 1). */
static void describe_mode(const diag *D, const ff_model *m, const double *u, const double *phi, const double *dk) {
  int nn = m->nnode;
  double mx = 0, eb = 0, es = 0;
  for (int v = 0; v < nn; v++) {
    double s = 0;
    for (int k = 0; k < 3; k++) s += phi[3 * v + k] * phi[3 * v + k];
    if (s > mx) mx = s;
    double e = 0;
    for (int k = 0; k < 3; k++) e += dk[3 * v + k] * phi[3 * v + k] * phi[3 * v + k];
    if (D->node_bone[v] >= 0) eb += e;
    else es += e;
  }
  mx = sqrt(mx);
  printf("    D-norm share: bone nodes %.2f, soft-tissue-only nodes %.2f; largest node motion normalised to 1\n",
         eb / (eb + es), es / (eb + es));
  for (int b = 0; b < D->nbone; b++) {
    double c[3] = {0, 0, 0}, t[3] = {0, 0, 0}, A[9] = {0}, rhs[3] = {0}, res = 0, amp = 0;
    int n = 0;
    for (int v = 0; v < nn; v++)
      if (D->node_bone[v] == b) {
        for (int k = 0; k < 3; k++) c[k] += m->x[3 * v + k] + u[3 * v + k], t[k] += phi[3 * v + k] / mx;
        n++;
      }
    if (!n) continue;
    for (int k = 0; k < 3; k++) c[k] /= n, t[k] /= n;
    for (int v = 0; v < nn; v++)
      if (D->node_bone[v] == b) {
        double r[3], d[3];
        for (int k = 0; k < 3; k++) r[k] = m->x[3 * v + k] + u[3 * v + k] - c[k], d[k] = phi[3 * v + k] / mx - t[k];
        double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) A[3 * i + j] += (i == j ? rr : 0) - r[i] * r[j];
        rhs[0] += r[1] * d[2] - r[2] * d[1];
        rhs[1] += r[2] * d[0] - r[0] * d[2];
        rhs[2] += r[0] * d[1] - r[1] * d[0];
      }
    /* Solve A w = rhs (3x3, Cramer). */
    double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
    double w[3] = {0, 0, 0};
    if (fabs(det) > 0)
      for (int k = 0; k < 3; k++) {
        double B[9];
        memcpy(B, A, sizeof(B));
        for (int i = 0; i < 3; i++) B[3 * i + k] = rhs[i];
        w[k] = (B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) + B[2] * (B[3] * B[7] - B[4] * B[6])) / det;
      }
    for (int v = 0; v < nn; v++)
      if (D->node_bone[v] == b) {
        double r[3], d[3], e = 0, a = 0;
        for (int k = 0; k < 3; k++) r[k] = m->x[3 * v + k] + u[3 * v + k] - c[k];
        double wr[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]};
        for (int k = 0; k < 3; k++) d[k] = phi[3 * v + k] / mx, e += pow(d[k] - t[k] - wr[k], 2), a += d[k] * d[k];
        res += e, amp += a;
      }
    double tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double rms = sqrt(amp / n);
    if (rms < 0.05) continue; /* bones that hardly move */
    printf("    %-22s rms %.2f  t (%6.3f %6.3f %6.3f) |t| %.3f  w (%7.4f %7.4f %7.4f) |w| %.4f /mm  rigid-fit residual "
           "%.0f%%  centroid (%.0f %.0f %.0f)\n",
           D->bone_name[b], rms, t[0], t[1], t[2], tn, w[0], w[1], w[2], wn, amp > 0 ? 100 * sqrt(res / amp) : 0, c[0],
           c[1], c[2]);
  }
}

static int analyse(void *data, const ff_model *m, const ff_result *r, int last_of_step) {
  diag *D = data;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int err = FF_OK, n = 3 * m->nnode;
  double *fint = NULL, *dk = NULL, *val0 = NULL, *X = NULL, *Y = NULL, *Z = NULL, *ar = NULL, *mr = NULL, *q = NULL,
         *lam = NULL, *tmp = NULL;
  if (!D->as) FF_TRY(ff_diag_assembler_create(m, &D->as, &ctx));
  if (D->last_step != r->step) {
    memset(D->fixed, 0, (size_t)n);
    const ff_step *s = &m->step[r->step];
    for (int i = 0; i < s->nbc; i++) D->fixed[3 * s->bc[i].node + s->bc[i].dof] = 1;
    D->last_step = r->step;
  }
  FF_CALLOC(&ctx, fint, n);
  ff_diag_state a = {.u = r->u, .nlgeom = m->step[r->step].nlgeom, .fixed = D->fixed, .diag_fixed = 0,
                     .nthreads = D->nthreads};
  FF_TRY(ff_diag_assemble(D->as, &a, &D->K, fint, NULL, &ctx));
  if (!D->ls) FF_TRY(ff_diag_linsol_create("cholmod", &D->K, &D->ls, &ctx));
  ff_diag_factor_info fi;
  FF_TRY(ff_diag_linsol_factor(D->ls, D->K.val, 0, &fi, &ctx));
  int st = fi.status, neg = st == FF_DIAG_FACTOR_INDEFINITE ? fi.neg_pivots : 0;
  double lf = r->time / (m->step[r->step].period > 0 ? m->step[r->step].period : 1);
  printf("increment %d load factor %.4f: %s, %d negative pivots\n", r->increment, lf,
         st == FF_DIAG_FACTOR_OK ? "positive definite" : st == FF_DIAG_FACTOR_SINGULAR ? "singular" : "indefinite", neg);
  fflush(stdout);
  if (D->nmodes <= 0 || lf < D->from) goto cleanup;

  /* Shifted subspace iteration on K phi = lambda D phi. */
  long nnz = D->K.colptr[n];
  FF_CALLOC(&ctx, val0, nnz);
  memcpy(val0, D->K.val, sizeof(double) * (size_t)nnz);
  FF_CALLOC(&ctx, dk, n);
  for (int j = 0; j < n; j++) dk[j] = D->fixed[j] ? 0 : val0[D->K.colptr[j + 1] - 1];
  double sigma = 0;
  if (st != FF_DIAG_FACTOR_OK) {
    for (sigma = -1e-7;; sigma *= 3) {
      for (int j = 0; j < n; j++) D->K.val[D->K.colptr[j + 1] - 1] = val0[D->K.colptr[j + 1] - 1] - sigma * dk[j];
      FF_TRY(ff_diag_linsol_factor(D->ls, D->K.val, 0, &fi, &ctx));
      if ((st = fi.status) == FF_DIAG_FACTOR_OK) break;
      if (sigma < -10) {
        printf("  no positive-definite shift found\n");
        goto cleanup;
      }
    }
  } else {
    sigma = -1e-9; /* already positive definite: a tiny shift keeps A = K */
  }
  int p = D->nmodes + 4;
  FF_CALLOC(&ctx, X, (size_t)n * p);
  FF_CALLOC(&ctx, Y, (size_t)n * p);
  FF_CALLOC(&ctx, Z, n);
  FF_CALLOC(&ctx, ar, p * p);
  FF_CALLOC(&ctx, mr, p * p);
  FF_CALLOC(&ctx, q, p * p);
  FF_CALLOC(&ctx, lam, p);
  FF_CALLOC(&ctx, tmp, p * p);
  unsigned long seed = 12345;
  for (long i = 0; i < (long)n * p; i++) {
    seed = seed * 6364136223846793005ul + 1442695040888963407ul;
    X[i] = D->fixed[i % n] ? 0 : (double)(seed >> 11) / 9007199254740992.0 - 0.5;
  }
  double lprev[64];
  int it;
  for (it = 0; it < 60; it++) {
    /* Y = A^-1 D X */
    for (int c = 0; c < p; c++) {
      for (int j = 0; j < n; j++) Z[j] = dk[j] * X[(size_t)c * n + j];
      FF_TRY(ff_diag_linsol_solve(D->ls, Z, Y + (size_t)c * n, &ctx));
      for (int j = 0; j < n; j++)
        if (D->fixed[j]) Y[(size_t)c * n + j] = 0;
    }
    /* Reduced matrices with K itself (val0): kr = Y' K Y, mr = Y' D Y. */
    double *sv = D->K.val;
    D->K.val = val0;
    for (int c = 0; c < p; c++) {
      ff_csc_mult(&D->K, Y + (size_t)c * n, Z);
      for (int d = 0; d < p; d++) {
        double s1 = 0, s2 = 0;
        for (int j = 0; j < n; j++) {
          if (D->fixed[j]) continue;
          s1 += Y[(size_t)d * n + j] * Z[j];
          s2 += Y[(size_t)d * n + j] * dk[j] * Y[(size_t)c * n + j];
        }
        ar[d * p + c] = s1, mr[d * p + c] = s2;
      }
    }
    D->K.val = sv;
    /* mr = L L'; C = L^-1 ar L^-T; eig; vectors L^-T q. */
    double L[64 * 64] = {0};
    for (int i = 0; i < p; i++)
      for (int j = 0; j <= i; j++) {
        double s = mr[i * p + j];
        for (int k = 0; k < j; k++) s -= L[i * p + k] * L[j * p + k];
        L[i * p + j] = i == j ? sqrt(fmax(s, 1e-300)) : s / L[j * p + j];
      }
    /* W = L^-1 ar (column by column), C = W L^-T = (L^-1 W')' */
    double W[64 * 64], C[64 * 64];
    for (int c = 0; c < p; c++)
      for (int i = 0; i < p; i++) {
        double s = ar[i * p + c];
        for (int k = 0; k < i; k++) s -= L[i * p + k] * W[k * p + c];
        W[i * p + c] = s / L[i * p + i];
      }
    for (int r2 = 0; r2 < p; r2++)
      for (int i = 0; i < p; i++) {
        double s = W[r2 * p + i];
        for (int k = 0; k < i; k++) s -= L[i * p + k] * C[r2 * p + k];
        C[r2 * p + i] = s / L[i * p + i];
      }
    for (int i = 0; i < p; i++)
      for (int j = 0; j < i; j++) C[i * p + j] = C[j * p + i] = 0.5 * (C[i * p + j] + C[j * p + i]);
    jacobi(p, C, lam, q);
    /* back-substitute L' g = q */
    double G[64 * 64];
    for (int c = 0; c < p; c++)
      for (int i = p - 1; i >= 0; i--) {
        double s = q[i * p + c];
        for (int k = i + 1; k < p; k++) s -= L[k * p + i] * G[k * p + c];
        G[i * p + c] = s / L[i * p + i];
      }
    /* sort ascending */
    int ord[64];
    for (int i = 0; i < p; i++) ord[i] = i;
    for (int i = 0; i < p; i++)
      for (int j = i + 1; j < p; j++)
        if (lam[ord[j]] < lam[ord[i]]) {
          int t = ord[i];
          ord[i] = ord[j];
          ord[j] = t;
        }
    for (int c = 0; c < p; c++) {
      double *x = X + (size_t)c * n;
      memset(x, 0, sizeof(double) * (size_t)n);
      for (int k = 0; k < p; k++) {
        double g = G[k * p + ord[c]];
        const double *y = Y + (size_t)k * n;
        for (int j = 0; j < n; j++) x[j] += g * y[j];
      }
    }
    double lsorted[64], change = 0;
    for (int i = 0; i < p; i++) lsorted[i] = lam[ord[i]];
    if (it > 0)
      for (int i = 0; i < D->nmodes; i++)
        change = fmax(change, fabs(lsorted[i] - lprev[i]) / fmax(fabs(lsorted[i]), 1e-12));
    memcpy(lprev, lsorted, sizeof(double) * (size_t)p);
    if (it > 2 && change < 1e-6) break;
  }
  printf("  %d subspace iterations (shift %.2e)\n", it, sigma);
  ff_field *fld = NULL;
  char (*names)[32] = NULL;
  if (D->vtu) {
    fld = calloc((size_t)D->nmodes, sizeof(*fld));
    names = calloc((size_t)D->nmodes, sizeof(*names));
  }
  for (int k = 0; k < D->nmodes; k++) {
    printf("  mode %d: lambda = %.4e (relative to diag K)\n", k + 1, lprev[k]);
    describe_mode(D, m, r->u, X + (size_t)k * n, dk);
    if (fld) {
      snprintf(names[k], 32, "mode_%d", k + 1);
      fld[k] = (ff_field){names[k], 0, 3, 0, X + (size_t)k * n};
    }
  }
  if (fld) {
    char path[1024];
    snprintf(path, sizeof(path), "%s_%03d.vtu", D->vtu, r->increment);
    if (ff_vtu_write(path, m, r, fld, D->nmodes, &ctx)) printf("  cannot write %s: %s\n", path, ctx.err_msg);
    free(fld);
    free(names);
  }
  fflush(stdout);
cleanup:
  if (err) fprintf(stderr, "diag_stand: %s\n", ctx.err_msg);
  free(fint);
  free(dk);
  free(val0);
  free(X);
  free(Y);
  free(Z);
  free(ar);
  free(mr);
  free(q);
  free(lam);
  free(tmp);
  (void)last_of_step;
  return err;
}

int main(int argc, char **argv) {
  ff_runtime_opts rt; /* a program of its own: tuned as the footfe program is (footfe/runtime.h) */
  ff_runtime_opts_default(&rt);
  ff_runtime_tune(&rt, NULL);
  diag D = {.nmodes = 0, .from = 0, .last_step = -1};
  const char *deck = NULL;
  const char *hold[16];
  int nhold = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--modes") && i + 1 < argc) D.nmodes = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--from") && i + 1 < argc) D.from = atof(argv[++i]);
    else if (!strcmp(argv[i], "--vtu") && i + 1 < argc) D.vtu = argv[++i];
    else if (!strcmp(argv[i], "--threads") && i + 1 < argc) D.nthreads = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--hold") && i + 1 < argc && nhold < 16) hold[nhold++] = argv[++i];
    else deck = argv[i];
  }
  if (!deck || D.nmodes > 40) {
    fprintf(stderr, "usage: diag_stand DECK.inp [--modes K<=40] [--from F] [--vtu PREFIX] [--hold SET:DOFS] [--threads N]\n");
    return 1;
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ctx.log = logger;
  ctx.verbosity = FF_LOG_INFO;
  ctx.nthreads = D.nthreads;
  ff_model m;
  ff_model_init(&m);
  if (ff_inp_read(deck, &m, &ctx)) {
    fprintf(stderr, "diag_stand: %s\n", ctx.err_msg);
    return 1;
  }
  for (int h = 0; h < nhold; h++) {
    char set[128];
    const char *colon = strchr(hold[h], ':');
    if (!colon) return fprintf(stderr, "diag_stand: --hold SET:DOFS\n"), 1;
    snprintf(set, sizeof(set), "%.*s", (int)(colon - hold[h]), hold[h]);
    int is = ff_model_find_nset(&m, set);
    if (is < 0) return fprintf(stderr, "diag_stand: no node set %s\n", set), 1;
    const ff_set *S = &m.nset[is];
    for (int s = 0; s < m.nstep; s++) {
      ff_step *st = &m.step[s];
      int nd = (int)strlen(colon + 1);
      ff_dof_value *bc = realloc(st->bc, sizeof(*bc) * (size_t)(st->nbc + nd * S->n));
      if (!bc) return 1;
      st->bc = bc;
      for (int k = 0; k < S->n; k++)
        for (const char *c = colon + 1; *c; c++) st->bc[st->nbc++] = (ff_dof_value){S->item[k], *c - '1', 0.0};
    }
    printf("held %s dofs %s on %d nodes\n", set, colon + 1, S->n);
  }
  /* Bones from the BONE_* element sets. */
  D.node_bone = malloc(sizeof(int) * (size_t)m.nnode);
  for (int v = 0; v < m.nnode; v++) D.node_bone[v] = -1;
  D.bone_name = calloc((size_t)m.nelset, sizeof(char *));
  for (int s = 0; s < m.nelset; s++) {
    if (strncmp(m.elset[s].name, "BONE_", 5) || !strcmp(m.elset[s].name, "BONE_ALL")) continue;
    D.bone_name[D.nbone] = m.elset[s].name + 5;
    for (int k = 0; k < m.elset[s].n; k++) {
      int e = m.elset[s].item[k];
      if (e >= m.nhex) continue;
      for (int a = 0; a < 8; a++) D.node_bone[m.hex[8 * e + a]] = D.nbone;
    }
    D.nbone++;
  }
  D.fixed = calloc((size_t)3 * m.nnode, 1);
  ff_result r = {0};
  ff_solve_stats st = {0};
  ff_solver_options opt;
  ff_solver_options_default(&opt);
  opt.nthreads = D.nthreads;
  opt.progress = getenv("DIAG_PROGRESS") ? progress : NULL;
  opt.increment_done = analyse;
  opt.increment_data = &D;
  if (ff_result_alloc(&r, &m, &ctx) || ff_solve(&m, &opt, &r, &st, &ctx)) {
    fprintf(stderr, "diag_stand: %s\n", ctx.err_msg);
    return 1;
  }
  printf("solve: %s (%s), %d increments, %d iterations, %.1f s; reached load factor %.4f\n",
         st.converged ? "converged" : "NOT converged", st.message, st.nincrements, st.niterations, st.t_total,
         st.nincrements ? st.inc[st.nincrements - 1].time : 0.0);
  double rz = 0, rh[2] = {0, 0};
  for (int v = 0; v < m.nnode; v++) rz += r.rf[3 * v + 2], rh[0] += r.rf[3 * v], rh[1] += r.rf[3 * v + 1];
  printf("reactions: sum rfx %.6g, rfy %.6g, rfz %.9g N\n", rh[0], rh[1], rz);
  int aj = ff_model_find_nset(&m, "REG_AJL");
  if (aj >= 0) {
    double ra[3] = {0, 0, 0};
    for (int k = 0; k < m.nset[aj].n; k++)
      for (int d = 0; d < 3; d++) ra[d] += r.rf[3 * m.nset[aj].item[k] + d];
    printf("reactions on REG_AJL: %.6g %.6g %.6g N\n", ra[0], ra[1], ra[2]);
  }
  ff_diag_linsol_destroy(&D.ls);
  ff_csc_free(&D.K);
  ff_diag_assembler_destroy(&D.as);
  ff_solve_stats_free(&st);
  ff_result_free(&r);
  ff_model_free(&m);
  free(D.node_bone);
  free(D.bone_name);
  free(D.fixed);
  return 0;
}
