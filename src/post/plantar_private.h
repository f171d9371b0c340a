/* Internals shared by the plantar post-processing files (src/post/plantar_*.c). */
#ifndef FF_POST_PLANTAR_PRIVATE_H
#define FF_POST_PLANTAR_PRIVATE_H

#include "footfe/plantar.h"

/* Fill g->regions from the nodal labels of c and the sensor labels already in g. */
int ff_plantar_regions_summarize(const ff_plantar_contact *c, ff_plantar_grid *g, ff_ctx *ctx);

/* Centre of sensor k (mm). */
static inline void ff_plantar_sensor_centre(const ff_plantar_grid *g, long k, double *x, double *y) {
  *x = g->x0 + ((double)(k % g->nx) + 0.5) * g->pitch;
  *y = g->y0 + ((double)(k / g->nx) + 0.5) * g->pitch;
}

#endif
