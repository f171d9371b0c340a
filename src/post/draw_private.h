/* Drawing helpers shared by footfe's pictures (src/post/draw.c): a canvas that is written to a PNG
 * atomically, text, tick values, a colour bar and a scale bar. cairo appears only in src/post. */
#ifndef FF_POST_DRAW_PRIVATE_H
#define FF_POST_DRAW_PRIVATE_H

#include <cairo.h>

#include "footfe/plot.h"

/* A white RGB image. */
typedef struct ff_canvas {
  cairo_surface_t *surface;
  cairo_t *cr;
  int width, height;
} ff_canvas;

/* FF_ERR_INPUT unless 200 <= width, height <= 8000 (what names the picture: `what`). */
int ff_canvas_check_size(int width, int height, const char *what, ff_ctx *ctx);
int ff_canvas_open(ff_canvas *c, int width, int height, ff_ctx *ctx);
/* Write the canvas to path (temporary name, then rename; FF_ERR_IO on failure). */
int ff_canvas_write_png(ff_canvas *c, const char *path, ff_ctx *ctx);
void ff_canvas_close(ff_canvas *c);

/* Text at (x, y) aligned by ax (0 left, 0.5 centre, 1 right) and ay (0 top, 0.5 middle, 1
 * baseline-ish bottom), size in px, rotated by angle (radians, counter-clockwise on screen).
 * halo != 0 draws a white outline first (text over a picture). */
typedef struct ff_text_style {
  double size;
  int bold;
  double ax, ay;
  double angle;
  int halo;
  double rgb[3];
} ff_text_style;
ff_text_style ff_text(double size, double ax, double ay);
void ff_draw_text(cairo_t *cr, double x, double y, const ff_text_style *st, const char *s);
double ff_text_width(cairo_t *cr, const ff_text_style *st, const char *s);

/* Round tick values covering [lo, hi]: the first tick, the step (1, 2, 2.5 or 5 x 10^k) and the count,
 * aiming at about `target` intervals. */
int ff_nice_ticks(double lo, double hi, int target, double *first, double *step);
/* A tick value as text with as many decimals as the step needs. */
void ff_format_tick(double v, double step, char *buf, size_t n);

/* Colour-bar appearance: values vmin..vmax on a vertical bar at (x, y) of size w x h (px),
 * ticks and labels on its right, the label above it. */
typedef struct ff_colorbar {
  double x, y, w, h;
  double vmin, vmax;
  int reversed;           /* passed to ff_colormap */
  int diverging;          /* 1: ff_colormap_diverging instead (reversed ignored) */
  const char *label;
} ff_colorbar;
void ff_draw_colorbar(cairo_t *cr, const ff_colorbar *b);

/* A horizontal scale bar of len_mm at scale px/mm, left end at (x, y), labelled "<len> mm". */
void ff_draw_scalebar(cairo_t *cr, double x, double y, double px_per_mm, double len_mm);
/* A round scale-bar length (1, 2 or 5 x 10^k mm) near `want` mm. */
double ff_nice_length(double want);


#endif
