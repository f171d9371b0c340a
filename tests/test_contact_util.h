/* Helpers of the contact tests: a counting check, node sets, a rigid plane under a model, uniform pressure on a
 * box face, and a solve with the result allocated. Header-only, test use only. */
#ifndef FF_TEST_CONTACT_UTIL_H
#define FF_TEST_CONTACT_UTIL_H

#include "ff_test_model.h"

/* A check that reports (file:line and the message) and counts the failure; the test's main
 * returns fails ? 1 : 0, so that one run reports every failed check. */
static int fails = 0;
#define CHECK(cond, ...)                              \
  do {                                                \
    if (!(cond)) {                                    \
      fprintf(stderr, "%s:%d: ", __FILE__, __LINE__); \
      fprintf(stderr, __VA_ARGS__);                   \
      fputc('\n', stderr);                            \
      fails++;                                        \
    }                                                 \
  } while (0)

/* Add a node set of n nodes; returns its index. */
static inline int tc_nset(ff_model *m, const char *name, int n, const int *items) {
  m->nset = realloc(m->nset, sizeof(ff_set) * (size_t)(m->nnset + 1));
  ff_set *s = &m->nset[m->nnset];
  s->name = strdup(name);
  s->n = n;
  s->item = tm_alloc(sizeof(int) * (size_t)(n ? n : 1));
  memcpy(s->item, items, sizeof(int) * (size_t)n);
  return m->nnset++;
}

/* The nodes with coordinate `axis` equal to v (within 1e-9 mm) as a node set. */
static inline int tc_nset_plane(ff_model *m, const char *name, int axis, double v) {
  int *items = tm_alloc(sizeof(int) * (size_t)m->nnode), n = 0;
  for (int i = 0; i < m->nnode; i++)
    if (fabs(m->x[3 * i + axis] - v) < 1e-9) items[n++] = i;
  int k = tc_nset(m, name, n, items);
  free(items);
  return k;
}

/* A rigid plane through point with normal, touching node set nset, friction mu. */
static inline void tc_plane(ff_model *m, int nset, const double point[3], const double normal[3], double mu) {
  m->contact = realloc(m->contact, sizeof(ff_contact_plane) * (size_t)(m->ncontact + 1));
  ff_contact_plane *c = &m->contact[m->ncontact++];
  memset(c, 0, sizeof(*c));
  c->name = strdup("ground");
  c->nset = nset;
  memcpy(c->point, point, sizeof(c->point));
  memcpy(c->normal, normal, sizeof(c->normal));
  c->mu = mu;
  if (getenv("FF_TEST_KAPPA")) c->kappa = atof(getenv("FF_TEST_KAPPA"));
}

/* Uniform traction (force per area along dof `dof`, sign included) on the top face z = lz of a
 * structured box of nx*ny elements over lx*ly, as nodal forces by tributary area. */
static inline void tc_top_traction(ff_model *m, int step, int nx, int ny, int nz, double lx, double ly, int dof,
                                   double t) {
  double ax = lx / nx, ay = ly / ny;
  for (int j = 0; j <= ny; j++)
    for (int i = 0; i <= nx; i++) {
      double wx = (i == 0 || i == nx) ? 0.5 : 1.0, wy = (j == 0 || j == ny) ? 0.5 : 1.0;
      tm_load(m, step, tm_node(nx, ny, i, j, nz), dof, t * wx * wy * ax * ay);
    }
}

static inline void tc_progress(void *data, const ff_progress *p) {
  (void)data;
  printf("  inc %d load %.4f iter %2d %c residual %.3e energy %.3e ls %.2f %.2f s\n", p->increment, p->load_factor,
         p->iteration, p->tangent ? 'K' : 'q', p->residual, p->energy, p->line_search, p->elapsed);
}

/* Solve m (default options, quiet; progress lines with FF_TEST_VERBOSE=2); returns the solve's
 * stats in st, the state in r. */
static inline void tc_solve(ff_model *m, ff_result *r, ff_solve_stats *st, ff_solver_options *opt) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_solver_options o;
  if (!opt) {
    ff_solver_options_default(&o);
    opt = &o;
  }
  const char *verbose = getenv("FF_TEST_VERBOSE");
  if (verbose && atoi(verbose) >= 2) opt->progress = tc_progress;
  TM_OK(&ctx, ff_result_alloc(r, m, &ctx));
  TM_OK(&ctx, ff_solve(m, opt, r, st, &ctx));
}

#endif
