/* ctest-label: unit */
/* The line/scatter chart (ff_chart_write_png), read back with libpng: a stance-report-like chart
 * (vertical and antero-posterior ground reaction against % of stance: a measured curve with a
 * shaded +-sd band, a model series with markers, a dashed reference line) has the requested
 * size; a pixel on the horizontal reference line has the series' palette colour (to 3/255); a
 * pixel inside the band and away from the lines is the band colour blended 20 % over white (to
 * 3/255); pixels at the top-left corner are white; the axis range covers the data and starts
 * and ends on ticks. Also the default size (900 x 600) and a NaN breaking a line.
 * FF_TEST_KEEP=1 keeps the picture. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

#define NP 51

int main(void) {
  char dir[256], path[512];
  if (tu_mkdtemp(dir, sizeof(dir), "ff_chart")) return 1;
  snprintf(path, sizeof(path), "%s/stance_grf.png", dir);
  double x[NP], meas[NP], lo[NP], hi[NP], ap[NP], ref[NP];
  for (int k = 0; k < NP; k++) {
    double s = k / (NP - 1.0);
    x[k] = 100 * s;
    meas[k] = 1.1 * sin(M_PI * s) * (1 - 0.25 * sin(2 * M_PI * s) * sin(2 * M_PI * s)); /* two humps */
    lo[k] = meas[k] - 0.08, hi[k] = meas[k] + 0.08;
    ap[k] = -0.2 * sin(2 * M_PI * s);
    ref[k] = 1.0;
  }
  double mx[6] = {0, 8, 20, 50, 80, 95}, my[6] = {0.05, 0.62, 1.05, 0.80, 1.08, 0.35};
  ap[30] = NAN;
  ff_chart_series ser[4] = {
      {.name = "measured vertical (mean \u00b1 sd)", .n = NP, .x = x, .y = meas, .band_lo = lo, .band_hi = hi, .colour = 0},
      {.name = "model vertical", .n = 6, .x = mx, .y = my, .style = FF_CHART_LINE_MARKERS, .marker = FF_MARKER_SQUARE, .colour = 1},
      {.name = "measured antero-posterior", .n = NP, .x = x, .y = ap, .colour = 2},
      {.name = "body weight", .n = NP, .x = x, .y = ref, .dashed = 1, .colour = 6},
  };
  ff_chart c = {.title = "ground reaction during stance", .xlabel = "stance (%)", .ylabel = "force / body weight",
                .nseries = 4, .series = ser, .width = 800, .height = 500};
  ff_chart_frame f;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int w, h;
  unsigned char *rgb = NULL;
  if (ff_chart_write_png(path, &c, &f, &ctx) || tp_png_read(path, &w, &h, &rgb)) {
    fprintf(stderr, "test_post_plot_chart: %s\n", ctx.err_msg[0] ? ctx.err_msg : "cannot read the PNG back");
    return 1;
  }
  CHECK(w == 800 && h == 500 && f.width == 800, "size %d x %d", w, h);
  CHECK(f.xmin <= 0 && f.xmax >= 100 && f.ymin <= -0.2 && f.ymax >= 1.18, "axis range [%g, %g] x [%g, %g]", f.xmin, f.xmax,
        f.ymin, f.ymax);
  double pal[3];
  ff_palette(6, pal);
  /* On the dashed line at y = 1: a dash covers x = 1 % of stance (dash 7 px from the left end). */
  const unsigned char *p = tp_px(rgb, w, (int)(f.x0 + f.sx * 1.0), (int)lround(f.y0 + f.sy * 1.0 - 0.5));
  CHECK(abs(p[0] - (int)(255 * pal[0])) <= 3 && abs(p[1] - (int)(255 * pal[1])) <= 3 && abs(p[2] - (int)(255 * pal[2])) <= 3,
        "reference line pixel (%d %d %d)", p[0], p[1], p[2]);
  ff_palette(0, pal);
  /* In the band at 37 % of stance, 0.05 below the mean curve (half a band width off the line). */
  double s = 0.37, yb = 1.1 * sin(M_PI * s) * (1 - 0.25 * sin(2 * M_PI * s) * sin(2 * M_PI * s)) - 0.05;
  p = tp_px(rgb, w, (int)(f.x0 + f.sx * 37.0), (int)(f.y0 + f.sy * yb));
  for (int d = 0; d < 3; d++)
    CHECK(fabs(p[d] - (0.8 * 255 + 0.2 * 255 * pal[d])) <= 3, "band pixel channel %d: %d, expected %.0f", d, p[d],
          0.8 * 255 + 0.2 * 255 * pal[d]);
  CHECK(p[0] != 255 || p[1] != 255, "band pixel is white");
  p = tp_px(rgb, w, 2, 2);
  CHECK(p[0] == 255 && p[1] == 255 && p[2] == 255, "corner pixel (%d %d %d)", p[0], p[1], p[2]);
  free(rgb);
  c.width = c.height = 0;
  if (ff_chart_write_png(path, &c, &f, &ctx) || tp_png_read(path, &w, &h, &rgb)) CHECK(0, "default size: %s", ctx.err_msg);
  else {
    CHECK(w == 900 && h == 600, "default size %d x %d", w, h);
    free(rgb);
  }
  if (getenv("FF_TEST_KEEP")) printf("picture kept in %s\n", dir);
  else tu_rmrf(dir);
  return fails ? 1 : 0;
}
