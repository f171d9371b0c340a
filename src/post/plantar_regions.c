/* Loads per plantar region (see footfe/plantar.h): the force of a region is the exact sum of the
 * nodal forces labelled with it (what the contact carries there, independent of the grid); its
 * peak pressure, contact area and centre of pressure come from the sensors labelled with it. */
#include <string.h>

#include "post/plantar_private.h"

int ff_plantar_region_index(const ff_plantar_grid *g, const char *name) {
  if (!name) return -1;
  for (int r = 0; r < g->nregion; r++)
    if (strcmp(g->regions[r].name, name) == 0) return r;
  return -1;
}

static void regions_from_nodes(const ff_plantar_contact *c, ff_plantar_grid *g) {
  g->force_unlabelled = 0.0;
  for (int i = 0; i < c->nnode; i++) {
    int r = c->region ? c->region[i] : -1;
    if (r >= 0) g->regions[r].force += c->force[i];
    else g->force_unlabelled += c->force[i];
  }
  for (int r = 0; r < g->nregion; r++) g->regions[r].share = g->force > 0 ? g->regions[r].force / g->force : 0.0;
}

static void regions_from_sensors(ff_plantar_grid *g) {
  long ns = (long)g->nx * g->ny;
  double s2 = g->pitch * g->pitch;
  for (long k = 0; k < ns; k++) {
    int r = g->region[k];
    if (r < 0) continue;
    ff_plantar_region *R = &g->regions[r];
    R->nsensor++;
    R->ncontact += g->contact[k];
    R->grid_force += g->pressure[k] * s2;
    R->cop[0] += g->moment[2 * k], R->cop[1] += g->moment[2 * k + 1];
    if (R->peak_sensor < 0 || g->pressure[k] > R->peak) R->peak = g->pressure[k], R->peak_sensor = (int)k;
  }
  for (int r = 0; r < g->nregion; r++) {
    ff_plantar_region *R = &g->regions[r];
    R->contact_area = R->ncontact * s2;
    if (R->grid_force > 0) R->cop[0] /= R->grid_force, R->cop[1] /= R->grid_force;
    else R->cop[0] = R->cop[1] = 0.0;
  }
}

int ff_plantar_regions_summarize(const ff_plantar_contact *c, ff_plantar_grid *g, ff_ctx *ctx) {
  int err = FF_OK;
  FF_CALLOC(ctx, g->regions, c->nregion);
  g->nregion = c->nregion;
  for (int r = 0; r < c->nregion; r++) {
    FF_TRY(ff_strdup(c->region_names[r], &g->regions[r].name, ctx));
    g->regions[r].peak_sensor = -1;
  }
  regions_from_nodes(c, g);
  regions_from_sensors(g);
cleanup:
  return err;
}
