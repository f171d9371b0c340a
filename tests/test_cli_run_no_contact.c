/* footfe run on a case whose loads do not press the foot onto the ground (docs/cases.md,
 * "Nothing on the ground"): the toe-off case with TA's 267 N as its only load, the shank holding
 * the talus in every direction. TA pulls the midfoot up at the medial cuneiform, so at the
 * solution no skin node touches the plane. The solve converges and the outputs say that nothing
 * touches instead of failing or inventing a footprint: exit 0; a warning that no skin node
 * touches; summary.json with the ground reaction 0 N, the plantar vertical force and contact area
 * 0, no centre of pressure (null) and every SIP null; plantar_pressure.csv with every sensor at 0
 * and no centre of pressure in its header; regions.csv with every region at 0 N; the pressure
 * picture and the report written, the report saying that nothing touches the ground. The balance
 * (ground plus the ankle hold against the applied load) holds to 1e-6 of the load.
 * ctest-label: unit
 * ctest-timeout: 600 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const cJSON *get(const cJSON *o, const char *a, const char *b) {
  const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
  return b ? cJSON_GetObjectItemCaseSensitive(x, b) : x;
}

static double num(const cJSON *o, const char *a, const char *b) {
  const cJSON *v = get(o, a, b);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

int main(void) {
  const char *exe = getenv("FF_FOOTFE");
  if (!exe) {
    fprintf(stderr, "FF_FOOTFE not set\n");
    return 1;
  }
  static char text[1 << 20];
  char tmp[256], cmd[4096], path[768], dst[512], out[512];
  if (tu_mkdtemp(tmp, sizeof(tmp), "ff_cli_nocontact")) return 1;
  /* Every load line but TA's taken out. */
  CHECK(tu_case_copy(FF_SOURCE_DIR, "toe_off", tmp, "ta_only", "/^  - {load: /{/{load: TA,/!d}", dst, sizeof(dst)) == 0,
        "could not write %s", dst);
  snprintf(cmd, sizeof(cmd), "test $(grep -c '^  - {load: ' '%s') -eq 1 && grep -q '{load: TA,' '%s'", dst, dst);
  CHECK(tu_run(cmd) == 0, "%s: expected TA as the only load", dst);

  snprintf(out, sizeof(out), "%s/out", tmp);
  snprintf(path, sizeof(path), "%s/run.log", tmp);
  snprintf(cmd, sizeof(cmd), "'%s' run '%s' --h 4 -o '%s' > '%s' 2>&1", exe, dst, out, path);
  int rc = tu_run(cmd);
  tu_read_text(path, text, sizeof(text));
  CHECK(rc == 0, "TA only: exit %d\n%s", rc, text);
  CHECK(strstr(text, "no skin node touches the ground at the solution") != NULL, "no warning that nothing touches:\n%s",
        text);

  snprintf(path, sizeof(path), "%s/summary.json", out);
  tu_read_text(path, text, sizeof(text));
  cJSON *S = cJSON_Parse(text);
  CHECK(S != NULL, "%s: not JSON", path);
  if (S) {
    CHECK(cJSON_IsTrue(get(S, "converged", NULL)), "not converged");
    const cJSON *g = get(S, "reactions", "ground_N"), *app = get(S, "reactions", "applied_loads_N");
    const cJSON *hold = get(S, "reactions", "ankle_hold_force_N");
    for (int i = 0; i < 3; i++) {
      const double gi = cJSON_GetArrayItem(g, i)->valuedouble, ai = cJSON_GetArrayItem(app, i)->valuedouble,
                   hi = cJSON_GetArrayItem(hold, i)->valuedouble;
      CHECK(gi == 0.0, "ground reaction[%d] %g N, expected 0", i, gi);
      CHECK(fabs(ai + hi + gi) <= 1e-6 * 267.0, "balance[%d]: applied %g + hold %g + ground %g", i, ai, hi, gi);
    }
    CHECK(num(S, "plantar", "vertical_force_N") == 0.0 && num(S, "plantar", "contact_area_mm2") == 0.0 &&
              num(S, "plantar", "peak_pressure_MPa") == 0.0,
          "plantar force, area or peak not 0");
    CHECK(cJSON_IsNull(get(S, "plantar", "centre_of_pressure_mm")), "a centre of pressure without pressure");
    const cJSON *sip = get(S, "plantar", "sip"), *v;
    int nsip = 0;
    cJSON_ArrayForEach(v, sip) {
      CHECK(cJSON_IsNull(v), "SIP %s given without contact", v->string);
      nsip++;
    }
    CHECK(nsip == 5, "%d SIP entries, expected 5", nsip);
    cJSON_Delete(S);
  }

  /* Every sensor at zero; no centre of pressure in the header. */
  snprintf(path, sizeof(path), "%s/plantar_pressure.csv", out);
  FILE *fp = fopen(path, "r");
  CHECK(fp != NULL, "%s missing", path);
  if (fp) {
    char line[1024];
    int rows = 0, nonzero = 0, header_none = 0;
    while (fgets(line, sizeof(line), fp)) {
      if (line[0] == '#') {
        header_none |= strstr(line, "cop_mm = none") != NULL;
        continue;
      }
      if (!strncmp(line, "x_mm", 4)) continue;
      double x, y, p, pk;
      int i, j;
      if (sscanf(line, "%lf,%lf,%d,%d,%lf,%lf", &x, &y, &i, &j, &p, &pk) == 6) {
        rows++;
        nonzero += p != 0.0;
      }
    }
    fclose(fp);
    CHECK(rows > 100 && nonzero == 0, "%s: %d sensors, %d not zero (expected the sole's grid at zero)", path, rows,
          nonzero);
    CHECK(header_none, "%s: the header gives a centre of pressure", path);
  }
  snprintf(path, sizeof(path), "%s/regions.csv", out);
  fp = fopen(path, "r");
  CHECK(fp != NULL, "%s missing", path);
  if (fp) {
    char line[1024];
    int rows = 0, nonzero = 0;
    while (fgets(line, sizeof(line), fp)) {
      if (line[0] == '#' || !strncmp(line, "region,", 7)) continue;
      const char *c = strchr(line, ',');
      if (!c) continue;
      rows++;
      nonzero += atof(c + 1) != 0.0;
    }
    fclose(fp);
    CHECK(rows >= 12 && nonzero == 0, "%s: %d regions, %d with force", path, rows, nonzero);
  }
  struct stat sb;
  snprintf(path, sizeof(path), "%s/plantar_pressure.png", out);
  CHECK(stat(path, &sb) == 0 && sb.st_size > 1000, "%s missing", path);
  snprintf(path, sizeof(path), "%s/report.md", out);
  tu_read_text(path, text, sizeof(text));
  CHECK(strstr(text, "nothing touches the ground") != NULL, "%s does not say that nothing touches the ground", path);
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmp);
  tu_run(cmd);
  return fails ? 1 : 0;
}
