/* Virtual surgery (docs/surgery.md):
 *  - the plane cut of a surface against closed forms: a box cut in half keeps exactly half its
 *    volume, a sphere cut by a plane keeps the sphere minus its cap (to the mesh's own error),
 *    both closed and outward after (ff_surface_validate), through vertices on the plane too;
 *  - a stiffness scale multiplies a hex8's forces, tangent, energy and stress exactly;
 *  - the model-level operations on the default foot: what is removed is gone (bones, their
 *    articulations, bundles, covers, regions, MTP axes), the rest unchanged, loads re-attached;
 *  - the mesh-level operations at h = 4: a fusion turns exactly the joint's cartilage into bone,
 *    a partial release drops the rods named, a scale puts its factor on the elements of its
 *    region, a cut leaves nothing beyond its plane and one body of good elements;
 *  - every tests/data/surgery/bad_*.yaml fails with FF_ERR_INPUT at "<path>:<line>:<col>" and
 *    the text its first line gives ("# expect: TEXT"); bad command-line operations fail too.
 * That the solved variants are in equilibrium is test_foot_surgery_sweep's (label slow). */
/* ctest-label: unit */
/* ctest-timeout: 900 */
#include <dirent.h>
#include <math.h>

#include "ff_test_model.h"
#include "ff_test_util.h"
#include "footfe/case.h"
#include "footfe/element.h"
#include "footfe/surgery.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static void clip_shapes(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_surface box, cut;
  double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  TM_OK(&ctx, ff_surface_make_box(&box, lo, hi, &ctx));
  int state;
  const double nx[3] = {1, 0, 0};
  TM_OK(&ctx, ff_surface_clip(&box, nx, 0.5, &cut, &state, &ctx));
  CHECK(state == 1, "box: state %d, expected 1 (cut)", state);
  CHECK(fabs(ff_surface_volume(&cut) - 0.5) < 1e-12, "box cut at x = 0.5: volume %.15g, expected 0.5", ff_surface_volume(&cut));
  double bb[6];
  ff_surface_bbox(&cut, bb);
  CHECK(fabs(bb[3] - 0.5) < 1e-9, "box cut at x = 0.5 reaches x = %.12g", bb[3]);
  ff_surface_report rep;
  CHECK(ff_surface_validate(&cut, &rep, &ctx) == FF_OK && !rep.reversed, "box cut: not a closed outward solid: %s",
        ctx.err_msg);
  ff_surface_free(&cut);
  /* an oblique plane through two corners: a prism of volume 1/2 */
  const double diag[3] = {1, -1, 0};
  TM_OK(&ctx, ff_surface_clip(&box, diag, 0.0, &cut, &state, &ctx));
  CHECK(fabs(ff_surface_volume(&cut) - 0.5) < 1e-7, "box cut by x = y: volume %.12g, expected 0.5", ff_surface_volume(&cut));
  CHECK(ff_surface_validate(&cut, NULL, &ctx) == FF_OK, "box cut by x = y: %s", ctx.err_msg);
  ff_surface_free(&cut);
  /* nothing and everything */
  TM_OK(&ctx, ff_surface_clip(&box, nx, 2.0, &cut, &state, &ctx));
  CHECK(state == 0 && cut.ntri == box.ntri, "box before the plane: state %d, %d triangles", state, cut.ntri);
  ff_surface_free(&cut);
  TM_OK(&ctx, ff_surface_clip(&box, nx, -1.0, &cut, &state, &ctx));
  CHECK(state == -1 && cut.ntri == 0, "box beyond the plane: state %d, %d triangles", state, cut.ntri);
  ff_surface_free(&cut);
  ff_surface_free(&box);

  /* a sphere of radius 10 cut at z = 3: the sphere minus a cap of height 7, V = pi h^2 (3r - h) / 3;
   * the icosphere's own volume error sets the tolerance (compared as a share of the whole) */
  ff_surface sph;
  const double c0[3] = {0, 0, 0}, nz[3] = {0, 0, 1};
  TM_OK(&ctx, ff_surface_make_sphere(&sph, c0, 10.0, 4, &ctx));
  const double r = 10, hcap = 7, vsph = ff_surface_volume(&sph);
  const double share = (4.0 / 3.0 * M_PI * r * r * r - M_PI * hcap * hcap * (3 * r - hcap) / 3) / (4.0 / 3.0 * M_PI * r * r * r);
  TM_OK(&ctx, ff_surface_clip(&sph, nz, 3.0, &cut, &state, &ctx));
  CHECK(fabs(ff_surface_volume(&cut) / vsph - share) < 2e-3, "sphere cut at z = 3: kept share %.5f, closed form %.5f",
        ff_surface_volume(&cut) / vsph, share);
  CHECK(ff_surface_validate(&cut, NULL, &ctx) == FF_OK, "sphere cut at z = 3: %s", ctx.err_msg);
  ff_surface_free(&cut);
  /* through the equator, where vertices lie on the plane: half, to round-off of the shift */
  TM_OK(&ctx, ff_surface_clip(&sph, nz, 0.0, &cut, &state, &ctx));
  CHECK(fabs(ff_surface_volume(&cut) / vsph - 0.5) < 1e-6, "sphere cut at its equator: kept share %.8f, expected 0.5",
        ff_surface_volume(&cut) / vsph);
  CHECK(ff_surface_validate(&cut, NULL, &ctx) == FF_OK, "sphere cut at its equator: %s", ctx.err_msg);
  ff_surface_free(&cut);
  ff_surface_free(&sph);
}

static void hex8_scale(void) {
  ff_model m;
  tm_box(&m, 1, 1, 1, 1, 1, 1);
  int k = tm_material(&m, "pad", "fat_pad", "a=0.006, b=10.1, nu=0.49", NULL, NULL);
  ff_material two = m.mat[k];
  two.solid_scale = 2.0;
  double X[24], u[24];
  for (int a = 0; a < 8; a++)
    for (int i = 0; i < 3; i++) X[3 * a + i] = m.x[3 * m.hex[a] + i], u[3 * a + i] = 0.05 * sin(1.0 + a + 2.0 * i);
  static ff_hex8_out o1, o2;
  CHECK(ff_hex8_eval(X, u, &m.mat[k], FF_HEX_DEFAULT, 1, 1, 1, &o1) == FF_OK, "hex8 eval failed");
  CHECK(ff_hex8_eval(X, u, &two, FF_HEX_DEFAULT, 1, 1, 1, &o2) == FF_OK, "hex8 eval (scaled) failed");
  double worst = 0;
  for (int i = 0; i < 24; i++) worst = fmax(worst, fabs(o2.f[i] - 2 * o1.f[i]));
  for (int i = 0; i < 576; i++) worst = fmax(worst, fabs(o2.K[i] - 2 * o1.K[i]));
  for (int i = 0; i < 6; i++) worst = fmax(worst, fabs(o2.stress[i] - 2 * o1.stress[i]));
  worst = fmax(worst, fabs(o2.energy - 2 * o1.energy));
  CHECK(worst == 0.0 && o2.strain_max == o1.strain_max, "stiffness x 2: largest |scaled - 2 x unscaled| %g", worst);
  ff_model_free(&m);
}

/* The case at path read, with its model (and tendons), the surgery applied. */
typedef struct {
  ff_case c;
  ff_foot f;
  ff_tendons t;
  int have_t;
} loaded;

static int load_case(const char *path, loaded *L, ff_ctx *ctx) {
  memset(L, 0, sizeof(*L));
  ff_case_init(&L->c);
  ff_foot_init(&L->f);
  ff_tendons_init(&L->t);
  int err = ff_case_read(path, &L->c, ctx);
  if (!err) err = ff_foot_read(L->c.model, &L->f, ctx);
  if (!err && L->c.tendons) err = ff_tendons_read(L->c.tendons, &L->f, &L->t, ctx), L->have_t = !err;
  if (!err) err = ff_surgery_apply(&L->c.surgery, &L->f, L->have_t ? &L->t : NULL, &L->c, ctx);
  if (!err) err = ff_case_check(&L->c, &L->f, L->have_t ? &L->t : NULL, ctx);
  return err;
}

static void unload(loaded *L) {
  ff_tendons_free(&L->t);
  ff_foot_free(&L->f);
  ff_case_free(&L->c);
}

static int has_bundle(const ff_foot *f, const char *name) {
  for (int i = 0; i < f->nlig; i++)
    if (!strcmp(f->lig[i].name, name)) return 1;
  return 0;
}

/* Remove toe_1 from midstance, FHL re-attached to the first metatarsal's head region (made
 * here: none exists), EHL dropped. */
static void model_level(const char *tmp) {
  char path[1024], intact[1024];
  snprintf(intact, sizeof(intact), "%s/cases/midstance.yaml", FF_SOURCE_DIR);
  char text[16384];
  tu_read_text(intact, text, sizeof(text));
  snprintf(path, sizeof(path), "%s/ms_toe1.yaml", tmp);
  FILE *fp = fopen(path, "w");
  /* the shipped case with its relative paths made absolute, and a surgery */
  char *model = strstr(text, "model: ../meshes/foot.yaml"), *tend = strstr(text, "tendons: ../meshes/tendons.yaml");
  CHECK(model && tend && model < tend, "cases/midstance.yaml: model and tendons lines not found");
  if (!model || !tend || !fp) return;
  fprintf(fp, "%.*smodel: %s/meshes/foot.yaml\ntendons: %s/meshes/tendons.yaml%s", (int)(model - text), text,
          FF_SOURCE_DIR, FF_SOURCE_DIR, tend + strlen("tendons: ../meshes/tendons.yaml"));
  fprintf(fp, "surgery:\n  - {remove_bone: toe_1}\n  - {reattach: FHL, region: TA}\n");
  fclose(fp);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  loaded A, B;
  int e0 = load_case(intact, &A, &ctx);
  CHECK(e0 == FF_OK, "%s: %s", intact, ctx.err_msg);
  int e1 = load_case(path, &B, &ctx);
  CHECK(e1 == FF_OK, "%s: %s", path, ctx.err_msg);
  if (!e0 && !e1) {
    const ff_foot *a = &A.f, *b = &B.f;
    CHECK(b->nbone == a->nbone - 1 && ff_foot_find_bone(b, "toe_1") < 0, "toe_1 removal: %d bones", b->nbone);
    int na_toe1 = 0;
    for (int k = 0; k < a->nart; k++) na_toe1 += !strcmp(a->bone[a->art[2 * k]].name, "toe_1") || !strcmp(a->bone[a->art[2 * k + 1]].name, "toe_1");
    CHECK(na_toe1 == 1 && b->nart == a->nart - 1, "articulations %d -> %d (toe_1 had %d)", a->nart, b->nart, na_toe1);
    static const char *const gone[] = {"dorsal_metatarsophalangeal_1", "plantar_metatarsophalangeal_1", "plantar_aponeurosis_1"};
    for (int k = 0; k < 3; k++)
      CHECK(has_bundle(a, gone[k]) && !has_bundle(b, gone[k]), "bundle %s should be gone with toe_1", gone[k]);
    /* every other bone, bundle and region as it was */
    int same = 1;
    for (int i = 0, j = 0; i < a->nbone; i++) {
      if (!strcmp(a->bone[i].name, "toe_1")) continue;
      const char *fa = strrchr(a->bone[i].file, '/'), *fb = strrchr(b->bone[j].file, '/');
      same &= !strcmp(a->bone[i].name, b->bone[j].name) && fa && fb && !strcmp(fa, fb) &&
              a->bone[i].scale == b->bone[j].scale;
      j++;
    }
    CHECK(same, "the other bones changed (name, file or order)");
    int nkept = 0, intact_ok = 1;
    for (int i = 0; i < a->nlig; i++) {
      int touches = 0;
      const ff_foot_ligament *L = &a->lig[i];
      for (int q = 0; q < L->from.npart; q++) touches |= !strcmp(a->bone[L->from.part[q].bone].name, "toe_1");
      for (int q = 0; q < L->to.npart; q++) touches |= !strcmp(a->bone[L->to.part[q].bone].name, "toe_1");
      if (touches) continue;
      const ff_foot_ligament *M = &b->lig[nkept++];
      intact_ok &= !strcmp(L->name, M->name) && L->rods == M->rods && L->from.npart == M->from.npart &&
                   !strcmp(a->bone[L->from.part[0].bone].name, b->bone[M->from.part[0].bone].name) &&
                   L->from.part[0].at[0] == M->from.part[0].at[0] && L->to.part[0].at[2] == M->to.part[0].at[2];
    }
    CHECK(nkept == b->nlig && intact_ok, "the bundles not on toe_1 changed (%d kept, %d left)", nkept, b->nlig);
    CHECK(ff_foot_find_region(b, "EHL") < 0 && ff_foot_find_region(b, "FHL") < 0 && ff_foot_find_region(b, "EDL") >= 0,
          "regions EHL and FHL (on toe_1 only) should be gone, EDL (four toes) kept");
    int edl = ff_foot_find_region(b, "EDL");
    CHECK(edl >= 0 && b->region[edl].npart == 4, "EDL: its four parts are on toes 2-5, kept");
    CHECK(b->pos.nmtp == a->pos.nmtp - 1, "MTP axes %d -> %d", a->pos.nmtp, b->pos.nmtp);
    CHECK(b->landmarks.hallux < 0, "the hallux landmark should be gone");
    int ok_fhl = 0;
    for (int i = 0; i < B.c.nload; i++) ok_fhl |= !strcmp(B.c.load[i].name, "FHL") && !strcmp(B.c.load[i].region, "TA");
    CHECK(ok_fhl, "FHL should be re-attached to region TA");
    /* the tendon of FHL lost its insertion point on toe_1: it now ends on the first metatarsal */
    int k = ff_tendons_find(&B.t, "FHL"), k0 = ff_tendons_find(&A.t, "FHL");
    CHECK(k >= 0 && k0 >= 0 && B.t.tendon[k].npoint < A.t.tendon[k0].npoint && B.t.tendon[k].npoint >= 2,
          "FHL's path: %d points, was %d", k >= 0 ? B.t.tendon[k].npoint : -1, k0 >= 0 ? A.t.tendon[k0].npoint : -1);
    if (k >= 0)
      for (int i = 0; i < B.t.tendon[k].npoint; i++) {
        int body = B.t.tendon[k].point[i].body;
        CHECK(body == FF_BODY_SHANK || (body >= 0 && body < b->nbone), "FHL point %d on body %d", i, body);
      }
    CHECK(strstr(B.c.surgery.op[0].done, "plantar_aponeurosis_1") && strstr(B.c.surgery.op[0].done, "region FHL gone"),
          "the removal's record: %s", B.c.surgery.op[0].done);
  }
  unload(&A);
  unload(&B);
}

/* A case built (meshed) at h = 4 with one command-line-style operation on the standing case. */
static int build(const char *option, const char *value, ff_case_model *cm, loaded *L, ff_ctx *ctx) {
  char path[1024];
  snprintf(path, sizeof(path), "%s/cases/standing.yaml", FF_SOURCE_DIR);
  memset(L, 0, sizeof(*L));
  ff_case_init(&L->c);
  ff_foot_init(&L->f);
  ff_tendons_init(&L->t);
  ff_tissues tis;
  ff_tissues_init(&tis);
  char tpath[1024];
  snprintf(tpath, sizeof(tpath), "%s/materials/tissues.yaml", FF_SOURCE_DIR);
  int err = ff_case_read(path, &L->c, ctx);
  if (!err && option) err = ff_surgery_parse_option(&L->c.surgery, option, value, ctx);
  if (!err) err = ff_foot_read(L->c.model, &L->f, ctx);
  if (!err) err = ff_tissues_read(tpath, &tis, ctx);
  if (!err) err = ff_surgery_apply(&L->c.surgery, &L->f, NULL, &L->c, ctx);
  ff_case_build_opts bo = {.h = 4.0};
  if (!err) err = ff_case_build(&L->c, &L->f, &tis, NULL, &bo, cm, ctx);
  ff_tissues_free(&tis);
  return err;
}

static int set_size(const ff_model *m, int node, const char *name) {
  int k = node ? ff_model_find_nset(m, name) : ff_model_find_elset(m, name);
  return k < 0 ? -1 : node ? m->nset[k].n : m->elset[k].n;
}

static void mesh_level(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_case_model I, F, P, S, C;
  loaded LI, LF, LP, LS, LC;
  int ei = build(NULL, NULL, &I, &LI, &ctx);
  CHECK(ei == FF_OK, "intact build: %s", ctx.err_msg);
  int ef = build("--fuse", "metatarsal_1,toe_1", &F, &LF, &ctx);
  CHECK(ef == FF_OK, "fuse build: %s", ctx.err_msg);
  int ep = build("--remove", "long_plantar_deep:1,3", &P, &LP, &ctx);
  CHECK(ep == FF_OK, "partial release build: %s", ctx.err_msg);
  int es = build("--scale", "fat_pad=3", &S, &LS, &ctx);
  CHECK(es == FF_OK, "scale build: %s", ctx.err_msg);
  int ec = build("--cut", "150,0,0,0.94,-0.34,0", &C, &LC, &ctx);
  CHECK(ec == FF_OK, "cut build: %s", ctx.err_msg);
  /* a fifth-ray resection: the plane through the fifth metatarsal's neck cuts that ray only */
  ff_case_model R;
  loaded LR;
  int er = build("--cut", "138,-36,20,1,-0.2,0@metatarsal_5,toe_5", &R, &LR, &ctx);
  CHECK(er == FF_OK, "ray resection build: %s", ctx.err_msg);
  if (!ei && !er) {
    const ff_model *a = &I.fm.model, *b = &R.fm.model;
    static const char *const same[] = {"BONE_metatarsal_4", "BONE_toe_4", "BONE_metatarsal_1", "BONE_calcaneus"};
    for (int k = 0; k < 4; k++)
      CHECK(set_size(a, 0, same[k]) == set_size(b, 0, same[k]), "ray resection: %s %d -> %d elements (should not change)",
            same[k], set_size(a, 0, same[k]), set_size(b, 0, same[k]));
    CHECK(ff_model_find_elset(b, "BONE_toe_5") < 0, "ray resection: toe_5 should be gone");
    int m5a = set_size(a, 0, "BONE_metatarsal_5"), m5b = set_size(b, 0, "BONE_metatarsal_5");
    CHECK(m5b > 0.5 * m5a && m5b < 0.95 * m5a, "ray resection: metatarsal_5 %d -> %d elements (its head goes)", m5a, m5b);
    int pa = set_size(a, 0, "FAT_PAD"), pb = set_size(b, 0, "FAT_PAD");
    CHECK(pb < pa && pb > 0.9 * pa, "ray resection: fat pad %d -> %d elements (the fifth ray's soft tissue only)", pa, pb);
    /* the soft tissue under the fourth metatarsal head stays where it was */
    int near4a = 0, near4b = 0;
    const ff_model *mm[2] = {a, b};
    int *cnt[2] = {&near4a, &near4b};
    const ff_case_model *cmm[2] = {&I, &R};
    for (int q = 0; q < 2; q++)
      for (int e = 0; e < mm[q]->nhex; e++) {
        if (cmm[q]->fm.hm.tissue[e] != FF_TISSUE_FAT_PAD) continue;
        double c[3] = {0, 0, 0};
        for (int j = 0; j < 8; j++)
          for (int d = 0; d < 3; d++) c[d] += cmm[q]->x_neutral[3 * mm[q]->hex[8 * e + j] + d] / 8;
        *cnt[q] += hypot(c[0] - 160, c[1] + 20) < 8;
      }
    CHECK(near4a > 0 && near4a == near4b, "ray resection: pad elements under the fourth metatarsal head %d -> %d", near4a,
          near4b);
    printf("fifth-ray resection at h = 4: metatarsal_5 %d -> %d hex8, fat pad %d -> %d\n", m5a, m5b, pa, pb);
    ff_case_model_free(&R);
  }
  unload(&LR);
  if (!ei && !ef) {
    const ff_model *a = &I.fm.model, *b = &F.fm.model;
    int cart = set_size(a, 0, "CART_metatarsal_1_toe_1"), bone0 = set_size(a, 0, "BONE_metatarsal_1");
    CHECK(cart > 0 && set_size(b, 0, "CART_metatarsal_1_toe_1") == 0, "fused joint: %d cartilage elements before, %d after",
          cart, set_size(b, 0, "CART_metatarsal_1_toe_1"));
    CHECK(set_size(b, 0, "BONE_metatarsal_1") == bone0 + cart, "BONE_metatarsal_1: %d, expected %d + %d",
          set_size(b, 0, "BONE_metatarsal_1"), bone0, cart);
    CHECK(a->nhex == b->nhex && a->nnode == b->nnode && a->nrod == b->nrod, "fusion changed the mesh's size");
    CHECK(F.fm.surgery_count && F.fm.surgery_count[0] == cart, "fusion's count %d, expected %d",
          F.fm.surgery_count ? F.fm.surgery_count[0] : -1, cart);
    int diff = 0;
    for (int e = 0; e < a->nhex; e++) diff += a->hex_mat[e] != b->hex_mat[e];
    CHECK(diff == cart, "fusion: %d elements changed material, expected %d", diff, cart);
  }
  if (!ei && !ep) {
    int n0 = set_size(&I.fm.model, 0, "LIG_long_plantar_deep"), n1 = set_size(&P.fm.model, 0, "LIG_long_plantar_deep");
    CHECK(n0 > 3 && n1 == n0 - 2 && P.fm.model.nrod == I.fm.model.nrod - 2, "partial release: %d rods -> %d (all %d -> %d)",
          n0, n1, I.fm.model.nrod, P.fm.model.nrod);
  }
  if (!ei && !es) {
    const ff_model *b = &S.fm.model;
    int npad = set_size(b, 0, "FAT_PAD"), n = 0;
    for (int e = 0; e < b->nhex; e++) n += b->mat[b->hex_mat[e]].solid_scale == 3.0 && S.fm.hm.tissue[e] == FF_TISSUE_FAT_PAD;
    CHECK(npad > 0 && n == npad && set_size(b, 0, "SCALED_1_fat_pad") == npad, "scale: %d of %d pad elements x 3", n, npad);
  }
  if (!ei && !ec) {
    const ff_model *b = &C.fm.model;
    const double nrm[3] = {0.94, -0.34, 0}, len = hypot(0.94, 0.34);
    double worst = -HUGE_VAL;
    for (int v = 0; v < b->nnode; v++) {
      double s = ((b->x[3 * v] - 150) * nrm[0] + b->x[3 * v + 1] * nrm[1]) / len;
      worst = fmax(worst, s);
    }
    /* the voxel centres are all on the kept side; nodes reach the plane within about a voxel (smoothing) */
    CHECK(worst < 4.0, "cut: a node lies %.2f mm beyond the plane", worst);
    CHECK(C.fm.hm.stats.nbody_components == 1 && C.fm.hm.stats.nsj_negative == 0 && C.fm.hm.stats.min_scaled_jacobian > 0.2,
          "cut: %d bodies, %d inverted elements, min scaled Jacobian %.3f", C.fm.hm.stats.nbody_components,
          C.fm.hm.stats.nsj_negative, C.fm.hm.stats.min_scaled_jacobian);
    CHECK(ff_model_find_elset(b, "BONE_toe_1") < 0 && ff_model_find_elset(b, "BONE_metatarsal_1") >= 0,
          "cut: the toes go, the metatarsals stay");
    CHECK(b->nhex < I.fm.model.nhex * 0.8, "cut: %d elements of %d left", b->nhex, I.fm.model.nhex);
  }
  if (!ei && !ec)
    printf("h = 4: intact %d hex8, %d rods; the cut leaves %d hex8, %d rods, min scaled Jacobian %.3f\n", I.fm.model.nhex,
           I.fm.model.nrod, C.fm.model.nhex, C.fm.model.nrod, C.fm.hm.stats.min_scaled_jacobian);
  ff_case_model *cms[] = {&I, &F, &P, &S, &C};
  loaded *ls[] = {&LI, &LF, &LP, &LS, &LC};
  int errs[] = {ei, ef, ep, es, ec};
  for (int k = 0; k < 5; k++) {
    if (!errs[k]) ff_case_model_free(cms[k]);
    unload(ls[k]);
  }
}

static void bad_files(void) {
  char dir[1024];
  snprintf(dir, sizeof(dir), "%s/tests/data/surgery", FF_SOURCE_DIR);
  DIR *d = opendir(dir);
  CHECK(d != NULL, "cannot open %s", dir);
  if (!d) return;
  int n = 0;
  struct dirent *de;
  while ((de = readdir(d))) {
    if (strncmp(de->d_name, "bad_", 4) || !strstr(de->d_name, ".yaml")) continue;
    char path[2048], text[4096];
    snprintf(path, sizeof(path), "%s/%s", dir, de->d_name);
    tu_read_text(path, text, sizeof(text));
    char *nl = strchr(text, '\n');
    CHECK(!strncmp(text, "# expect: ", 10) && nl, "%s: no '# expect:' line", path);
    if (strncmp(text, "# expect: ", 10) || !nl) continue;
    *nl = '\0';
    const char *want = text + 10;
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    loaded L;
    int err = load_case(path, &L, &ctx);
    CHECK(err == FF_ERR_INPUT, "%s: error %d, expected FF_ERR_INPUT (%s)", de->d_name, err, ctx.err_msg);
    CHECK(strstr(ctx.err_msg, path) != NULL, "%s: the message does not name the file: %s", de->d_name, ctx.err_msg);
    CHECK(strstr(ctx.err_msg, want) != NULL, "%s: message\n  %s\nlacks\n  %s", de->d_name, ctx.err_msg, want);
    unload(&L);
    n++;
  }
  closedir(d);
  CHECK(n >= 10, "only %d bad surgery files", n);
  printf("%d bad surgery files rejected as expected\n", n);
  /* the command line's operations */
  static const struct {
    const char *opt, *val, *want;
  } bad[] = {{"--cut", "150,0,0", "PX,PY,PZ,NX,NY,NZ"},
             {"--cut", "150,0,0,1,0,x", "PX,PY,PZ,NX,NY,NZ"},
             {"--fuse", "talus", "BONE_A,BONE_B"},
             {"--scale", "fat_pad", "TISSUE=FACTOR"},
             {"--scale", "fat_pad=-1", "a factor > 0"},
             {"--remove", "long_plantar_deep:0", "rod numbers >= 1"},
             {"--remove", "long_plantar_deep:", "BUNDLE:R1,R2"},
             {"--reattach", "FHL", "LOAD=REGION"}};
  for (size_t k = 0; k < sizeof(bad) / sizeof(bad[0]); k++) {
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    ff_surgery s;
    ff_surgery_init(&s);
    int err = ff_surgery_parse_option(&s, bad[k].opt, bad[k].val, &ctx);
    CHECK(err == FF_ERR_INPUT && strstr(ctx.err_msg, bad[k].opt) && strstr(ctx.err_msg, bad[k].want),
          "%s %s: error %d, message '%s' (wanted '%s')", bad[k].opt, bad[k].val, err, ctx.err_msg, bad[k].want);
    ff_surgery_free(&s);
  }
}

int main(void) {
  char tmp[] = "/tmp/ff_surgery_XXXXXX";
  if (!mkdtemp(tmp)) return 1;
  clip_shapes();
  hex8_scale();
  bad_files();
  model_level(tmp);
  mesh_level();
  char cmd[1200];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmp);
  (void)!system(cmd);
  if (fails) fprintf(stderr, "%d check(s) failed\n", fails);
  return fails ? 1 : 0;
}
