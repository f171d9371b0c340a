/* A line / scatter chart to PNG (see footfe/plot.h): axes with round ticks and grid lines, axis
 * labels, series as lines and/or markers in a colour-blind-safe palette, optional shaded bands,
 * and a legend placed in the corner of the plot that hides the fewest data points. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "post/draw_private.h"

/* Plot area and axis ranges. */
typedef struct chart_box {
  double l, t, w, h;
  double xmin, xmax, ymin, ymax;
  double xfirst, xstep, yfirst, ystep;
  int nxt, nyt;
} chart_box;

static int chart_check(const ff_chart *c, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, c && c->nseries > 0 && c->series, FF_ERR_INPUT, "chart: no series");
  for (int s = 0; s < c->nseries; s++) {
    const ff_chart_series *S = &c->series[s];
    FF_CHECK(ctx, S->n > 0 && S->x && S->y, FF_ERR_INPUT, "chart: series %d ('%s') has %d points or no x/y", s,
             S->name ? S->name : "", S->n);
    FF_CHECK(ctx, (S->band_lo == NULL) == (S->band_hi == NULL), FF_ERR_INPUT,
             "chart: series %d ('%s') has only one side of its band", s, S->name ? S->name : "");
  }
  FF_CHECK(ctx, isfinite(c->xmin) && isfinite(c->xmax) && isfinite(c->ymin) && isfinite(c->ymax), FF_ERR_INPUT,
           "chart: axis limits are not finite");
cleanup:
  return err;
}

static void grow(double v, double *lo, double *hi) {
  if (!isfinite(v)) return;
  if (v < *lo) *lo = v;
  if (v > *hi) *hi = v;
}

/* Axis range from the data when the caller gave none, widened to round ticks. */
static void axis_range(double given_lo, double given_hi, double dlo, double dhi, double *lo, double *hi, double *first,
                       double *step, int *nt) {
  if (given_hi > given_lo) {
    *lo = given_lo, *hi = given_hi;
    *nt = ff_nice_ticks(*lo, *hi, 6, first, step);
    return;
  }
  if (!(dhi >= dlo)) dlo = 0, dhi = 1;
  if (dhi == dlo) dlo -= fmax(1.0, fabs(dlo) * 0.1), dhi += fmax(1.0, fabs(dhi) * 0.1);
  ff_nice_ticks(dlo, dhi, 6, first, step);
  *lo = floor(dlo / *step + 1e-9) * *step;
  *hi = ceil(dhi / *step - 1e-9) * *step;
  *nt = ff_nice_ticks(*lo, *hi, 6, first, step);
}

static void chart_layout(const ff_chart *c, int W, int H, chart_box *b) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (int s = 0; s < c->nseries; s++) {
    const ff_chart_series *S = &c->series[s];
    for (int k = 0; k < S->n; k++) {
      grow(S->x[k], &xlo, &xhi);
      grow(S->y[k], &ylo, &yhi);
      if (S->band_lo) grow(S->band_lo[k], &ylo, &yhi), grow(S->band_hi[k], &ylo, &yhi);
    }
  }
  axis_range(c->xmin, c->xmax, xlo, xhi, &b->xmin, &b->xmax, &b->xfirst, &b->xstep, &b->nxt);
  axis_range(c->ymin, c->ymax, ylo, yhi, &b->ymin, &b->ymax, &b->yfirst, &b->ystep, &b->nyt);
  b->l = 85, b->t = c->title ? 50 : 25;
  b->w = W - b->l - 25, b->h = H - b->t - 65;
}

static double px_of(const chart_box *b, double x) { return b->l + b->w * (x - b->xmin) / (b->xmax - b->xmin); }
static double py_of(const chart_box *b, double y) { return b->t + b->h * (1.0 - (y - b->ymin) / (b->ymax - b->ymin)); }

static void draw_axes(cairo_t *cr, const ff_chart *c, const chart_box *b) {
  char buf[32];
  ff_text_style xs = ff_text(13, 0.5, 0.0), ys = ff_text(13, 1.0, 0.5);
  cairo_set_line_width(cr, 1.0);
  for (int t = 0; t < b->nxt; t++) {
    double v = b->xfirst + t * b->xstep, x = floor(px_of(b, v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, x, b->t), cairo_line_to(cr, x, b->t + b->h), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, x, b->t + b->h), cairo_line_to(cr, x, b->t + b->h + 5), cairo_stroke(cr);
    ff_format_tick(v, b->xstep, buf, sizeof(buf));
    ff_draw_text(cr, x, b->t + b->h + 8, &xs, buf);
  }
  for (int t = 0; t < b->nyt; t++) {
    double v = b->yfirst + t * b->ystep, y = floor(py_of(b, v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, b->l, y), cairo_line_to(cr, b->l + b->w, y), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, b->l - 5, y), cairo_line_to(cr, b->l, y), cairo_stroke(cr);
    ff_format_tick(v, b->ystep, buf, sizeof(buf));
    ff_draw_text(cr, b->l - 8, y, &ys, buf);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, floor(b->l) + 0.5, floor(b->t) + 0.5, floor(b->w), floor(b->h));
  cairo_stroke(cr);
  ff_text_style lx = ff_text(14, 0.5, 0.0), ly = ff_text(14, 0.5, 1.0), tt = ff_text(16, 0.5, 0.0);
  ly.angle = M_PI / 2, tt.bold = 1;
  ff_draw_text(cr, b->l + 0.5 * b->w, b->t + b->h + 30, &lx, c->xlabel);
  ff_draw_text(cr, 22, b->t + 0.5 * b->h, &ly, c->ylabel);
  ff_draw_text(cr, b->l + 0.5 * b->w, 14, &tt, c->title);
}

static void marker_path(cairo_t *cr, ff_marker m, double x, double y, double r) {
  switch (m) {
  case FF_MARKER_SQUARE: cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r); break;
  case FF_MARKER_TRIANGLE:
    cairo_move_to(cr, x, y - 1.2 * r), cairo_line_to(cr, x + 1.1 * r, y + 0.8 * r), cairo_line_to(cr, x - 1.1 * r, y + 0.8 * r);
    cairo_close_path(cr);
    break;
  case FF_MARKER_DIAMOND:
    cairo_move_to(cr, x, y - 1.3 * r), cairo_line_to(cr, x + 1.3 * r, y), cairo_line_to(cr, x, y + 1.3 * r);
    cairo_line_to(cr, x - 1.3 * r, y), cairo_close_path(cr);
    break;
  case FF_MARKER_CROSS:
    cairo_move_to(cr, x - r, y - r), cairo_line_to(cr, x + r, y + r);
    cairo_move_to(cr, x + r, y - r), cairo_line_to(cr, x - r, y + r);
    break;
  default: cairo_new_sub_path(cr), cairo_arc(cr, x, y, r, 0, 2 * M_PI); break;
  }
}

static void draw_marker(cairo_t *cr, ff_marker m, double x, double y, const double rgb[3]) {
  marker_path(cr, m, x, y, 4.0);
  cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
  cairo_set_line_width(cr, m == FF_MARKER_CROSS ? 2.0 : 1.0);
  if (m == FF_MARKER_CROSS) cairo_stroke(cr);
  else cairo_fill(cr);
}

static void series_colour(const ff_chart_series *S, int s, double rgb[3]) { ff_palette(S->colour >= 0 ? S->colour : s, rgb); }

static void draw_band(cairo_t *cr, const ff_chart_series *S, const chart_box *b, const double rgb[3]) {
  int started = 0;
  for (int k = 0; k <= S->n; k++) {
    int ok = k < S->n && isfinite(S->x[k]) && isfinite(S->band_lo[k]) && isfinite(S->band_hi[k]);
    if (ok) {
      if (!started) cairo_move_to(cr, px_of(b, S->x[k]), py_of(b, S->band_hi[k])), started = k + 1;
      else cairo_line_to(cr, px_of(b, S->x[k]), py_of(b, S->band_hi[k]));
      continue;
    }
    if (started) { /* close this run back along band_lo */
      for (int q = k - 1; q >= started - 1; q--) cairo_line_to(cr, px_of(b, S->x[q]), py_of(b, S->band_lo[q]));
      cairo_close_path(cr);
      started = 0;
    }
  }
  cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], 0.2);
  cairo_fill(cr);
}

static void draw_series(cairo_t *cr, const ff_chart *c, const chart_box *b) {
  cairo_save(cr);
  cairo_rectangle(cr, b->l, b->t, b->w, b->h);
  cairo_clip(cr);
  for (int s = 0; s < c->nseries; s++) {
    const ff_chart_series *S = &c->series[s];
    double rgb[3];
    series_colour(S, s, rgb);
    if (S->band_lo) draw_band(cr, S, b, rgb);
    int style = S->style ? S->style : FF_CHART_LINE;
    if (style & FF_CHART_LINE) {
      int pen = 0;
      for (int k = 0; k < S->n; k++) {
        if (!isfinite(S->x[k]) || !isfinite(S->y[k])) { pen = 0; continue; }
        if (pen) cairo_line_to(cr, px_of(b, S->x[k]), py_of(b, S->y[k]));
        else cairo_move_to(cr, px_of(b, S->x[k]), py_of(b, S->y[k])), pen = 1;
      }
      double dash[2] = {7.0, 4.0};
      cairo_set_dash(cr, dash, S->dashed ? 2 : 0, 0);
      cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      cairo_set_line_width(cr, 2.0);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    }
    if (style & FF_CHART_MARKERS)
      for (int k = 0; k < S->n; k++)
        if (isfinite(S->x[k]) && isfinite(S->y[k])) draw_marker(cr, S->marker, px_of(b, S->x[k]), py_of(b, S->y[k]), rgb);
  }
  cairo_restore(cr);
}

/* Data points of the chart inside a screen rectangle (to place the legend). */
static int points_in(const ff_chart *c, const chart_box *b, double x, double y, double w, double h) {
  int n = 0;
  for (int s = 0; s < c->nseries; s++)
    for (int k = 0; k < c->series[s].n; k++) {
      double px = px_of(b, c->series[s].x[k]), py = py_of(b, c->series[s].y[k]);
      n += px >= x && px <= x + w && py >= y && py <= y + h;
    }
  return n;
}

static void draw_legend(cairo_t *cr, const ff_chart *c, const chart_box *b) {
  ff_text_style st = ff_text(13, 0.0, 0.5);
  int n = 0;
  double tw = 0;
  for (int s = 0; s < c->nseries; s++)
    if (c->series[s].name && c->series[s].name[0]) n++, tw = fmax(tw, ff_text_width(cr, &st, c->series[s].name));
  if (!n || c->legend == FF_LEGEND_NONE) return;
  double w = tw + 56, h = 20.0 * n + 10, best_x = 0, best_y = 0;
  int best = -1;
  for (int corner = 0; corner < 4; corner++) { /* upper right, upper left, lower right, lower left */
    if (c->legend != FF_LEGEND_AUTO && c->legend != FF_LEGEND_UPPER_RIGHT + corner) continue;
    double x = (corner % 2 == 0) ? b->l + b->w - w - 10 : b->l + 10, y = corner < 2 ? b->t + 10 : b->t + b->h - h - 10;
    int k = points_in(c, b, x, y, w, h);
    if (best < 0 || k < best) best = k, best_x = x, best_y = y;
  }
  if (best < 0) return; /* a legend value out of range */
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, best_x, best_y, w, h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  int row = 0;
  for (int s = 0; s < c->nseries; s++) {
    const ff_chart_series *S = &c->series[s];
    if (!S->name || !S->name[0]) continue;
    double rgb[3], y = best_y + 15 + 20 * row++, x = best_x + 8;
    int style = S->style ? S->style : FF_CHART_LINE;
    series_colour(S, s, rgb);
    if (S->band_lo) cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], 0.2), cairo_rectangle(cr, x, y - 6, 32, 12), cairo_fill(cr);
    if (style & FF_CHART_LINE) {
      double dash[2] = {7.0, 4.0};
      cairo_set_dash(cr, dash, S->dashed ? 2 : 0, 0);
      cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, x, y), cairo_line_to(cr, x + 32, y), cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    }
    if (style & FF_CHART_MARKERS) draw_marker(cr, S->marker, x + 16, y, rgb);
    ff_draw_text(cr, x + 42, y, &st, S->name);
  }
}

int ff_chart_write_png(const char *path, const ff_chart *c, ff_chart_frame *frame, ff_ctx *ctx) {
  int err = FF_OK;
  ff_canvas cv = {0};
  FF_TRY(chart_check(c, ctx));
  int W = c->width ? c->width : 900, H = c->height ? c->height : 600;
  FF_TRY(ff_canvas_check_size(W, H, path ? path : "chart", ctx));
  FF_TRY(ff_canvas_open(&cv, W, H, ctx));
  chart_box b;
  chart_layout(c, W, H, &b);
  draw_axes(cv.cr, c, &b);
  draw_series(cv.cr, c, &b);
  draw_legend(cv.cr, c, &b);
  FF_TRY(ff_canvas_write_png(&cv, path, ctx));
  if (frame) {
    frame->sx = b.w / (b.xmax - b.xmin), frame->sy = -b.h / (b.ymax - b.ymin);
    frame->x0 = b.l - frame->sx * b.xmin, frame->y0 = b.t + b.h - frame->sy * b.ymin;
    frame->xmin = b.xmin, frame->xmax = b.xmax, frame->ymin = b.ymin, frame->ymax = b.ymax;
    frame->width = W, frame->height = H;
  }
cleanup:
  ff_canvas_close(&cv);
  return err;
}
