/* Drawing helpers for footfe's pictures (see src/post/draw_private.h) and the colour map of
 * footfe/plot.h. cairo draws into an RGB image that is written as PNG through ff_outfile. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "footfe/io.h"
#include "post/draw_private.h"

/* ------------------------------------------------------------------------------------------ */
/* Colour map: viridis-like, interpolated in CIELAB                                           */

/* sRGB (0..1) <-> CIELAB (D65), IEC 61966-2-1 and CIE 15:2004. */
static double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4); }
static double linear_to_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055; }
static double lab_f(double t) {
  const double d = 6.0 / 29.0;
  return t > d * d * d ? cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}
static double lab_finv(double t) {
  const double d = 6.0 / 29.0;
  return t > d ? t * t * t : 3 * d * d * (t - 4.0 / 29.0);
}
static const double white_d65[3] = {0.95047, 1.0, 1.08883};

static void rgb_to_lab(const double rgb[3], double lab[3]) {
  double r = srgb_to_linear(rgb[0]), g = srgb_to_linear(rgb[1]), b = srgb_to_linear(rgb[2]);
  double X = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  double Y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  double Z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  double fx = lab_f(X / white_d65[0]), fy = lab_f(Y / white_d65[1]), fz = lab_f(Z / white_d65[2]);
  lab[0] = 116 * fy - 16, lab[1] = 500 * (fx - fy), lab[2] = 200 * (fy - fz);
}

static double clamp01(double v) { return v < 0 ? 0 : v > 1 ? 1 : v; }

static void lab_to_rgb(const double lab[3], double rgb[3]) {
  double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
  double X = white_d65[0] * lab_finv(fx), Y = white_d65[1] * lab_finv(fy), Z = white_d65[2] * lab_finv(fz);
  double r = 3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z;
  double g = -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z;
  double b = 0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z;
  rgb[0] = clamp01(linear_to_srgb(clamp01(r)));
  rgb[1] = clamp01(linear_to_srgb(clamp01(g)));
  rgb[2] = clamp01(linear_to_srgb(clamp01(b)));
}

/* matplotlib's viridis (van der Walt & Smith 2015) at t = 0, 1/4, 1/2, 3/4, 1. */
static const unsigned char viridis_anchor[5][3] = {
    {0x44, 0x01, 0x54}, {0x3b, 0x52, 0x8b}, {0x21, 0x91, 0x8c}, {0x5e, 0xc9, 0x62}, {0xfd, 0xe7, 0x25}};

void ff_colormap(double t, int reversed, double rgb[3]) {
  if (!(t >= 0)) t = 0; /* NaN too */
  if (t > 1) t = 1;
  if (reversed) t = 1 - t;
  double u = 4 * t;
  int k = (int)floor(u);
  if (k > 3) k = 3;
  double w = u - k, la[3], lb[3], ca[3], cb[3], lab[3];
  for (int d = 0; d < 3; d++) ca[d] = viridis_anchor[k][d] / 255.0, cb[d] = viridis_anchor[k + 1][d] / 255.0;
  rgb_to_lab(ca, la);
  rgb_to_lab(cb, lb);
  for (int d = 0; d < 3; d++) lab[d] = (1 - w) * la[d] + w * lb[d];
  lab_to_rgb(lab, rgb);
}

/* Blue through light grey to red (Moreland 2009's cool-warm end and mid colours), interpolated in
 * CIELAB: for signed differences, zero in the middle. */
static const unsigned char coolwarm_anchor[3][3] = {{0x3b, 0x4c, 0xc0}, {0xdd, 0xdd, 0xdd}, {0xb4, 0x04, 0x26}};

void ff_colormap_diverging(double t, double rgb[3]) {
  if (!(t >= 0)) t = 0; /* NaN too */
  if (t > 1) t = 1;
  int k = t < 0.5 ? 0 : 1;
  double w = 2 * t - k, la[3], lb[3], ca[3], cb[3], lab[3];
  for (int d = 0; d < 3; d++) ca[d] = coolwarm_anchor[k][d] / 255.0, cb[d] = coolwarm_anchor[k + 1][d] / 255.0;
  rgb_to_lab(ca, la);
  rgb_to_lab(cb, lb);
  for (int d = 0; d < 3; d++) lab[d] = (1 - w) * la[d] + w * lb[d];
  lab_to_rgb(lab, rgb);
}

void ff_palette(int i, double rgb[3]) {
  static const unsigned char okabe_ito[8][3] = {{0, 114, 178}, {213, 94, 0},  {0, 158, 115},  {204, 121, 167},
                                                {230, 159, 0}, {86, 180, 233}, {0, 0, 0},      {240, 228, 66}};
  i %= 8;
  if (i < 0) i += 8;
  for (int d = 0; d < 3; d++) rgb[d] = okabe_ito[i][d] / 255.0;
}

void ff_view_frame_project(const ff_view_frame *f, const double p[3], double *px, double *py) {
  *px = f->cx + f->scale * (p[0] * f->right[0] + p[1] * f->right[1] + p[2] * f->right[2]);
  *py = f->cy - f->scale * (p[0] * f->up[0] + p[1] * f->up[1] + p[2] * f->up[2]);
}

/* ------------------------------------------------------------------------------------------ */
/* Canvas                                                                                     */

int ff_canvas_check_size(int width, int height, const char *what, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CHECK(ctx, width >= 200 && width <= 8000 && height >= 200 && height <= 8000, FF_ERR_INPUT,
           "%s: picture size %d x %d px (expected 200..8000 each)", what, width, height);
cleanup:
  return err;
}

int ff_canvas_open(ff_canvas *c, int width, int height, ff_ctx *ctx) {
  int err = FF_OK;
  memset(c, 0, sizeof(*c));
  c->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  FF_CHECK(ctx, cairo_surface_status(c->surface) == CAIRO_STATUS_SUCCESS, FF_ERR_MEMORY,
           "cannot create a %d x %d picture (%s)", width, height, cairo_status_to_string(cairo_surface_status(c->surface)));
  c->cr = cairo_create(c->surface);
  FF_CHECK(ctx, cairo_status(c->cr) == CAIRO_STATUS_SUCCESS, FF_ERR_MEMORY, "cannot draw (%s)",
           cairo_status_to_string(cairo_status(c->cr)));
  c->width = width, c->height = height;
  cairo_set_source_rgb(c->cr, 1, 1, 1);
  cairo_paint(c->cr);
cleanup:
  if (err) ff_canvas_close(c);
  return err;
}

static cairo_status_t png_to_file(void *closure, const unsigned char *data, unsigned int len) {
  return fwrite(data, 1, len, (FILE *)closure) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int ff_canvas_write_png(ff_canvas *c, const char *path, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  cairo_status_t st = cairo_status(c->cr);
  FF_CHECK(ctx, st == CAIRO_STATUS_SUCCESS, FF_ERR_INTERNAL, "%s: drawing failed (%s)", path, cairo_status_to_string(st));
  cairo_surface_flush(c->surface);
  FF_TRY(ff_outfile_open(&out, path, ctx));
  st = cairo_surface_write_to_png_stream(c->surface, png_to_file, out.fp);
  FF_CHECK(ctx, st == CAIRO_STATUS_SUCCESS, FF_ERR_IO, "%s: cannot write the PNG (%s)", path, cairo_status_to_string(st));
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  ff_outfile_abort(&out);
  return err;
}

void ff_canvas_close(ff_canvas *c) {
  if (c->cr) cairo_destroy(c->cr);
  if (c->surface) cairo_surface_destroy(c->surface);
  memset(c, 0, sizeof(*c));
}

/* ------------------------------------------------------------------------------------------ */
/* Text                                                                                       */

ff_text_style ff_text(double size, double ax, double ay) {
  ff_text_style st = {size, 0, ax, ay, 0.0, 0, {0.1, 0.1, 0.1}};
  return st;
}

static void text_font(cairo_t *cr, const ff_text_style *st) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, st->bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, st->size);
}

double ff_text_width(cairo_t *cr, const ff_text_style *st, const char *s) {
  cairo_text_extents_t e;
  cairo_save(cr);
  text_font(cr, st);
  cairo_text_extents(cr, s, &e);
  cairo_restore(cr);
  return e.x_advance;
}

void ff_draw_text(cairo_t *cr, double x, double y, const ff_text_style *st, const char *s) {
  if (!s || !s[0]) return;
  cairo_save(cr);
  text_font(cr, st);
  cairo_font_extents_t fe;
  cairo_text_extents_t te;
  cairo_font_extents(cr, &fe);
  cairo_text_extents(cr, s, &te);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -st->angle);
  /* Vertical placement by the font's ascent, so that labels of one size line up. */
  double dx = -st->ax * te.x_advance, dy = fe.ascent * (1 - st->ay) - 0.15 * fe.ascent;
  cairo_move_to(cr, dx, dy);
  if (st->halo) {
    cairo_text_path(cr, s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 0.25 * st->size);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_move_to(cr, dx, dy);
  }
  cairo_set_source_rgb(cr, st->rgb[0], st->rgb[1], st->rgb[2]);
  cairo_show_text(cr, s);
  cairo_restore(cr);
}

/* ------------------------------------------------------------------------------------------ */
/* Ticks, colour bar, scale bar                                                               */

static double nice_step(double span, int target) {
  double raw = span / (target > 0 ? target : 1), p = pow(10.0, floor(log10(raw))), m = raw / p;
  return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 2.5 ? 2.5 : m <= 5.0 ? 5.0 : 10.0) * p;
}

int ff_nice_ticks(double lo, double hi, int target, double *first, double *step) {
  if (!(hi > lo)) hi = lo + 1.0;
  double st = nice_step(hi - lo, target);
  double f = ceil(lo / st - 1e-9) * st;
  int n = (int)floor((hi - f) / st + 1e-9) + 1;
  *first = f, *step = st;
  return n > 0 ? n : 0;
}

void ff_format_tick(double v, double step, char *buf, size_t n) {
  int dec = 0; /* the fewest decimals that write the step exactly (0.25 needs 2) */
  while (dec < 8 && fabs(step * pow(10, dec) - round(step * pow(10, dec))) > 1e-6 * step * pow(10, dec)) dec++;
  if (fabs(v) < 1e-9 * step) v = 0.0; /* no "-0" */
  snprintf(buf, n, "%.*f", dec, v);
}

void ff_draw_colorbar(cairo_t *cr, const ff_colorbar *b) {
  const int nstep = 256;
  double span = b->vmax > b->vmin ? b->vmax - b->vmin : 1.0;
  for (int s = 0; s < nstep; s++) {
    double rgb[3];
    if (b->diverging) ff_colormap_diverging((s + 0.5) / nstep, rgb);
    else ff_colormap((s + 0.5) / nstep, b->reversed, rgb);
    double y1 = b->y + b->h * (1.0 - (double)(s + 1) / nstep), y0 = b->y + b->h * (1.0 - (double)s / nstep);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_rectangle(cr, b->x, floor(y1), b->w, ceil(y0) - floor(y1));
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, b->x + 0.5, b->y + 0.5, b->w - 1, b->h - 1);
  cairo_stroke(cr);
  double first, step;
  int n = ff_nice_ticks(b->vmin, b->vmin + span, 6, &first, &step);
  ff_text_style st = ff_text(12, 0.0, 0.5);
  for (int t = 0; t < n; t++) {
    double v = first + t * step, y = b->y + b->h * (1.0 - (v - b->vmin) / span);
    char buf[32];
    cairo_move_to(cr, b->x + b->w, y);
    cairo_line_to(cr, b->x + b->w + 5, y);
    cairo_stroke(cr);
    ff_format_tick(v, step, buf, sizeof(buf));
    ff_draw_text(cr, b->x + b->w + 8, y, &st, buf);
  }
  /* The label starts over the bar, moved left as far as it must to stay inside the picture. */
  ff_text_style lt = ff_text(13, 0.0, 1.0);
  double room = cairo_image_surface_get_width(cairo_get_target(cr)) - 6.0 - ff_text_width(cr, &lt, b->label ? b->label : "");
  ff_draw_text(cr, fmin(b->x, room), b->y - 10, &lt, b->label);
}

double ff_nice_length(double want) {
  if (!(want > 0)) return 1.0;
  double p = pow(10.0, floor(log10(want))), m = want / p;
  return (m < 2.0 ? 1.0 : m < 5.0 ? 2.0 : 5.0) * p;
}

void ff_draw_scalebar(cairo_t *cr, double x, double y, double px_per_mm, double len_mm) {
  double L = len_mm * px_per_mm;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x, y - 5);
  cairo_line_to(cr, x, y);
  cairo_line_to(cr, x + L, y);
  cairo_line_to(cr, x + L, y - 5);
  cairo_stroke(cr);
  char buf[32];
  snprintf(buf, sizeof(buf), "%g mm", len_mm);
  ff_text_style st = ff_text(12, 0.5, 0.0);
  ff_draw_text(cr, x + 0.5 * L, y + 4, &st, buf);
}
