/* CSV files of the plantar post-processing (see footfe/plantar.h, docs/plantar.md):
 * plantar_pressure.csv (one row per sensor), regions.csv (one row per plantar region) and
 * sip.csv (one row per parameter and state). Each starts with '#' lines stating units and
 * conventions; written atomically through ff_outfile (footfe/io.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "footfe/io.h"
#include "post/plantar_private.h"


static void pressure_header(FILE *fp, const ff_plantar_grid *g) {
  fprintf(fp, "# footfe plantar pressure on a grid of square sensors (docs/plantar.md)\n");
  fprintf(fp, "# x_mm, y_mm: sensor centre (mm) in the ground plane: x heel -> toes, y medial (right foot)\n");
  fprintf(fp, "# pressure: mean normal pressure over the sensor, in MPa (N/mm^2) and kPa; contact: 1 if above the threshold\n");
  fprintf(fp, "# coverage: fraction of the sensor under skin faces; region: the plantar region of the sensor (empty: none)\n");
  if (g->shear) fprintf(fp, "# shear_x_mpa, shear_y_mpa: mean tangential traction over the sensor (MPa)\n");
  fprintf(fp, "# pitch_mm = %.9g, sensor (0,0) corner_mm = (%.9g, %.9g), nx = %d, ny = %d, threshold_mpa = %.9g\n",
          g->pitch, g->x0, g->y0, g->nx, g->ny, g->threshold);
  if (g->grid_force > 0)
    fprintf(fp, "# force_n = %.9g (sum of nodal forces), grid_force_n = %.9g, contact_area_mm2 = %.9g, "
                "cop_mm = (%.9g, %.9g), peak_mpa = %.9g\n",
            g->force, g->grid_force, g->contact_area, g->cop[0], g->cop[1], g->peak);
  else
    fprintf(fp, "# force_n = %.9g (sum of nodal forces), grid_force_n = %.9g, contact_area_mm2 = %.9g, "
                "cop_mm = none (no pressure), peak_mpa = %.9g\n",
            g->force, g->grid_force, g->contact_area, g->peak);
  fprintf(fp, "x_mm,y_mm,i,j,pressure_mpa,pressure_kpa,contact,coverage,region%s\n",
          g->shear ? ",shear_x_mpa,shear_y_mpa" : "");
}

int ff_plantar_write_csv(const char *path, const ff_plantar_grid *g, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_CHECK(ctx, g && g->pressure, FF_ERR_INPUT, "%s: no plantar grid to write", path ? path : "(null)");
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *fp = out.fp;
  pressure_header(fp, g);
  for (long k = 0; k < (long)g->nx * g->ny; k++) {
    double x, y;
    ff_plantar_sensor_centre(g, k, &x, &y);
    fprintf(fp, "%.9g,%.9g,%ld,%ld,%.9g,%.9g,%d,%.6g,", x, y, k % g->nx, k / g->nx, g->pressure[k],
            1e3 * g->pressure[k], g->contact[k], g->coverage[k]);
    if (g->region[k] >= 0) ff_csv_put_text(fp, g->regions[g->region[k]].name);
    if (g->shear) fprintf(fp, ",%.9g,%.9g", g->shear[2 * k], g->shear[2 * k + 1]);
    fputc('\n', fp);
  }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  ff_outfile_abort(&out);
  return err;
}

static void region_row(FILE *fp, const char *name, const ff_plantar_region *r) {
  ff_csv_put_text(fp, name);
  fprintf(fp, ",%.9g,%.9g,%.9g,%.9g,%.9g,", r->force, r->share, r->peak, 1e3 * r->peak, r->contact_area);
  if (r->grid_force > 0) fprintf(fp, "%.9g,%.9g", r->cop[0], r->cop[1]);
  else fputc(',', fp);
  fputc('\n', fp);
}

int ff_plantar_write_regions_csv(const char *path, const ff_plantar_grid *g, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_CHECK(ctx, g && g->pressure, FF_ERR_INPUT, "%s: no plantar grid to write", path ? path : "(null)");
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *fp = out.fp;
  fprintf(fp, "# footfe loads per plantar region (docs/plantar.md)\n");
  fprintf(fp, "# force_n: sum of the nodal normal contact forces labelled with the region (N); share: of the total force\n");
  fprintf(fp, "# peak: largest sensor pressure of the region (MPa, kPa); contact_area_mm2: its sensors above %.9g MPa\n",
          g->threshold);
  fprintf(fp, "# cop_x_mm, cop_y_mm: centre of pressure of the region's sensors (mm; empty without pressure); "
              "sensor pitch %.9g mm\n", g->pitch);
  fprintf(fp, "region,force_n,share,peak_mpa,peak_kpa,contact_area_mm2,cop_x_mm,cop_y_mm\n");
  for (int r = 0; r < g->nregion; r++) region_row(fp, g->regions[r].name, &g->regions[r]);
  ff_plantar_region none = {.force = g->force_unlabelled,
                            .share = g->force > 0 ? g->force_unlabelled / g->force : 0.0};
  region_row(fp, "(none)", &none);
  ff_plantar_region total = {.force = g->force, .share = g->force > 0 ? 1.0 : 0.0,
                             .peak = g->peak, .contact_area = g->contact_area, .grid_force = g->grid_force,
                             .cop = {g->cop[0], g->cop[1]}};
  region_row(fp, "(total)", &total);
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  ff_outfile_abort(&out);
  return err;
}

int ff_sip_write_csv(const char *path, int n, const char *const *subphase, const ff_sip *sip, ff_ctx *ctx) {
  int err = FF_OK;
  ff_outfile out = {0};
  FF_CHECK(ctx, n >= 0 && (n == 0 || (subphase && sip)), FF_ERR_INPUT, "%s: no SIP to write", path ? path : "(null)");
  FF_TRY(ff_outfile_open(&out, path, ctx));
  FILE *fp = out.fp;
  fprintf(fp, "# footfe Stress Intensity Parameters (seed 001 eqs. 3-7; docs/plantar.md), dimensionless\n");
  fprintf(fp, "# h heel sharpness, m arch minimum, f metatarsal-head pressure, e_h / e_mh COP eccentricity (+ medial)\n");
  fprintf(fp, "# value empty: the parameter is absent for that state (note says why)\n");
  fprintf(fp, "parameter,subphase,value,note\n");
  for (int k = 0; k < FF_NSIP; k++)
    for (int s = 0; s < n; s++) {
      fprintf(fp, "%s,", ff_sip_name((ff_sip_kind)k));
      ff_csv_put_text(fp, subphase[s]);
      if (sip[s].defined[k]) fprintf(fp, ",%.9g,\n", sip[s].value[k]);
      else {
        fputs(",,", fp);
        ff_csv_put_text(fp, sip[s].why[k]);
        fputc('\n', fp);
      }
    }
  FF_TRY(ff_outfile_commit(&out, ctx));
cleanup:
  ff_outfile_abort(&out);
  return err;
}
