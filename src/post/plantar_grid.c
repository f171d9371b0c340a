/* Plantar pressure on a grid of square sensors (see footfe/plantar.h; docs/plantar.md).
 *
 * A sensor reads the mean over its square of the pressure field the nodal pressures define on the
 * contact faces: the bilinear (isoparametric) interpolation p_h = sum_i p_i N_i. Each face is cut
 * into its four quarters (images of the reference quadrants; their sides are straight because a
 * bilinear map takes the lines xi = 0 and eta = 0 to segments), so that each quarter carries the
 * region label of its corner node and is itself a bilinear patch of the same field. A quarter is
 * clipped against every sensor square it overlaps (Sutherland-Hodgman), the clipped convex
 * polygon fanned into triangles and each triangle integrated by Radon's 7-point rule of degree 5,
 * with p_h evaluated through the inverse bilinear map (Newton). A constant or linear field in
 * (x, y) is reproduced by the bilinear interpolation and integrated exactly on any face; on a
 * parallelogram p_h is a quadratic in (x, y), also exact. Areas (coverage, labels) come from the
 * shoelace formula of the clipped polygons, exact. */
#include "footfe/plantar.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "post/plantar_private.h"

/* What each sensor accumulates: covered area, the integrals of p, x p, y p, tx, ty. */
enum { ACC_AREA = 0, ACC_P, ACC_XP, ACC_YP, ACC_TX, ACC_TY, NACC };
/* Fields carried by a quarter: pressure and the two traction components. */
enum { FLD_P = 0, FLD_TX, FLD_TY, NFLD };

/* Radon's 7-point degree-5 rule on a triangle (Stroud 1971, T2:5-1): barycentric coordinates of
 * the first two vertices and the weight (weights sum to 1). a = (6 -+ sqrt 15)/21,
 * w = (155 -+ sqrt 15)/1200, centre 9/40. */
#define RADON_A1 0.10128650732345633880
#define RADON_A2 0.47014206410511508977
#define RADON_W1 0.12593918054482715260
#define RADON_W2 0.13239415278850618074
static const double radon7[7][3] = {
    {1.0 / 3.0, 1.0 / 3.0, 0.225},
    {RADON_A1, RADON_A1, RADON_W1},
    {RADON_A1, 1.0 - 2.0 * RADON_A1, RADON_W1},
    {1.0 - 2.0 * RADON_A1, RADON_A1, RADON_W1},
    {RADON_A2, RADON_A2, RADON_W2},
    {RADON_A2, 1.0 - 2.0 * RADON_A2, RADON_W2},
    {1.0 - 2.0 * RADON_A2, RADON_A2, RADON_W2},
};

/* A bilinear patch: corners in order and the field values there. */
typedef struct quad4 {
  double x[4], y[4];
  double v[4][NFLD];
  int label;  /* region slot (nregion for "none") */
  int loaded; /* 1 if some field value is non-zero */
} quad4;

/* The sensor grid being filled. */
typedef struct grid_acc {
  double x0, y0, s;
  int nx, ny;
  int nlab;          /* nregion + 1: slot nregion collects unlabelled area */
  double *acc;       /* NACC * nsensor */
  double *lab_area;  /* nlab * nsensor */
} grid_acc;

void ff_plantar_opts_default(ff_plantar_opts *o) {
  o->pitch = 5.0;
  o->origin[0] = 0.0;
  o->origin[1] = 0.0;
  o->threshold = 0.01;
}

void ff_plantar_grid_init(ff_plantar_grid *g) { memset(g, 0, sizeof(*g)); }

void ff_plantar_grid_free(ff_plantar_grid *g) {
  if (!g) return;
  free(g->pressure);
  free(g->shear);
  free(g->moment);
  free(g->coverage);
  free(g->region);
  free(g->contact);
  for (int r = 0; r < g->nregion; r++) free(g->regions[r].name);
  free(g->regions);
  ff_plantar_grid_init(g);
}

/* ------------------------------------------------------------------------------------------ */
/* Input checks                                                                               */

static int check_nodes(const ff_plantar_contact *c, ff_ctx *ctx) {
  int err = FF_OK;
  for (int i = 0; i < c->nnode; i++) {
    const double x = c->xy[2 * i], y = c->xy[2 * i + 1], f = c->force[i], a = c->area[i];
    FF_CHECK(ctx, isfinite(x) && isfinite(y), FF_ERR_INPUT,
             "plantar contact: node %d: coordinates (%g, %g) are not finite numbers", i, x, y);
    FF_CHECK(ctx, isfinite(f), FF_ERR_INPUT, "plantar contact: node %d: normal force %g is not a finite number", i, f);
    FF_CHECK(ctx, f >= 0.0, FF_ERR_INPUT,
             "plantar contact: node %d: normal contact force %g N is negative (expected >= 0: the ground only pushes)", i, f);
    FF_CHECK(ctx, isfinite(a) && a >= 0.0, FF_ERR_INPUT,
             "plantar contact: node %d: tributary area %g mm^2 (expected a finite number >= 0)", i, a);
    FF_CHECK(ctx, f == 0.0 || a > 0.0, FF_ERR_INPUT,
             "plantar contact: node %d: force %g N on zero tributary area (pressure undefined)", i, f);
    if (c->traction)
      FF_CHECK(ctx, isfinite(c->traction[2 * i]) && isfinite(c->traction[2 * i + 1]), FF_ERR_INPUT,
               "plantar contact: node %d: tangential traction is not a finite number", i);
    if (c->region)
      FF_CHECK(ctx, c->region[i] >= -1 && c->region[i] < c->nregion, FF_ERR_INPUT,
               "plantar contact: node %d: region label %d out of range (expected -1 or 0..%d)", i,
               c->region[i], c->nregion - 1);
  }
cleanup:
  return err;
}

static int check_contact(const ff_plantar_contact *c, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, c != NULL, FF_ERR_INPUT, "plantar contact: no input (NULL)");
  FF_CHECK(ctx, c->nnode > 0 && c->nface > 0, FF_ERR_INPUT,
           "plantar contact: %d nodes and %d faces (expected at least one of each)", c->nnode, c->nface);
  FF_CHECK(ctx, c->xy && c->force && c->area && c->face, FF_ERR_INPUT,
           "plantar contact: xy, force, area and face are required (one is NULL)");
  FF_CHECK(ctx, c->nregion >= 0 && (c->nregion == 0 || c->region_names), FF_ERR_INPUT,
           "plantar contact: %d regions without region_names", c->nregion);
  for (int r = 0; r < c->nregion; r++)
    FF_CHECK(ctx, c->region_names[r] && c->region_names[r][0], FF_ERR_INPUT,
             "plantar contact: region %d has no name", r);
  for (int f = 0; f < c->nface; f++)
    for (int k = 0; k < 4; k++) {
      int n = c->face[4 * f + k];
      FF_CHECK(ctx, n >= 0 && n < c->nnode, FF_ERR_INPUT,
               "plantar contact: face %d corner %d: node index %d out of range (expected 0..%d)", f, k, n,
               c->nnode - 1);
    }
  FF_TRY(check_nodes(c, ctx));
cleanup:
  return err;
}

static int check_opts(const ff_plantar_opts *o, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, isfinite(o->pitch) && o->pitch > 0.0, FF_ERR_INPUT,
           "plantar grid: sensor pitch %g mm (expected a finite number > 0)", o->pitch);
  FF_CHECK(ctx, isfinite(o->origin[0]) && isfinite(o->origin[1]), FF_ERR_INPUT,
           "plantar grid: sensor origin is not finite");
  FF_CHECK(ctx, isfinite(o->threshold) && o->threshold >= 0.0, FF_ERR_INPUT,
           "plantar grid: contact threshold %g MPa (expected a finite number >= 0)", o->threshold);
cleanup:
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Faces and their quarters                                                                   */

/* 1 if the face's projection is usable: the Jacobians at its corners (cross products of the two
 * edges there; the bilinear Jacobian is affine in (xi, eta), so the corners bound it) share one
 * sign up to round-off and the face has area. A folded (non-convex) face has mixed signs. */
static int face_usable(const ff_plantar_contact *c, int f) {
  double jmin = DBL_MAX, jmax = -DBL_MAX, len2 = 0.0;
  for (int k = 0; k < 4; k++) {
    const double *p = c->xy + 2 * c->face[4 * f + k];
    const double *pn = c->xy + 2 * c->face[4 * f + (k + 1) % 4];
    const double *pp = c->xy + 2 * c->face[4 * f + (k + 3) % 4];
    double ax = pn[0] - p[0], ay = pn[1] - p[1], bx = pp[0] - p[0], by = pp[1] - p[1];
    double j = ax * by - ay * bx;
    if (j < jmin) jmin = j;
    if (j > jmax) jmax = j;
    len2 = fmax(len2, ax * ax + ay * ay);
  }
  double tol = 1e-9 * len2; /* a sliver thinner than 1e-9 of its length counts as zero area */
  if (jmax > tol) return jmin >= -1e-12 * jmax;
  if (jmin < -tol) return jmax <= -1e-12 * jmin;
  return 0;
}

/* The four quarters of face f: quarter q has corners P_q, mid(P_q, P_q+1), centre,
 * mid(P_q-1, P_q), in the face's own orientation, and node q's label. */
static void face_quarters(const ff_plantar_contact *c, const double *pn, int f, quad4 q[4]) {
  double cx[4], cy[4], cv[4][NFLD], mx = 0, my = 0, mv[NFLD] = {0};
  for (int k = 0; k < 4; k++) {
    int n = c->face[4 * f + k];
    cx[k] = c->xy[2 * n], cy[k] = c->xy[2 * n + 1];
    cv[k][FLD_P] = pn[n];
    cv[k][FLD_TX] = c->traction ? c->traction[2 * n] : 0.0;
    cv[k][FLD_TY] = c->traction ? c->traction[2 * n + 1] : 0.0;
    mx += 0.25 * cx[k], my += 0.25 * cy[k];
    for (int d = 0; d < NFLD; d++) mv[d] += 0.25 * cv[k][d];
  }
  for (int k = 0; k < 4; k++) {
    int kn = (k + 1) % 4, kp = (k + 3) % 4, n = c->face[4 * f + k];
    quad4 *Q = &q[k];
    Q->x[0] = cx[k], Q->y[0] = cy[k];
    Q->x[1] = 0.5 * (cx[k] + cx[kn]), Q->y[1] = 0.5 * (cy[k] + cy[kn]);
    Q->x[2] = mx, Q->y[2] = my;
    Q->x[3] = 0.5 * (cx[k] + cx[kp]), Q->y[3] = 0.5 * (cy[k] + cy[kp]);
    Q->loaded = 0;
    for (int d = 0; d < NFLD; d++) {
      Q->v[0][d] = cv[k][d];
      Q->v[1][d] = 0.5 * (cv[k][d] + cv[kn][d]);
      Q->v[2][d] = mv[d];
      Q->v[3][d] = 0.5 * (cv[k][d] + cv[kp][d]);
      for (int m = 0; m < 4; m++) Q->loaded |= Q->v[m][d] != 0.0;
    }
    int lab = c->region ? c->region[n] : -1;
    Q->label = lab < 0 ? c->nregion : lab;
  }
}

/* (u, v) in [0,1]^2 with x(u, v) = (X, Y) for x = a + b u + c v + d u v (Newton from the centre;
 * quadratic convergence on a convex patch, one step on a parallelogram). */
static void bilinear_inverse(const quad4 *q, double X, double Y, double *u, double *v) {
  double ax = q->x[0], bx = q->x[1] - q->x[0], cx = q->x[3] - q->x[0], dx = q->x[0] - q->x[1] + q->x[2] - q->x[3];
  double ay = q->y[0], by = q->y[1] - q->y[0], cy = q->y[3] - q->y[0], dy = q->y[0] - q->y[1] + q->y[2] - q->y[3];
  double uu = 0.5, vv = 0.5;
  for (int it = 0; it < 40; it++) {
    double rx = ax + bx * uu + cx * vv + dx * uu * vv - X;
    double ry = ay + by * uu + cy * vv + dy * uu * vv - Y;
    double j11 = bx + dx * vv, j12 = cx + dx * uu, j21 = by + dy * vv, j22 = cy + dy * uu;
    double det = j11 * j22 - j12 * j21;
    if (det == 0.0) break;
    double du = (j22 * rx - j12 * ry) / det, dv = (j11 * ry - j21 * rx) / det;
    uu -= du, vv -= dv;
    if (fabs(du) + fabs(dv) < 1e-15) break;
  }
  *u = uu, *v = vv;
}

static void bilinear_eval(const quad4 *q, double u, double v, double f[NFLD]) {
  double w[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
  for (int d = 0; d < NFLD; d++) f[d] = w[0] * q->v[0][d] + w[1] * q->v[1][d] + w[2] * q->v[2][d] + w[3] * q->v[3][d];
}

/* ------------------------------------------------------------------------------------------ */
/* Clipping and quadrature                                                                    */

/* Clip polygon (px, py, n vertices) to the half plane s * (coord - c) >= 0 of axis (0: x, 1: y).
 * The crossing point gets the clip coordinate exactly. Returns the new count (<= n + 1). */
static int clip_half(const double *px, const double *py, int n, int axis, double c, double s, double *ox, double *oy) {
  int m = 0;
  for (int k = 0; k < n; k++) {
    int kn = (k + 1) % n;
    double ak = axis ? py[k] : px[k], an = axis ? py[kn] : px[kn];
    double dk = s * (ak - c), dn = s * (an - c);
    if (dk >= 0) ox[m] = px[k], oy[m] = py[k], m++;
    if ((dk >= 0) != (dn >= 0)) {
      double t = dk / (dk - dn);
      if (axis) ox[m] = px[k] + t * (px[kn] - px[k]), oy[m] = c;
      else ox[m] = c, oy[m] = py[k] + t * (py[kn] - py[k]);
      m++;
    }
  }
  return m;
}

/* The part of quad q inside [xl, xr] x [yl, yr]: up to 8 vertices into (px, py). */
static int clip_square(const quad4 *q, double xl, double xr, double yl, double yr, double *px, double *py) {
  double ax[12], ay[12], bx[12], by[12];
  int n = clip_half(q->x, q->y, 4, 0, xl, 1.0, ax, ay);
  n = clip_half(ax, ay, n, 0, xr, -1.0, bx, by);
  n = clip_half(bx, by, n, 1, yl, 1.0, ax, ay);
  n = clip_half(ax, ay, n, 1, yr, -1.0, px, py);
  return n;
}

/* Add the integrals over polygon (px, py, n) of quarter q into sensor k. */
static void integrate_polygon(const quad4 *q, const double *px, const double *py, int n, double *acc, double *lab_area) {
  double area = 0.0;
  for (int m = 0; m < n; m++) {
    int mn = (m + 1) % n;
    area += px[m] * py[mn] - px[mn] * py[m];
  }
  area = 0.5 * fabs(area);
  acc[ACC_AREA] += area;
  lab_area[q->label] += area;
  if (!q->loaded) return;
  for (int m = 1; m + 1 < n; m++) {
    double e1x = px[m] - px[0], e1y = py[m] - py[0], e2x = px[m + 1] - px[0], e2y = py[m + 1] - py[0];
    double ta = 0.5 * fabs(e1x * e2y - e1y * e2x);
    if (ta == 0.0) continue;
    for (int g = 0; g < 7; g++) {
      double l1 = radon7[g][0], l2 = radon7[g][1], w = radon7[g][2] * ta;
      double X = px[0] + l1 * e1x + l2 * e2x, Y = py[0] + l1 * e1y + l2 * e2y, u, v, f[NFLD];
      bilinear_inverse(q, X, Y, &u, &v);
      bilinear_eval(q, u, v, f);
      acc[ACC_P] += w * f[FLD_P];
      acc[ACC_XP] += w * X * f[FLD_P];
      acc[ACC_YP] += w * Y * f[FLD_P];
      acc[ACC_TX] += w * f[FLD_TX];
      acc[ACC_TY] += w * f[FLD_TY];
    }
  }
}

static void integrate_quarter(const quad4 *q, grid_acc *G) {
  double xmin = fmin(fmin(q->x[0], q->x[1]), fmin(q->x[2], q->x[3]));
  double xmax = fmax(fmax(q->x[0], q->x[1]), fmax(q->x[2], q->x[3]));
  double ymin = fmin(fmin(q->y[0], q->y[1]), fmin(q->y[2], q->y[3]));
  double ymax = fmax(fmax(q->y[0], q->y[1]), fmax(q->y[2], q->y[3]));
  int i0 = (int)floor((xmin - G->x0) / G->s), i1 = (int)floor((xmax - G->x0) / G->s);
  int j0 = (int)floor((ymin - G->y0) / G->s), j1 = (int)floor((ymax - G->y0) / G->s);
  if (i0 < 0) i0 = 0;
  if (j0 < 0) j0 = 0;
  if (i1 > G->nx - 1) i1 = G->nx - 1;
  if (j1 > G->ny - 1) j1 = G->ny - 1;
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      double px[16], py[16];
      double xl = G->x0 + i * G->s, yl = G->y0 + j * G->s;
      int n = clip_square(q, xl, xl + G->s, yl, yl + G->s, px, py);
      if (n < 3) continue;
      long k = (long)j * G->nx + i;
      integrate_polygon(q, px, py, n, G->acc + NACC * k, G->lab_area + (long)G->nlab * k);
    }
}

/* ------------------------------------------------------------------------------------------ */
/* The grid                                                                                   */

/* 19 doubles of work space per sensor (152 MB at the cap): a 1 m square plate at 1 mm, or a
 * footprint at 0.3 mm. */
#define FF_PLANTAR_MAX_SENSORS 1000000L

/* Grid placement: the faces' bounding box snapped outwards to the sensor lines. */
static int grid_place(const ff_plantar_contact *c, const ff_plantar_opts *o, ff_plantar_grid *g, ff_ctx *ctx) {
  int err = FF_OK;
  double xmin = DBL_MAX, xmax = -DBL_MAX, ymin = DBL_MAX, ymax = -DBL_MAX;
  for (int f = 0; f < c->nface; f++)
    for (int k = 0; k < 4; k++) {
      const double *p = c->xy + 2 * c->face[4 * f + k];
      xmin = fmin(xmin, p[0]), xmax = fmax(xmax, p[0]);
      ymin = fmin(ymin, p[1]), ymax = fmax(ymax, p[1]);
    }
  double s = o->pitch;
  double fi0 = floor((xmin - o->origin[0]) / s), fi1 = ceil((xmax - o->origin[0]) / s);
  double fj0 = floor((ymin - o->origin[1]) / s), fj1 = ceil((ymax - o->origin[1]) / s);
  double nx = fmax(fi1 - fi0, 1.0), ny = fmax(fj1 - fj0, 1.0);
  FF_CHECK(ctx, nx * ny <= (double)FF_PLANTAR_MAX_SENSORS, FF_ERR_INPUT,
           "plantar grid: %.0f x %.0f sensors of pitch %g mm over a %g x %g mm footprint (more than %ld; "
           "expected a larger pitch)", nx, ny, s, xmax - xmin, ymax - ymin, FF_PLANTAR_MAX_SENSORS);
  g->pitch = s;
  g->threshold = o->threshold;
  g->nx = (int)nx, g->ny = (int)ny;
  g->x0 = o->origin[0] + fi0 * s;
  g->y0 = o->origin[1] + fj0 * s;
cleanup:
  return err;
}

static int nodal_pressure(const ff_plantar_contact *c, double **pn, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, *pn, c->nnode);
  for (int i = 0; i < c->nnode; i++) (*pn)[i] = c->force[i] > 0.0 ? c->force[i] / c->area[i] : 0.0;
cleanup:
  return err;
}

/* Integrate every usable face into the accumulators. */
static void grid_integrate(const ff_plantar_contact *c, const double *pn, grid_acc *G, int *nfolded) {
  *nfolded = 0;
  for (int f = 0; f < c->nface; f++) {
    if (!face_usable(c, f)) {
      (*nfolded)++;
      continue;
    }
    quad4 q[4];
    face_quarters(c, pn, f, q);
    for (int k = 0; k < 4; k++) integrate_quarter(&q[k], G);
  }
}

/* Sensor values from the accumulators: pressure, moments, shear, coverage, region, contact. */
static void grid_sensors(const grid_acc *G, int has_traction, ff_plantar_grid *g) {
  long ns = (long)g->nx * g->ny;
  double s2 = g->pitch * g->pitch;
  for (long k = 0; k < ns; k++) {
    const double *a = G->acc + NACC * k;
    g->pressure[k] = a[ACC_P] / s2;
    g->moment[2 * k] = a[ACC_XP], g->moment[2 * k + 1] = a[ACC_YP];
    if (has_traction) g->shear[2 * k] = a[ACC_TX] / s2, g->shear[2 * k + 1] = a[ACC_TY] / s2;
    g->coverage[k] = a[ACC_AREA] / s2;
    g->contact[k] = g->pressure[k] > g->threshold;
    const double *la = G->lab_area + (long)G->nlab * k;
    int best = -1;
    double amax = 0.0;
    for (int r = 0; r < G->nlab; r++)
      if (la[r] > amax) amax = la[r], best = r;
    g->region[k] = (best < 0 || best == G->nlab - 1) ? -1 : best;
  }
}

/* Totals: nodal force and its centre, grid force, COP, contact area, peak, shear force. */
static void grid_totals(const ff_plantar_contact *c, ff_plantar_grid *g) {
  double fx = 0, fy = 0;
  g->force = 0;
  for (int i = 0; i < c->nnode; i++) {
    g->force += c->force[i];
    fx += c->force[i] * c->xy[2 * i], fy += c->force[i] * c->xy[2 * i + 1];
    if (c->traction) {
      g->shear_force[0] += c->traction[2 * i] * c->area[i];
      g->shear_force[1] += c->traction[2 * i + 1] * c->area[i];
    }
  }
  if (g->force > 0) g->cop_nodes[0] = fx / g->force, g->cop_nodes[1] = fy / g->force;
  long ns = (long)g->nx * g->ny;
  double s2 = g->pitch * g->pitch, mx = 0, my = 0;
  g->peak = 0, g->peak_sensor = -1, g->ncontact = 0, g->grid_force = 0;
  for (long k = 0; k < ns; k++) {
    g->grid_force += g->pressure[k] * s2;
    mx += g->moment[2 * k], my += g->moment[2 * k + 1];
    g->ncontact += g->contact[k];
    if (g->pressure[k] > g->peak) g->peak = g->pressure[k], g->peak_sensor = (int)k;
  }
  g->contact_area = g->ncontact * s2;
  if (g->grid_force > 0) g->cop[0] = mx / g->grid_force, g->cop[1] = my / g->grid_force;
}

static int grid_alloc(ff_plantar_grid *g, int has_traction, ff_ctx *ctx) {
  int err = FF_OK;
  long ns = (long)g->nx * g->ny;
  FF_CALLOC(ctx, g->pressure, ns);
  FF_CALLOC(ctx, g->moment, 2 * ns);
  FF_CALLOC(ctx, g->coverage, ns);
  FF_CALLOC(ctx, g->region, ns);
  FF_CALLOC(ctx, g->contact, ns);
  if (has_traction) FF_CALLOC(ctx, g->shear, 2 * ns);
cleanup:
  return err;
}

int ff_plantar_grid_compute(const ff_plantar_contact *c, const ff_plantar_opts *o, ff_plantar_grid *g, ff_ctx *ctx) {
  int err = FF_OK;
  ff_plantar_opts def;
  double *pn = NULL;
  grid_acc G = {0};
  ff_plantar_grid_init(g);
  if (!o) ff_plantar_opts_default(&def), o = &def;
  FF_TRY(check_contact(c, ctx));
  FF_TRY(check_opts(o, ctx));
  FF_TRY(grid_place(c, o, g, ctx));
  FF_TRY(grid_alloc(g, c->traction != NULL, ctx));
  G = (grid_acc){g->x0, g->y0, g->pitch, g->nx, g->ny, c->nregion + 1, NULL, NULL};
  FF_CALLOC(ctx, G.acc, (long)NACC * g->nx * g->ny);
  FF_CALLOC(ctx, G.lab_area, (long)G.nlab * g->nx * g->ny);
  FF_TRY(nodal_pressure(c, &pn, ctx));
  grid_integrate(c, pn, &G, &g->nface_folded);
  grid_sensors(&G, c->traction != NULL, g);
  grid_totals(c, g);
  FF_TRY(ff_plantar_regions_summarize(c, g, ctx));
  if (g->nface_folded)
    ff_log(ctx, FF_LOG_WARN, "plantar grid: %d of %d faces skipped (folded or zero-area projection on the ground)",
           g->nface_folded, c->nface);
cleanup:
  free(pn);
  free(G.acc);
  free(G.lab_area);
  if (err) ff_plantar_grid_free(g);
  return err;
}

/* ------------------------------------------------------------------------------------------ */
/* Tributary areas and labels                                                                 */

/* int N_k dA over face f, k = 0..3, by 2x2 Gauss (N_k |J| is of degree 2 in each of xi, eta:
 * exact). */
static void face_shape_integrals(const ff_plantar_contact *c, int f, double out[4]) {
  static const double gp = 0.57735026918962576451; /* 1/sqrt(3) */
  double x[4], y[4];
  for (int k = 0; k < 4; k++) x[k] = c->xy[2 * c->face[4 * f + k]], y[k] = c->xy[2 * c->face[4 * f + k] + 1];
  for (int k = 0; k < 4; k++) out[k] = 0.0;
  for (int a = 0; a < 4; a++) {
    double xi = (a == 1 || a == 2) ? gp : -gp, eta = (a >= 2) ? gp : -gp;
    double N[4] = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
                   0.25 * (1 - xi) * (1 + eta)};
    double dxi[4] = {-0.25 * (1 - eta), 0.25 * (1 - eta), 0.25 * (1 + eta), -0.25 * (1 + eta)};
    double deta[4] = {-0.25 * (1 - xi), -0.25 * (1 + xi), 0.25 * (1 + xi), 0.25 * (1 - xi)};
    double xx = 0, xe = 0, yx = 0, ye = 0;
    for (int k = 0; k < 4; k++) xx += dxi[k] * x[k], xe += deta[k] * x[k], yx += dxi[k] * y[k], ye += deta[k] * y[k];
    double J = fabs(xx * ye - xe * yx);
    for (int k = 0; k < 4; k++) out[k] += N[k] * J;
  }
}

int ff_plantar_tributary_area(const ff_plantar_contact *c, double *area, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, c && c->xy && c->face && area && c->nnode > 0 && c->nface > 0, FF_ERR_INPUT,
           "plantar tributary area: xy, face and the output are required, with nodes and faces");
  for (int f = 0; f < c->nface; f++)
    for (int k = 0; k < 4; k++)
      FF_CHECK(ctx, c->face[4 * f + k] >= 0 && c->face[4 * f + k] < c->nnode, FF_ERR_INPUT,
               "plantar tributary area: face %d corner %d: node index %d out of range (expected 0..%d)", f, k,
               c->face[4 * f + k], c->nnode - 1);
  for (int i = 0; i < c->nnode; i++) area[i] = 0.0;
  for (int f = 0; f < c->nface; f++) {
    if (!face_usable(c, f)) continue;
    double a[4];
    face_shape_integrals(c, f, a);
    for (int k = 0; k < 4; k++) area[c->face[4 * f + k]] += a[k];
  }
cleanup:
  return err;
}

void ff_plantar_label_nodes(int nnode, const double *xy, int nbox, const double *box, int *label) {
  for (int i = 0; i < nnode; i++) {
    label[i] = -1;
    for (int b = 0; b < nbox; b++) {
      const double *q = box + 4 * b;
      if (xy[2 * i] >= q[0] && xy[2 * i] <= q[1] && xy[2 * i + 1] >= q[2] && xy[2 * i + 1] <= q[3]) {
        label[i] = b;
        break;
      }
    }
  }
}
