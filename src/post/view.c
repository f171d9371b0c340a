/* A 3-D surface view to PNG (see footfe/plot.h): orthographic projection along a named view of
 * the foot, the painter's algorithm (faces sorted by the depth of their centroid, drawn far to
 * near, so nearer faces cover farther ones), flat shading lit from the viewer, a colour bar, a
 * scale bar, an orientation key and load arrows drawn on top. For a closed surface of small
 * faces the centroid order hides back faces exactly where the faces do not interpenetrate; it
 * can misorder two large faces that overlap in depth (the classic limit of the method). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "post/draw_private.h"

/* Screen right and up of each view in the foot frame (x anterior, y medial, z up). */
static const double view_axes[FF_NVIEW][2][3] = {
    [FF_VIEW_MEDIAL] = {{-1, 0, 0}, {0, 0, 1}},  [FF_VIEW_LATERAL] = {{1, 0, 0}, {0, 0, 1}},
    [FF_VIEW_DORSAL] = {{1, 0, 0}, {0, 1, 0}},   [FF_VIEW_PLANTAR] = {{1, 0, 0}, {0, -1, 0}},
    [FF_VIEW_ANTERIOR] = {{0, 1, 0}, {0, 0, 1}}, [FF_VIEW_POSTERIOR] = {{0, -1, 0}, {0, 0, 1}},
};
static const char *const view_names[FF_NVIEW] = {"medial", "lateral", "dorsal", "plantar", "anterior", "posterior"};

const char *ff_view_name(ff_view v) { return (v >= 0 && v < FF_NVIEW) ? view_names[v] : NULL; }

int ff_view_from_name(const char *name, ff_view *v, ff_ctx *ctx) {
  int err = FF_OK;
  for (int k = 0; k < FF_NVIEW; k++)
    if (name && ff_strcasecmp(name, view_names[k]) == 0) {
      *v = (ff_view)k;
      return FF_OK;
    }
  FF_RAISE(ctx, FF_ERR_INPUT, "view '%s' (expected medial, lateral, dorsal, plantar, anterior or posterior)",
           name ? name : "(null)");
cleanup:
  return err;
}

void ff_view_opts_default(ff_view_opts *o) {
  memset(o, 0, sizeof(*o));
  o->view = FF_VIEW_MEDIAL;
  o->width = 1000, o->height = 700;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static int nvert(const ff_view_surface *s, int f) { return s->face[4 * f + 3] < 0 ? 3 : 4; }

static int surface_check(const ff_view_surface *s, const ff_view_opts *o, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, s && s->nnode > 0 && s->nface > 0 && s->xyz && s->face, FF_ERR_INPUT,
           "surface view: no surface (nodes, faces, coordinates and face list are required)");
  FF_CHECK(ctx, o->view >= 0 && o->view < FF_NVIEW, FF_ERR_INPUT, "surface view: view %d out of range", (int)o->view);
  FF_CHECK(ctx, isfinite(o->vmin) && isfinite(o->vmax) && isfinite(o->arrow_scale) && o->arrow_scale >= 0,
           FF_ERR_INPUT, "surface view: colour range and arrow scale must be finite (arrow scale >= 0)");
  FF_CHECK(ctx, o->narrow >= 0 && (o->narrow == 0 || o->arrows), FF_ERR_INPUT, "surface view: %d arrows without data", o->narrow);
  for (int i = 0; i < 3 * s->nnode; i++)
    FF_CHECK(ctx, isfinite(s->xyz[i]), FF_ERR_INPUT, "surface view: node %d: coordinate is not a finite number", i / 3);
  for (int f = 0; f < s->nface; f++)
    for (int k = 0; k < nvert(s, f); k++)
      FF_CHECK(ctx, s->face[4 * f + k] >= 0 && s->face[4 * f + k] < s->nnode, FF_ERR_INPUT,
               "surface view: face %d corner %d: node index %d out of range (expected 0..%d)", f, k, s->face[4 * f + k],
               s->nnode - 1);
  int nval = s->value_per_node ? s->nnode : s->nface;
  if (s->value)
    for (int i = 0; i < nval; i++)
      FF_CHECK(ctx, isfinite(s->value[i]), FF_ERR_INPUT, "surface view: value %d (%s) is not a finite number", i,
               s->value_per_node ? "node" : "face");
  for (int a = 0; a < o->narrow; a++)
    for (int d = 0; d < 3; d++)
      FF_CHECK(ctx, isfinite(o->arrows[a].origin[d]) && isfinite(o->arrows[a].vector[d]), FF_ERR_INPUT,
               "surface view: arrow %d is not finite", a);
cleanup:
  return err;
}

/* A face's value, centroid and unit normal. */
static double face_value(const ff_view_surface *s, int f) {
  if (!s->value) return 0.0;
  if (!s->value_per_node) return s->value[f];
  double v = 0;
  int n = nvert(s, f);
  for (int k = 0; k < n; k++) v += s->value[s->face[4 * f + k]];
  return v / n;
}

static void face_geometry(const ff_view_surface *s, int f, double c[3], double nrm[3]) {
  int n = nvert(s, f);
  const double *p[4];
  for (int k = 0; k < n; k++) p[k] = s->xyz + 3 * s->face[4 * f + k];
  for (int d = 0; d < 3; d++) {
    c[d] = 0;
    for (int k = 0; k < n; k++) c[d] += p[k][d] / n;
  }
  /* Diagonals of a quad (the edges of a triangle) span the face's mean plane. */
  double a[3], b[3];
  for (int d = 0; d < 3; d++) {
    a[d] = (n == 4 ? p[2][d] : p[1][d]) - p[0][d];
    b[d] = (n == 4 ? p[3][d] - p[1][d] : p[2][d] - p[0][d]);
  }
  nrm[0] = a[1] * b[2] - a[2] * b[1], nrm[1] = a[2] * b[0] - a[0] * b[2], nrm[2] = a[0] * b[1] - a[1] * b[0];
  double L = sqrt(dot3(nrm, nrm));
  for (int d = 0; d < 3; d++) nrm[d] = L > 0 ? nrm[d] / L : 0.0;
}

typedef struct face_order {
  double depth;
  int face;
} face_order;

static int by_depth(const void *a, const void *b) {
  const face_order *p = a, *q = b;
  if (p->depth != q->depth) return p->depth < q->depth ? -1 : 1;
  return p->face - q->face;
}

/* Layout (px): the area the model is fitted into. */
typedef struct view_layout {
  double l, t, w, h;
} view_layout;

/* Longest arrow (in its own unit) and the surface's largest extent (mm). */
static void extents(const ff_view_surface *s, const ff_view_opts *o, double *extent, double *amax) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < s->nnode; i++)
    for (int d = 0; d < 3; d++) lo[d] = fmin(lo[d], s->xyz[3 * i + d]), hi[d] = fmax(hi[d], s->xyz[3 * i + d]);
  *extent = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  *amax = 0;
  for (int a = 0; a < o->narrow; a++) *amax = fmax(*amax, sqrt(dot3(o->arrows[a].vector, o->arrows[a].vector)));
}

/* Arrow a's tail and head in model coordinates. */
static void arrow_ends(const ff_view_opts *o, const ff_view_arrow *A, double ascale, double tail[3], double head[3]) {
  for (int d = 0; d < 3; d++) {
    double v = ascale * A->vector[d];
    tail[d] = o->arrow_head_at_origin ? A->origin[d] - v : A->origin[d];
    head[d] = o->arrow_head_at_origin ? A->origin[d] : A->origin[d] + v;
  }
}

/* Fit the projection of the nodes and the arrows into the layout, uniformly scaled and centred. */
static void view_fit(const ff_view_surface *s, const ff_view_opts *o, double ascale, const view_layout *L, int W, int H,
                     ff_view_frame *f) {
  memset(f, 0, sizeof(*f));
  memcpy(f->right, view_axes[o->view][0], sizeof(f->right));
  memcpy(f->up, view_axes[o->view][1], sizeof(f->up));
  const double *r = f->right, *u = f->up;
  f->toward[0] = r[1] * u[2] - r[2] * u[1], f->toward[1] = r[2] * u[0] - r[0] * u[2], f->toward[2] = r[0] * u[1] - r[1] * u[0];
  double rlo = INFINITY, rhi = -INFINITY, ulo = INFINITY, uhi = -INFINITY;
  for (int i = 0; i < s->nnode; i++) {
    double a = dot3(s->xyz + 3 * i, r), b = dot3(s->xyz + 3 * i, u);
    rlo = fmin(rlo, a), rhi = fmax(rhi, a), ulo = fmin(ulo, b), uhi = fmax(uhi, b);
  }
  for (int k = 0; k < o->narrow; k++) {
    double tail[3], head[3];
    arrow_ends(o, &o->arrows[k], ascale, tail, head);
    const double *pts[2] = {tail, head};
    for (int m = 0; m < 2; m++) {
      double a = dot3(pts[m], r), b = dot3(pts[m], u);
      rlo = fmin(rlo, a), rhi = fmax(rhi, a), ulo = fmin(ulo, b), uhi = fmax(uhi, b);
    }
  }
  double wr = fmax(rhi - rlo, 1e-9), hu = fmax(uhi - ulo, 1e-9);
  f->scale = fmin(L->w / wr, L->h / hu);
  f->cx = L->l + 0.5 * L->w - f->scale * 0.5 * (rlo + rhi);
  f->cy = L->t + 0.5 * L->h + f->scale * 0.5 * (ulo + uhi);
  f->width = W, f->height = H;
}

static void draw_faces(cairo_t *cr, const ff_view_surface *s, const ff_view_opts *o, const ff_view_frame *f,
                       const face_order *ord, double vmin, double vmax) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int q = 0; q < s->nface; q++) {
    int fc = ord[q].face, n = nvert(s, fc);
    double c[3], nrm[3], rgb[3] = {0.75, 0.75, 0.75};
    face_geometry(s, fc, c, nrm);
    if (s->value) {
      double t = vmax > vmin ? (face_value(s, fc) - vmin) / (vmax - vmin) : 0.5;
      if (o->diverging) ff_colormap_diverging(t, rgb);
      else ff_colormap(t, 0, rgb);
    }
    double shade = 0.35 + 0.65 * fabs(dot3(nrm, f->toward));
    for (int k = 0; k < n; k++) {
      double px, py;
      ff_view_frame_project(f, s->xyz + 3 * s->face[4 * fc + k], &px, &py);
      if (k) cairo_line_to(cr, px, py);
      else cairo_move_to(cr, px, py);
    }
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, shade * rgb[0], shade * rgb[1], shade * rgb[2]);
    cairo_fill_preserve(cr);
    /* The outline in the same colour closes the hairline seams antialiasing leaves between faces. */
    if (o->edges) cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, o->edges ? 0.6 : 0.8);
    cairo_stroke(cr);
  }
}

static void arrow_path(cairo_t *cr, double x0, double y0, double x1, double y1) {
  double dx = x1 - x0, dy = y1 - y0, L = sqrt(dx * dx + dy * dy);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  if (L < 1e-9) return;
  double ux = dx / L, uy = dy / L, hl = fmin(12.0, 0.4 * L), hw = 0.45 * hl;
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - hl * ux + hw * uy, y1 - hl * uy - hw * ux);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - hl * ux - hw * uy, y1 - hl * uy + hw * ux);
}

/* An arrow seen end-on: a circle with a dot (pointing at the viewer) or a cross (away). */
static void end_on_path(cairo_t *cr, double x, double y, int toward) {
  const double r = 6.0;
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  if (toward) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 1.2, 0, 2 * M_PI);
    return;
  }
  double d = r / M_SQRT2;
  cairo_move_to(cr, x - d, y - d), cairo_line_to(cr, x + d, y + d);
  cairo_move_to(cr, x + d, y - d), cairo_line_to(cr, x - d, y + d);
}

static void draw_arrows(cairo_t *cr, const ff_view_opts *o, const ff_view_frame *f, double ascale) {
  ff_text_style st = ff_text(12, 0.5, 0.5);
  st.halo = 1;
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (int a = 0; a < o->narrow; a++) {
    const ff_view_arrow *A = &o->arrows[a];
    double tail[3], head[3], x0, y0, x1, y1;
    arrow_ends(o, A, ascale, tail, head);
    ff_view_frame_project(f, tail, &x0, &y0);
    ff_view_frame_project(f, head, &x1, &y1);
    double dx = x1 - x0, dy = y1 - y0, L = sqrt(dx * dx + dy * dy);
    int end_on = L < 6.0;
    for (int pass = 0; pass < 2; pass++) {
      if (end_on) end_on_path(cr, x1, y1, dot3(A->vector, f->toward) > 0);
      else arrow_path(cr, x0, y0, x1, y1);
      cairo_set_source_rgb(cr, pass ? 0.8 : 1.0, pass ? 0.05 : 1.0, pass ? 0.05 : 1.0);
      cairo_set_line_width(cr, pass ? 2.2 : 5.0);
      cairo_stroke(cr);
    }
    /* The label beyond the head (or the tail, for a head on the origin), clear of the line. */
    double ux = end_on ? 0.0 : dx / L, uy = end_on ? -1.0 : dy / L, bx = x1, by = y1;
    if (o->arrow_head_at_origin && !end_on) ux = -ux, uy = -uy, bx = x0, by = y0;
    double off = (end_on ? 12.0 : 6.0) + 0.5 * (ff_text_width(cr, &st, A->label ? A->label : "") * fabs(ux) + st.size * fabs(uy));
    ff_draw_text(cr, bx + off * ux, by + off * uy, &st, A->label);
  }
}

/* The anatomical name of a unit axis of the foot frame. */
static const char *direction_name(const double v[3]) {
  static const char *const names[3][2] = {{"anterior", "posterior"}, {"medial", "lateral"}, {"superior", "inferior"}};
  int k = fabs(v[0]) > 0.5 ? 0 : fabs(v[1]) > 0.5 ? 1 : 2;
  return names[k][v[k] > 0 ? 0 : 1];
}

/* Two short arrows naming the anatomical directions of screen right and up. */
static void draw_orientation(cairo_t *cr, const ff_view_frame *f, double x, double y) {
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.5);
  arrow_path(cr, x, y, x + 40, y);
  arrow_path(cr, x, y, x, y - 40);
  cairo_stroke(cr);
  ff_text_style rs = ff_text(12, 0.0, 0.5), us = ff_text(12, 0.5, 1.0);
  ff_draw_text(cr, x + 45, y, &rs, direction_name(f->right));
  ff_draw_text(cr, x, y - 46, &us, direction_name(f->up));
}

static void value_range(const ff_view_surface *s, const ff_view_opts *o, double *vmin, double *vmax) {
  *vmin = o->vmin, *vmax = o->vmax;
  if (o->vmax > o->vmin || !s->value) return;
  *vmin = INFINITY, *vmax = -INFINITY;
  for (int f = 0; f < s->nface; f++) {
    double v = face_value(s, f);
    *vmin = fmin(*vmin, v), *vmax = fmax(*vmax, v);
  }
}

static int sort_faces(const ff_view_surface *s, const ff_view_frame *f, face_order **ord, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, *ord, s->nface);
  for (int q = 0; q < s->nface; q++) {
    double c[3], nrm[3];
    face_geometry(s, q, c, nrm);
    (*ord)[q].depth = dot3(c, f->toward);
    (*ord)[q].face = q;
  }
  qsort(*ord, (size_t)s->nface, sizeof(**ord), by_depth);
cleanup:
  return err;
}

static void draw_decorations(cairo_t *cr, const ff_view_opts *o, const ff_view_frame *f, const view_layout *L,
                             int W, int H, int has_value, double vmin, double vmax, double extent) {
  ff_text_style tt = ff_text(17, 0.5, 0.0);
  tt.bold = 1;
  ff_draw_text(cr, 0.5 * W, 12, &tt, o->title);
  char buf[64];
  snprintf(buf, sizeof(buf), "%s view (orthographic)", ff_view_name(o->view));
  ff_text_style vt = ff_text(12, 0.5, 0.0);
  vt.rgb[0] = vt.rgb[1] = vt.rgb[2] = 0.35;
  ff_draw_text(cr, 0.5 * W, 38, &vt, buf);
  if (has_value) {
    ff_colorbar bar = {.x = W - 110, .y = L->t + 40, .w = 18, .h = 0.55 * L->h, .vmin = vmin,
                       .vmax = vmax > vmin ? vmax : vmin + 1, .diverging = o->diverging,
                       .label = o->value_label ? o->value_label : "value"};
    ff_draw_colorbar(cr, &bar);
  }
  ff_draw_scalebar(cr, L->l, H - 30, f->scale, ff_nice_length(0.2 * extent));
  draw_orientation(cr, f, W - 150, H - 40);
}

int ff_view_write_png(const char *path, const ff_view_surface *s, const ff_view_opts *o, ff_view_frame *frame,
                      ff_ctx *ctx) {
  int err = FF_OK;
  ff_view_opts def;
  ff_canvas cv = {0};
  face_order *ord = NULL;
  if (!o) ff_view_opts_default(&def), o = &def;
  FF_TRY(surface_check(s, o, ctx));
  int W = o->width ? o->width : 1000, H = o->height ? o->height : 700;
  FF_TRY(ff_canvas_check_size(W, H, path ? path : "surface view", ctx));
  double extent, amax, vmin, vmax;
  extents(s, o, &extent, &amax);
  double ascale = o->arrow_scale > 0 ? o->arrow_scale : (amax > 0 ? 0.3 * extent / amax : 0.0);
  /* 24 px inside the drawing area are kept for arrow labels beyond the model. */
  view_layout L = {40 + 24, 60 + 24, W - 40 - 190 - 48, H - 60 - 70 - 48};
  ff_view_frame f;
  view_fit(s, o, ascale, &L, W, H, &f);
  value_range(s, o, &vmin, &vmax);
  FF_TRY(sort_faces(s, &f, &ord, ctx));
  FF_TRY(ff_canvas_open(&cv, W, H, ctx));
  draw_faces(cv.cr, s, o, &f, ord, vmin, vmax);
  draw_arrows(cv.cr, o, &f, ascale);
  draw_decorations(cv.cr, o, &f, &L, W, H, s->value != NULL, vmin, vmax, extent);
  FF_TRY(ff_canvas_write_png(&cv, path, ctx));
  if (frame) *frame = f;
cleanup:
  free(ord);
  ff_canvas_close(&cv);
  return err;
}
