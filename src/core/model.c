/* Lifetime, look-ups and element shape checks of ff_model (see footfe/model.h). */
#include "footfe/model.h"
#include "footfe/element.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ff_model_init(ff_model *m) { memset(m, 0, sizeof(*m)); }

static void free_sets(ff_set *s, int n) {
  for (int i = 0; i < n; i++) {
    free(s[i].name);
    free(s[i].item);
  }
  free(s);
}

void ff_model_free(ff_model *m) {
  if (!m) return;
  free(m->source);
  free(m->heading);
  free(m->x);
  free(m->node_id);
  free(m->hex);
  free(m->hex_id);
  free(m->hex_mat);
  free(m->hex_form);
  free(m->rod);
  free(m->rod_id);
  free(m->rod_mat);
  free(m->rod_area);
  free(m->rod_share);
  free(m->rod_patch_start);
  free(m->rod_patch_node);
  free(m->rod_patch_w);
  for (int i = 0; i < m->nmat; i++) {
    free(m->mat[i].name);
    free(m->mat[i].solid_params);
    free(m->mat[i].rod_params);
  }
  free(m->mat);
  free_sets(m->nset, m->nnset);
  free_sets(m->elset, m->nelset);
  for (int i = 0; i < m->nstep; i++) {
    free(m->step[i].name);
    free(m->step[i].bc);
    free(m->step[i].load);
    free(m->step[i].req);
  }
  free(m->step);
  for (int i = 0; i < m->ncontact; i++) free(m->contact[i].name);
  free(m->contact);
  for (int i = 0; i < m->ncoupling; i++) {
    free(m->coupling[i].name);
    free(m->coupling[i].weight);
  }
  free(m->coupling);
  free(m->cable);
  memset(m, 0, sizeof(*m));
}

static int find_set(const ff_set *s, int n, const char *name) {
  for (int i = 0; i < n; i++)
    if (ff_strcasecmp(s[i].name, name) == 0) return i;
  return -1;
}

int ff_model_find_nset(const ff_model *m, const char *name) { return find_set(m->nset, m->nnset, name); }
int ff_model_find_elset(const ff_model *m, const char *name) { return find_set(m->elset, m->nelset, name); }

int ff_model_find_material(const ff_model *m, const char *name) {
  for (int i = 0; i < m->nmat; i++)
    if (ff_strcasecmp(m->mat[i].name, name) == 0) return i;
  return -1;
}

/* ---------------------------------------------------------------------------------------------
 * Element shape checks (ff_model_check_elements). */

/* Corner signs of the reference cube in Abaqus C3D8 order. */
static const double corner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                    {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

/* FF_ERR_INPUT "<source>[:<line>]: element <id> <message>". */
static int elem_error(const ff_model *m, const int *lines, int e, int id, ff_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
static int elem_error(const ff_model *m, const int *lines, int e, int id, ff_ctx *ctx, const char *fmt, ...) {
  char msg[1024], at[32] = "";
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  if (lines) snprintf(at, sizeof(at), ":%d", lines[e]);
  return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "%s%s: element %d %s", m->source ? m->source : "model", at, id, msg);
}

/* Scaled Jacobian det J / (|J_1| |J_2| |J_3|) of the trilinear map of X (8 nodes x 3) at xi
 * (0 where a column vanishes); *det gets det J. */
static double scaled_jacobian(const double X[24], const double xi[3], double *det) {
  double N[8], dN[24], J[9] = {0};
  ff_hex8_shape(xi, N, dN);
  for (int a = 0; a < 8; a++)
    for (int i = 0; i < 3; i++)
      for (int d = 0; d < 3; d++) J[3 * i + d] += X[3 * a + i] * dN[3 * a + d];
  *det = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
  double len = 1.0;
  for (int d = 0; d < 3; d++) len *= sqrt(J[d] * J[d] + J[3 + d] * J[3 + d] + J[6 + d] * J[6 + d]);
  return len > 0.0 ? *det / len : 0.0;
}

/* |v| without overflow or underflow in the squares. */
static double norm3(const double v[3]) {
  double h = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
  if (!(h > 0.0)) return 0.0;
  return h * sqrt((v[0] / h) * (v[0] / h) + (v[1] / h) * (v[1] / h) + (v[2] / h) * (v[2] / h));
}

/* The connectivity of hex e: indices in range, finite coordinates, 8 distinct nodes at 8
 * distinct points (apart by more than FF_MODEL_SHAPE_TOL times the element's diameter). X gets
 * the coordinates relative to node 1 in units of *scale (mm): the scaled Jacobian is the same,
 * and neither differences nor det J overflow or underflow whatever the magnitudes. */
static int check_hex_nodes(const ff_model *m, int e, const int *lines, double X[24], double *scale, ff_ctx *ctx) {
  const int *c = m->hex + 8 * e;
  int id = m->hex_id[e];
  for (int a = 0; a < 8; a++) {
    if (c[a] < 0 || c[a] >= m->nnode)
      return elem_error(m, lines, e, id, ctx, "refers to node index %d; expected 0 to %d", c[a], m->nnode - 1);
    for (int i = 0; i < 3; i++) X[3 * a + i] = m->x[3 * c[a] + i];
    if (!isfinite(X[3 * a]) || !isfinite(X[3 * a + 1]) || !isfinite(X[3 * a + 2]))
      return elem_error(m, lines, e, id, ctx, "has node %d at a non-finite point", m->node_id[c[a]]);
    for (int b = 0; b < a; b++)
      if (c[a] == c[b])
        return elem_error(m, lines, e, id, ctx, "is degenerate: node %d appears twice in its connectivity (positions %d and %d); expected 8 distinct nodes",
                          m->node_id[c[a]], b + 1, a + 1);
  }
  double h = 0.0; /* half the largest coordinate difference to node 1 (halves cannot overflow) */
  for (int k = 3; k < 24; k++) h = fmax(h, fabs(0.5 * X[k] - 0.5 * X[k % 3]));
  for (int k = 23; k >= 0; k--) X[k] = h > 0.0 ? (0.5 * X[k] - 0.5 * X[k % 3]) / h : 0.0;
  *scale = 2.0 * h;
  double d2[8][8], diam2 = 0.0;
  for (int a = 0; a < 8; a++)
    for (int b = a + 1; b < 8; b++) {
      double s = 0.0;
      for (int i = 0; i < 3; i++) s += (X[3 * a + i] - X[3 * b + i]) * (X[3 * a + i] - X[3 * b + i]);
      d2[a][b] = s;
      diam2 = fmax(diam2, s);
    }
  double tol2 = FF_MODEL_SHAPE_TOL * FF_MODEL_SHAPE_TOL * diam2;
  for (int a = 0; a < 8; a++)
    for (int b = a + 1; b < 8; b++)
      if (d2[a][b] <= tol2)
        return elem_error(m, lines, e, id, ctx, "is degenerate: nodes %d and %d (positions %d and %d) are at the same point",
                          m->node_id[c[a]], m->node_id[c[b]], a + 1, b + 1);
  return FF_OK;
}

/* Where point k of check_hex lies: corners 0-7, then the Gauss points 8-15 (each the one
 * nearest corner k - 8). */
static void point_name(const ff_model *m, int e, int k, char *buf, size_t n) {
  int node = m->node_id[m->hex[8 * e + k % 8]];
  snprintf(buf, n, k < 8 ? "the corner at node %d" : "the Gauss point nearest node %d", node);
}

/* The element kernel (ff_hex8_eval) forms det J from the coordinates as they are and inverts it
 * at the Gauss points: that det J must be a normal positive double, which limits an element's
 * size to about 1e-100 to 1e100 mm (det J ~ size^3 / 8). A valid shape of a size outside that
 * range, or too small for its distance from the origin, still fails here. */
static int check_hex_raw(const ff_model *m, int e, const int *lines, double scale, ff_ctx *ctx) {
  double X[24], det, far = 0.0;
  for (int a = 0; a < 8; a++) {
    for (int i = 0; i < 3; i++) X[3 * a + i] = m->x[3 * m->hex[8 * e + a] + i];
    far = fmax(far, norm3(X + 3 * a));
  }
  for (int k = 0; k < 8; k++) {
    double f = 1.0 / sqrt(3.0), xi[3] = {f * corner[k][0], f * corner[k][1], f * corner[k][2]};
    scaled_jacobian(X, xi, &det);
    if (!(det > 0.0) || !isnormal(det)) {
      char where[64];
      point_name(m, e, 8 + k, where, sizeof(where));
      return elem_error(m, lines, e, m->hex_id[e], ctx,
                        "has det J = %.3g mm^3 at %s from its coordinates, which the element cannot invert in double precision "
                        "(element size %.3g mm, %.3g mm from the origin); expected a size well within 1e-100 to 1e100 mm",
                        det, where, scale, far);
    }
  }
  return FF_OK;
}

/* The Jacobian of hex e at its 8 corners and 8 Gauss points (2x2x2, xi = +-1/sqrt(3)). */
static int check_hex(const ff_model *m, int e, const int *lines, ff_ctx *ctx) {
  double X[24], s[16], det[16], vol = 0.0, scale = 1.0;
  int err = check_hex_nodes(m, e, lines, X, &scale, ctx);
  if (err) return err;
  int id = m->hex_id[e], nneg = 0, kmin = 0, nzero_gauss = 0, kzero = -1;
  for (int k = 0; k < 16; k++) {
    double f = k < 8 ? 1.0 : 1.0 / sqrt(3.0), xi[3] = {f * corner[k % 8][0], f * corner[k % 8][1], f * corner[k % 8][2]};
    s[k] = scaled_jacobian(X, xi, &det[k]);
    if (k >= 8) vol += det[k]; /* unit Gauss weights */
    if (s[k] < -FF_MODEL_SHAPE_TOL) nneg++;
    if (s[k] < s[kmin]) kmin = k;
    if (fabs(s[k]) <= FF_MODEL_SHAPE_TOL) {
      if (kzero < 0) kzero = k;
      nzero_gauss += k >= 8;
    }
  }
  char where[64];
  if (nneg == 16)
    return elem_error(m, lines, e, id, ctx, "is inverted: det J < 0 at all 8 corners and 8 Gauss points, so its node order is mirrored "
                      "(Abaqus C3D8: nodes 1-4 of one face counter-clockwise seen from nodes 5-8 of the opposite face)");
  if (nneg) {
    point_name(m, e, kmin, where, sizeof(where));
    return elem_error(m, lines, e, id, ctx, "is inverted: det J < 0 at %s (scaled Jacobian %.3g); expected det J > 0 at every corner and Gauss point",
                      where, s[kmin]);
  }
  if (nzero_gauss == 8)
    return elem_error(m, lines, e, id, ctx, "has zero or near-zero volume (%.3g mm^3; scaled Jacobian %.3g at its Gauss points, expected above %g)",
                      vol * scale * scale * scale, s[8], FF_MODEL_SHAPE_TOL);
  if (kzero >= 0) {
    point_name(m, e, kzero, where, sizeof(where));
    return elem_error(m, lines, e, id, ctx, "is degenerate: det J = 0 at %s (scaled Jacobian %.3g, expected above %g: a collapsed edge or face)",
                      where, s[kzero], FF_MODEL_SHAPE_TOL);
  }
  return check_hex_raw(m, e, lines, scale, ctx);
}

/* Half the diagonal of the bounding box of the model's nodes (mm), the size zero lengths compare
 * to (halves, so that it stays finite for any finite coordinates). */
static double model_half_size(const ff_model *m) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, d[3] = {0, 0, 0};
  for (int n = 0; n < m->nnode; n++)
    for (int i = 0; i < 3; i++) {
      lo[i] = fmin(lo[i], m->x[3 * n + i]);
      hi[i] = fmax(hi[i], m->x[3 * n + i]);
    }
  for (int i = 0; i < 3 && m->nnode; i++) d[i] = 0.5 * hi[i] - 0.5 * lo[i];
  return norm3(d);
}

static int check_rod(const ff_model *m, int e, const int *lines, double half_size, ff_ctx *ctx) {
  const int *c = m->rod + 2 * e;
  int id = m->rod_id[e];
  double d[3];
  for (int a = 0; a < 2; a++)
    if (c[a] < 0 || c[a] >= m->nnode)
      return elem_error(m, lines, e, id, ctx, "refers to node index %d; expected 0 to %d", c[a], m->nnode - 1);
  if (c[0] == c[1]) return elem_error(m, lines, e, id, ctx, "(T3D2) has the same node %d at both ends", m->node_id[c[0]]);
  for (int i = 0; i < 3; i++) {
    d[i] = 0.5 * m->x[3 * c[1] + i] - 0.5 * m->x[3 * c[0] + i];
    if (!isfinite(d[i])) return elem_error(m, lines, e, id, ctx, "(T3D2) has a node at a non-finite point");
  }
  double half_len = norm3(d);
  if (!(half_len > FF_MODEL_SHAPE_TOL * half_size))
    return elem_error(m, lines, e, id, ctx, "(T3D2) has zero length (nodes %d and %d are %.3g mm apart; expected more than %g of the model's size, %.3g mm)",
                      m->node_id[c[0]], m->node_id[c[1]], 2.0 * half_len, FF_MODEL_SHAPE_TOL, 2.0 * half_size);
  /* The rod kernel (ff_rod2_eval) takes the length from the sum of squared differences. */
  double len2 = 0.0;
  for (int i = 0; i < 3; i++) {
    double di = m->x[3 * c[1] + i] - m->x[3 * c[0] + i];
    len2 += di * di;
  }
  if (!isnormal(len2))
    return elem_error(m, lines, e, id, ctx, "(T3D2) is %.3g mm long, a length whose square double precision cannot hold; expected a length well within 1e-150 to 1e150 mm",
                      2.0 * half_len);
  return FF_OK;
}

int ff_model_check_elements(const ff_model *m, const int *hex_line, const int *rod_line, ff_ctx *ctx) {
  int err = FF_OK;
  for (int e = 0; e < m->nhex; e++) FF_TRY(check_hex(m, e, hex_line, ctx));
  double half_size = m->nrod ? model_half_size(m) : 0.0;
  for (int e = 0; e < m->nrod; e++) FF_TRY(check_rod(m, e, rod_line, half_size, ctx));
cleanup:
  return err;
}
