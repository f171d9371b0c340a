/* footfe pictures: a perceptual colour map, a line/scatter chart and a 3-D surface view, each
 * written to a PNG (cairo). Independent of the solver: every input is a plain array. The library
 * never prints; errors come back as FF_ERR_* with the message in the context. Units of the 3-D
 * view: mm; the foot frame x heel -> toes (anterior), y medial, z up (right foot).
 * docs/plantar.md, "Pictures", says how to read them. */
#ifndef FOOTFE_PLOT_H
#define FOOTFE_PLOT_H

#include "footfe/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The colour of t in [0, 1] (clamped; NaN gives t = 0) on footfe's viridis-like map: dark
 * blue-violet (t = 0) through blue and green to yellow (t = 1), interpolated in CIELAB between
 * five anchor colours of matplotlib's viridis, so lightness rises monotonically and evenly.
 * rgb in [0, 1]. reversed != 0 reads the map from yellow (t = 0) to violet (t = 1). */
void ff_colormap(double t, int reversed, double rgb[3]);
/* A diverging map for signed values (a difference, zero at t = 1/2): blue (t = 0) through light
 * grey to red (t = 1), perceptually even (interpolated in CIELAB). */
void ff_colormap_diverging(double t, double rgb[3]);

/* The i-th colour of an 8-colour qualitative palette safe for colour-blind readers (Okabe & Ito
 * 2008, "Color Universal Design"), ordered for lines on white: blue, vermillion, bluish green,
 * reddish purple, orange, sky blue, black, yellow; i wraps. The
 * chart's series colours. */
void ff_palette(int i, double rgb[3]);

/* Where a picture put the model: pixel (px, py) of a model point p, with py downwards, is
 *   px = cx + scale * dot(p, right),  py = cy - scale * dot(p, up)
 * and `toward` = right x up points from the model to the viewer (3-D view) or out of the page.
 * For the footprint (2-D, z = 0) the third components are 0 except toward. */
typedef struct ff_view_frame {
  double right[3], up[3], toward[3]; /* unit vectors of the model frame */
  double scale;                      /* pixels per mm */
  double cx, cy;                     /* pixel of the model origin */
  int width, height;                 /* size of the picture (px) */
} ff_view_frame;

/* Pixel of a model point p (3 components) in a frame. */
void ff_view_frame_project(const ff_view_frame *f, const double p[3], double *px, double *py);

/* ---------------------------------------------------------------------------------------- */
/* Line / scatter chart                                                                       */

typedef enum { FF_CHART_LINE = 1, FF_CHART_MARKERS = 2, FF_CHART_LINE_MARKERS = 3 } ff_chart_style;
typedef enum {
  FF_MARKER_CIRCLE = 0, FF_MARKER_SQUARE, FF_MARKER_TRIANGLE, FF_MARKER_DIAMOND, FF_MARKER_CROSS
} ff_marker;

/* One series. A NaN in y (or x) breaks the line there. */
typedef struct ff_chart_series {
  const char *name;       /* legend entry; NULL or "" leaves the series out of the legend */
  int n;                  /* points */
  const double *x, *y;    /* n values each */
  const double *band_lo;  /* optional, n values: a band shaded between band_lo and band_hi (a */
  const double *band_hi;  /*   measured mean +- sd, say) in the series colour; NULL = none */
  ff_chart_style style;   /* 0 (unset) = FF_CHART_LINE */
  ff_marker marker;       /* marker shape (style with markers) */
  int colour;             /* index into the palette (8 colour-blind-safe colours); < 0: the
                             series' own index */
  int dashed;             /* 1: dashed line */
} ff_chart_series;

typedef enum {
  FF_LEGEND_AUTO = 0, FF_LEGEND_UPPER_RIGHT, FF_LEGEND_UPPER_LEFT, FF_LEGEND_LOWER_RIGHT, FF_LEGEND_LOWER_LEFT,
  FF_LEGEND_NONE
} ff_legend;

typedef struct ff_chart {
  const char *title;      /* title line above the plot (may be NULL) */
  const char *xlabel;     /* axis labels with their units, e.g. "stance (%)" */
  const char *ylabel;
  int nseries;
  const ff_chart_series *series;
  double xmin, xmax;      /* axis range; xmin == xmax (e.g. both 0): from the data, widened */
  double ymin, ymax;      /*   to round tick values */
  int width, height;      /* picture size (px); 0 = 900 x 600 */
  int legend;             /* an ff_legend: where the legend goes; FF_LEGEND_AUTO (0) = the corner
                             of the plot that hides the fewest data points */
} ff_chart;

/* Where the chart put its data: pixel px = x0 + sx * x, py = y0 + sy * y (sy < 0). */
typedef struct ff_chart_frame {
  double sx, sy, x0, y0;
  double xmin, xmax, ymin, ymax; /* the axis ranges drawn */
  int width, height;
} ff_chart_frame;

/* Draw the chart into a PNG at path (written atomically, see footfe/io.h). frame (may be NULL)
 * receives the data-to-pixel map. FF_ERR_INPUT for an empty chart, a series with n < 1 or
 * without x/y, non-finite axis limits or a picture size outside 200..8000 px. */
int ff_chart_write_png(const char *path, const ff_chart *c, ff_chart_frame *frame, ff_ctx *ctx);

/* ---------------------------------------------------------------------------------------- */
/* 3-D surface view                                                                           */

/* Named orthographic views of the foot (right foot, foot frame). The viewer looks from:
 *   medial    +y (toes to the left,  up = +z)     lateral   -y (toes to the right, up = +z)
 *   dorsal    +z (toes to the right, up = +y)     plantar   -z (toes to the right, up = -y)
 *   anterior  +x (medial to the right, up = +z)   posterior -x (medial to the left, up = +z) */
typedef enum {
  FF_VIEW_MEDIAL = 0, FF_VIEW_LATERAL, FF_VIEW_DORSAL, FF_VIEW_PLANTAR, FF_VIEW_ANTERIOR,
  FF_VIEW_POSTERIOR, FF_NVIEW
} ff_view;

/* "medial", ..., "posterior" for a view; NULL if out of range. */
const char *ff_view_name(ff_view v);
/* The view called name (case-insensitive); FF_ERR_INPUT naming the six names otherwise. */
int ff_view_from_name(const char *name, ff_view *v, ff_ctx *ctx);

/* A surface of quads and triangles. */
typedef struct ff_view_surface {
  int nnode;
  const double *xyz;      /* 3*nnode node coordinates (mm) */
  int nface;
  const int *face;        /* 4*nface node indices (0-based); a triangle has face[4f+3] = -1 */
  const double *value;    /* the scalar: nface values (per face) or nnode values (per node, a
                             face shows the mean of its nodes); NULL = no scalar (grey) */
  int value_per_node;     /* 1: value is per node */
} ff_view_surface;

/* An arrow drawn on top of the surface: from origin along vector * arrow_scale (or ending at
 * origin, see ff_view_opts.arrow_head_at_origin). */
typedef struct ff_view_arrow {
  double origin[3];       /* mm */
  double vector[3];       /* the load (N, or any unit: arrow_scale converts it to mm) */
  const char *label;      /* text at the tip (may be NULL) */
} ff_view_arrow;

typedef struct ff_view_opts {
  ff_view view;
  const char *title;       /* title line (may be NULL) */
  const char *value_label; /* colour-bar label with unit, e.g. "von Mises stress (MPa)" */
  double vmin, vmax;       /* colour range; vmin == vmax: the data range */
  int width, height;       /* picture size (px); 0 = 1000 x 700 */
  int narrow;
  const ff_view_arrow *arrows;  /* narrow arrows (may be NULL) */
  double arrow_scale;      /* mm of arrow per unit of vector; 0 = the longest arrow is 30 % of
                              the surface's largest extent */
  int arrow_head_at_origin;/* 1: arrows end at their origin (a load pushing onto its point of
                              application); 0: they start there. An arrow along the line of
                              sight is a circle with a dot (towards the viewer) or a cross */
  int edges;               /* 1: outline every face (thin dark lines) */
  int diverging;           /* 1: the diverging colour map (signed values such as a difference) */
} ff_view_opts;

/* Defaults: medial view, 1000 x 700, data range, no arrows, no edges. */
void ff_view_opts_default(ff_view_opts *o);

/* Draw the surface from o->view (orthographic, painter's algorithm: faces sorted by the depth of
 * their centroid and drawn far to near; flat shading lit from the viewer, colour times
 * 0.35 + 0.65 |n . toward|), a colour bar, a scale bar in mm, an orientation key naming the
 * anatomical directions, the arrows on top and the title, into a PNG at path (atomic).
 * frame (may be NULL) receives the projection. FF_ERR_INPUT for bad indices, non-finite
 * coordinates or values, an empty surface, a bad view or picture size. */
int ff_view_write_png(const char *path, const ff_view_surface *s, const ff_view_opts *o, ff_view_frame *frame,
                      ff_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
