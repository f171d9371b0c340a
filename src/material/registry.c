/* The registry of material laws: one line per law (see footfe/material.h). */
#include "material_private.h"

static const ff_solid_ops *const solid_laws[] = {
    &ff_solid_linear_elastic,
    &ff_solid_svk,
    &ff_solid_neo_hookean,
    &ff_solid_fat_pad,
    NULL,
};

static const ff_rod_ops *const rod_laws[] = {
    &ff_rod_linear,
    &ff_rod_tension_only_linear,
    &ff_rod_ligament_cubic,
    NULL,
};

const ff_solid_ops *ff_solid_find(const char *name) {
  for (int i = 0; name && solid_laws[i]; i++)
    if (ff_strcasecmp(solid_laws[i]->name, name) == 0) return solid_laws[i];
  return NULL;
}

const ff_rod_ops *ff_rod_find(const char *name) {
  for (int i = 0; name && rod_laws[i]; i++)
    if (ff_strcasecmp(rod_laws[i]->name, name) == 0) return rod_laws[i];
  return NULL;
}

const ff_solid_ops *const *ff_solid_list(void) { return solid_laws; }
const ff_rod_ops *const *ff_rod_list(void) { return rod_laws; }
