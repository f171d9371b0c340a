/* ctest-label: unit */
/* materials/tissues.yaml: every entry's law is registered and its create accepts the entry's
 * parameters; the seed-001 values (spec/tissues.csv) are there: bone E 7300 nu 0.3, cartilage
 * E 1 nu 0.1, fat pad a 0.006 b 10.1 nu 0.49, ligament cubic -4.09 5.388 0.287 0.0017, plantar
 * fascia the same law at scale 0.70. Read here with libyaml's document API (test only; the
 * product's reader is in src/io). */
#include <yaml.h>

#include "test_material_util.h"

static const char *scalar(yaml_document_t *doc, yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

int main(void) {
  const char *path = FF_SOURCE_DIR "/materials/tissues.yaml";
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "cannot open %s\n", path);
    return 1;
  }
  yaml_parser_t parser;
  yaml_document_t doc;
  yaml_parser_initialize(&parser);
  yaml_parser_set_input_file(&parser, f);
  if (!yaml_parser_load(&parser, &doc)) {
    fprintf(stderr, "%s: YAML error line %zu: %s\n", path, parser.problem_mark.line + 1, parser.problem);
    return 1;
  }
  int fail = 0, seen = 0;
  yaml_node_t *root = yaml_document_get_root_node(&doc), *list = NULL;
  if (root && root->type == YAML_MAPPING_NODE)
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
      const char *k = scalar(&doc, yaml_document_get_node(&doc, p->key));
      if (k && strcmp(k, "materials") == 0) list = yaml_document_get_node(&doc, p->value);
    }
  if (!list || list->type != YAML_SEQUENCE_NODE) {
    fprintf(stderr, "%s: no top-level 'materials:' list\n", path);
    return 1;
  }
  struct {
    const char *name, *law;
    int n;
    const char *keys[4];
    double values[4];
    double scale;
  } expect[] = {{"bone", "neo_hookean", 2, {"E", "nu"}, {7300, 0.3}, 0},
                {"cartilage", "neo_hookean", 2, {"E", "nu"}, {1, 0.1}, 0},
                {"fat_pad", "fat_pad", 3, {"a", "b", "nu"}, {0.006, 10.1, 0.49}, 0},
                {"ligament", "ligament_cubic", 4, {"a", "b", "c", "e"}, {-4.09, 5.388, 0.287, 0.0017}, 1.0},
                {"plantar_fascia", "ligament_cubic", 4, {"a", "b", "c", "e"}, {-4.09, 5.388, 0.287, 0.0017}, 0.70}};
  for (yaml_node_item_t *it = list->data.sequence.items.start; it < list->data.sequence.items.top; it++) {
    yaml_node_t *m = yaml_document_get_node(&doc, *it);
    if (!m || m->type != YAML_MAPPING_NODE) {
      fprintf(stderr, "%s: a materials entry is not a map\n", path);
      fail = 1;
      continue;
    }
    const char *name = NULL, *law = NULL;
    double scale = 0.0;
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_params prm;
    memset(&prm, 0, sizeof(prm));
    char where[256];
    snprintf(where, sizeof(where), "%s:%zu", path, m->start_mark.line + 1);
    prm.where = where;
    for (yaml_node_pair_t *p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++) {
      const char *k = scalar(&doc, yaml_document_get_node(&doc, p->key));
      const char *v = scalar(&doc, yaml_document_get_node(&doc, p->value));
      if (!k || !v) continue;
      if (strcmp(k, "name") == 0) name = v;
      else if (strcmp(k, "law") == 0) law = v;
      else if (strcmp(k, "scale") == 0) scale = strtod(v, NULL);
      else ff_params_set(&prm, k, strtod(v, NULL), &ctx);
    }
    const ff_solid_ops *so = ff_solid_find(law);
    const ff_rod_ops *ro = ff_rod_find(law);
    double block[512];
    memset(block, 0, sizeof(block));
    int err = so ? so->create(&prm, block, &ctx) : ro ? ro->create(&prm, block, &ctx) : -1;
    if (err) {
      fprintf(stderr, "%s: material %s, law %s: %s\n", where, name ? name : "?", law ? law : "?",
              err < 0 ? "law not registered" : ctx.err_msg);
      fail = 1;
    }
    for (size_t e = 0; e < sizeof(expect) / sizeof(expect[0]); e++) {
      if (!name || strcmp(name, expect[e].name) != 0) continue;
      seen++;
      if (!law || strcmp(law, expect[e].law) != 0) fprintf(stderr, "%s: %s: law %s, expected %s\n", where, name, law, expect[e].law), fail = 1;
      if (prm.n != expect[e].n) fprintf(stderr, "%s: %s: %d parameters, expected %d\n", where, name, prm.n, expect[e].n), fail = 1;
      for (int i = 0; i < expect[e].n; i++) {
        double v;
        if (!ff_params_find(&prm, expect[e].keys[i], &v) || v != expect[e].values[i])
          fprintf(stderr, "%s: %s: %s missing or not %g\n", where, name, expect[e].keys[i], expect[e].values[i]), fail = 1;
      }
      if (ro && scale != expect[e].scale) fprintf(stderr, "%s: %s: scale %g, expected %g\n", where, name, scale, expect[e].scale), fail = 1;
    }
  }
  if (seen != 5) fprintf(stderr, "%s: found %d of the 5 seed-001 tissues\n", path, seen), fail = 1;
  yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  fclose(f);
  return fail;
}
