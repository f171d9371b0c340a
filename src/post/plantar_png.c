/* plantar_pressure.png: the footprint on the sensor grid (see footfe/plantar.h, docs/plantar.md).
 * Seen from above, as the subject looks down onto the plate: toes up (+x up), and for the right
 * foot the medial side (+y) on the left, so screen right = -y. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "post/draw_private.h"
#include "post/plantar_private.h"

void ff_plantar_png_opts_default(ff_plantar_png_opts *o) {
  o->title = NULL;
  o->pmax_kpa = 0.0;
  o->width = 700;
  o->height = 1000;
  o->regions = 1;
  o->sip = NULL;
}

/* Layout of the picture (px). */
typedef struct footprint_layout {
  double plot_l, plot_t, plot_w, plot_h; /* area the footprint is fitted into */
  double bar_x, bar_y, bar_h;            /* colour bar */
} footprint_layout;

static footprint_layout layout_of(int W, int H) {
  footprint_layout L;
  L.plot_l = 60, L.plot_t = 100;
  L.plot_w = W - L.plot_l - 150, L.plot_h = H - L.plot_t - 70;
  L.bar_x = W - 105, L.bar_y = L.plot_t + 30, L.bar_h = 0.5 * L.plot_h;
  return L;
}

/* The frame that fits the grid into the plot area: right = -y, up = +x. */
static void footprint_frame(const ff_plantar_grid *g, const footprint_layout *L, int W, int H, ff_view_frame *f) {
  double ext_x = g->nx * g->pitch, ext_y = g->ny * g->pitch;
  double scale = fmin(L->plot_w / ext_y, L->plot_h / ext_x);
  memset(f, 0, sizeof(*f));
  f->right[1] = -1.0, f->up[0] = 1.0, f->toward[2] = 1.0;
  f->scale = scale;
  double left = L->plot_l + 0.5 * (L->plot_w - ext_y * scale), top = L->plot_t + 0.5 * (L->plot_h - ext_x * scale);
  f->cx = left + scale * (g->y0 + ext_y);
  f->cy = top + scale * (g->x0 + ext_x);
  f->width = W, f->height = H;
}

/* Screen rectangle of sensor (i, j). */
static void sensor_rect(const ff_plantar_grid *g, const ff_view_frame *f, int i, int j, double *x, double *y, double *w,
                        double *h) {
  double p[3] = {g->x0 + (i + 1) * g->pitch, g->y0 + (j + 1) * g->pitch, 0};
  ff_view_frame_project(f, p, x, y); /* top-left corner: largest x, largest y */
  *w = *h = g->pitch * f->scale;
}

static void draw_sensors(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f, double pmax) {
  for (int j = 0; j < g->ny; j++)
    for (int i = 0; i < g->nx; i++) {
      double p = g->pressure[(long)j * g->nx + i], rgb[3], x, y, w, h;
      if (!(p > 0)) continue; /* zero pressure stays white */
      ff_colormap(p / pmax, 1, rgb);
      sensor_rect(g, f, i, j, &x, &y, &w, &h);
      cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      /* Overlap neighbours by a fraction of a pixel so antialiasing leaves no seams. */
      cairo_rectangle(cr, x - 0.3, y - 0.3, w + 0.6, h + 0.6);
      cairo_fill(cr);
    }
}

static int region_at(const ff_plantar_grid *g, int i, int j) {
  if (i < 0 || j < 0 || i >= g->nx || j >= g->ny) return -1;
  return g->region[(long)j * g->nx + i];
}

/* Lines along sensor edges where the region changes (the outer boundary included). */
static void draw_region_outlines(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f) {
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_set_line_width(cr, 1.3);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  for (int j = 0; j <= g->ny; j++)
    for (int i = 0; i <= g->nx; i++) {
      int r = region_at(g, i, j);
      double a[3] = {g->x0 + i * g->pitch, g->y0 + j * g->pitch, 0}, px, py, qx, qy;
      ff_view_frame_project(f, a, &px, &py);
      if (r != region_at(g, i - 1, j) && i < g->nx + 1 && j < g->ny) { /* edge x = const */
        double b[3] = {a[0], a[1] + g->pitch, 0};
        ff_view_frame_project(f, b, &qx, &qy);
        cairo_move_to(cr, px, py);
        cairo_line_to(cr, qx, qy);
      }
      if (r != region_at(g, i, j - 1) && i < g->nx) { /* edge y = const */
        double b[3] = {a[0] + g->pitch, a[1], 0};
        ff_view_frame_project(f, b, &qx, &qy);
        cairo_move_to(cr, px, py);
        cairo_line_to(cr, qx, qy);
      }
    }
  cairo_stroke(cr);
}

/* A short name: "metatarsal_head_1" -> "MH1", "toe_2" -> "T2"; a name without '_' unchanged. */
static void short_name(const char *name, char *buf, size_t n) {
  if (!strchr(name, '_') || n < 2) {
    snprintf(buf, n, "%s", name);
    return;
  }
  size_t k = 0;
  int start = 1;
  for (const char *s = name; *s && k + 1 < n; s++) {
    if (*s == '_') start = 1;
    else if (isdigit((unsigned char)*s)) buf[k++] = *s, start = 0;
    else if (start) buf[k++] = (char)toupper((unsigned char)*s), start = 0;
  }
  buf[k] = '\0';
}

static void draw_region_names(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f) {
  ff_text_style st = ff_text(11, 0.5, 0.5);
  st.halo = 1;
  for (int r = 0; r < g->nregion; r++) {
    double sx = 0, sy = 0;
    int n = 0;
    for (long k = 0; k < (long)g->nx * g->ny; k++)
      if (g->region[k] == r) {
        double x, y;
        ff_plantar_sensor_centre(g, k, &x, &y);
        sx += x, sy += y, n++;
      }
    if (!n) continue;
    double p[3] = {sx / n, sy / n, 0}, px, py;
    char buf[64];
    ff_view_frame_project(f, p, &px, &py);
    short_name(g->regions[r].name, buf, sizeof(buf));
    ff_draw_text(cr, px, py, &st, buf);
  }
}

/* The centre of pressure: a circled cross with a white rim, labelled COP. */
static void draw_cop(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f) {
  if (!(g->grid_force > 0)) return;
  double p[3] = {g->cop[0], g->cop[1], 0}, x, y;
  ff_view_frame_project(f, p, &x, &y);
  for (int pass = 0; pass < 2; pass++) {
    cairo_set_source_rgb(cr, pass ? 0.85 : 1.0, pass ? 0.1 : 1.0, pass ? 0.1 : 1.0);
    cairo_set_line_width(cr, pass ? 2.0 : 5.0);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 7, 0, 2 * M_PI);
    cairo_move_to(cr, x - 11, y);
    cairo_line_to(cr, x + 11, y);
    cairo_move_to(cr, x, y - 11);
    cairo_line_to(cr, x, y + 11);
    cairo_stroke(cr);
  }
  ff_text_style st = ff_text(12, 0.0, 0.5);
  st.halo = 1, st.bold = 1;
  st.rgb[0] = 0.85, st.rgb[1] = 0.1, st.rgb[2] = 0.1;
  ff_draw_text(cr, x + 13, y - 10, &st, "COP");
}

/* A rectangle around sensors i0..i1 x j0..j1 (a dashed black line on a white one, readable on
 * any colour), named by `name` on its left. */
static void mark_sensors(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f, int i0, int i1, int j0, int j1,
                         const char *name) {
  double a[3] = {g->x0 + (i1 + 1) * g->pitch, g->y0 + (j1 + 1) * g->pitch, 0}, b[3] = {g->x0 + i0 * g->pitch, g->y0 + j0 * g->pitch, 0};
  double ax, ay, bx, by, dash[2] = {4.0, 3.0};
  ff_view_frame_project(f, a, &ax, &ay); /* top left on screen: largest x, largest (medial) y */
  ff_view_frame_project(f, b, &bx, &by); /* bottom right */
  cairo_rectangle(cr, ax - 1.5, ay - 1.5, bx - ax + 3, by - ay + 3);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 4.0);
  cairo_stroke_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  ff_text_style st = ff_text(13, 1.0, 0.5);
  st.bold = 1, st.halo = 1;
  ff_draw_text(cr, ax - 6, 0.5 * (ay + by), &st, name);
}

/* The sensors of the SIP, as the seed's Fig. 5 marks them: 1 heel block (h), 2 arch strip (m),
 * 3 head strips (f). */
static void draw_sip_areas(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f, const ff_sip *s) {
  if (s->defined[FF_SIP_H]) mark_sensors(cr, g, f, s->sharp_i, s->sharp_i + 1, s->sharp_j, s->sharp_j + 1, "h");
  if (s->defined[FF_SIP_M] && s->min_strip_j[1] >= 0)
    mark_sensors(cr, g, f, s->min_strip_i, s->min_strip_i, s->min_strip_j[0], s->min_strip_j[1], "m");
  if (s->defined[FF_SIP_F] && s->mh_strip_j[1] >= 0)
    mark_sensors(cr, g, f, s->mh_strip_i, s->mh_strip_i + 1, s->mh_strip_j[0], s->mh_strip_j[1], "f");
}

/* Title, orientation note, summary, MEDIAL / LATERAL and the scale bar. */
static void draw_labels(cairo_t *cr, const ff_plantar_grid *g, const ff_view_frame *f, const footprint_layout *L,
                        const char *title, int W, int H) {
  ff_text_style tt = ff_text(17, 0.5, 0.0);
  tt.bold = 1;
  ff_draw_text(cr, 0.5 * W, 14, &tt, title ? title : "plantar pressure");
  char buf[256];
  snprintf(buf, sizeof(buf), "F = %.1f N   peak %.0f kPa   contact %.1f cm\xc2\xb2   pitch %g mm", g->force, 1e3 * g->peak,
           g->contact_area / 100.0, g->pitch);
  ff_text_style st = ff_text(13, 0.5, 0.0);
  ff_draw_text(cr, 0.5 * W, 42, &st, buf);
  if (g->grid_force > 0) /* the centre of pressure is the grid's (plantar_grid.c) */
    snprintf(buf, sizeof(buf), "right foot seen from above (toes up, medial side left); COP (x %.1f, y %.1f) mm",
             g->cop[0], g->cop[1]);
  else
    snprintf(buf, sizeof(buf), "right foot seen from above (toes up, medial side left); nothing touches the ground");
  ff_text_style nt = ff_text(12, 0.5, 0.0);
  nt.rgb[0] = nt.rgb[1] = nt.rgb[2] = 0.35;
  ff_draw_text(cr, 0.5 * W, 64, &nt, buf);
  double a[3] = {g->x0 + 0.5 * g->nx * g->pitch, g->y0 + g->ny * g->pitch, 0}, b[3] = {a[0], g->y0, 0}, ax, ay, bx, by;
  ff_view_frame_project(f, a, &ax, &ay);
  ff_view_frame_project(f, b, &bx, &by);
  ff_text_style mt = ff_text(14, 0.5, 1.0);
  mt.bold = 1, mt.angle = M_PI / 2;
  ff_draw_text(cr, ax - 12, ay, &mt, "MEDIAL");
  mt.angle = -M_PI / 2;
  ff_draw_text(cr, bx + 12, by, &mt, "LATERAL");
  double len = ff_nice_length(0.5 * g->ny * g->pitch);
  ff_draw_scalebar(cr, L->plot_l, H - 40, f->scale, len);
}

/* Zero pressure is white, which the colour bar cannot show: a white swatch below it says so. */
static void draw_zero_swatch(cairo_t *cr, double x, double y) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, x + 0.5, y + 0.5, 17, 17);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  ff_text_style st = ff_text(12, 0.0, 0.5);
  ff_draw_text(cr, x + 26, y + 9, &st, "0");
}

int ff_plantar_write_png(const char *path, const ff_plantar_grid *g, const ff_plantar_png_opts *o, ff_view_frame *frame,
                         ff_ctx *ctx) {
  int err = FF_OK;
  ff_plantar_png_opts def;
  ff_canvas cv = {0};
  if (!o) ff_plantar_png_opts_default(&def), o = &def;
  FF_CHECK(ctx, g && g->pressure && g->nx > 0 && g->ny > 0, FF_ERR_INPUT, "%s: no plantar grid to draw",
           path ? path : "(null)");
  FF_CHECK(ctx, isfinite(o->pmax_kpa) && o->pmax_kpa >= 0, FF_ERR_INPUT,
           "%s: colour scale top %g kPa (expected >= 0)", path ? path : "(null)", o->pmax_kpa);
  int W = o->width ? o->width : 700, H = o->height ? o->height : 1000;
  FF_TRY(ff_canvas_check_size(W, H, path ? path : "plantar picture", ctx));
  FF_TRY(ff_canvas_open(&cv, W, H, ctx));
  footprint_layout L = layout_of(W, H);
  ff_view_frame f;
  footprint_frame(g, &L, W, H, &f);
  double pmax_kpa = o->pmax_kpa > 0 ? o->pmax_kpa : (g->peak > 0 ? 1e3 * g->peak : 1.0);
  draw_sensors(cv.cr, g, &f, 1e-3 * pmax_kpa);
  if (o->regions) draw_region_outlines(cv.cr, g, &f), draw_region_names(cv.cr, g, &f);
  if (o->sip) draw_sip_areas(cv.cr, g, &f, o->sip);
  if (g->grid_force > 0) draw_cop(cv.cr, g, &f);
  draw_labels(cv.cr, g, &f, &L, o->title, W, H);
  ff_colorbar bar = {.x = L.bar_x, .y = L.bar_y, .w = 18, .h = L.bar_h, .vmin = 0.0, .vmax = pmax_kpa, .reversed = 1,
                     .label = "pressure (kPa)"};
  ff_draw_colorbar(cv.cr, &bar);
  draw_zero_swatch(cv.cr, L.bar_x, L.bar_y + L.bar_h + 28);
  FF_TRY(ff_canvas_write_png(&cv, path, ctx));
  if (frame) *frame = f;
cleanup:
  ff_canvas_close(&cv);
  return err;
}
