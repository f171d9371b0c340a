/* CalculiX on identical decks: cantilevers and a compressed block in *ELASTIC (linear, and
 * St Venant-Kirchhoff under NLGEOM) and neo-Hookean material, solved by ccx and by
 * `footfe solve`; the mean tip displacement (cantilevers) or the total reaction of the pressed face (block) must
 * agree within 0.5 %. footfe runs with the
 * fully integrated hex8 (FORMULATION=FULL) where the law is split, since that is CalculiX's C3D8.
 * Skipped (77) when ccx is not installed.
 * ctest-label: verification
 * ctest-timeout: 600 */
#include "../bench/box_deck.h"
#include "ff_test_model.h"
#include "ff_test_util.h"

static char tmpdir[256];

static void run_case(const char *name, const box_deck *b, double tol) {
  char deck[512], cmd[2048], path[512];
  snprintf(deck, sizeof(deck), "%s/%s.inp", tmpdir, name);
  if (box_deck_write(b, deck) != 0) TM_FAIL("cannot write %s", deck);
  snprintf(cmd, sizeof(cmd), "cd %s && ccx -i %s > %s.ccx.log 2>&1", tmpdir, name, name);
  if (tu_run(cmd) != 0) TM_FAIL("%s: ccx failed (see %s/%s.ccx.log)", name, tmpdir, name);
  const char *footfe = getenv("FF_FOOTFE");
  if (!footfe) TM_FAIL("FF_FOOTFE (path of the footfe program) is not set");
  snprintf(cmd, sizeof(cmd), "%s solve %s -o %s/%s.out --quiet --no-series > %s/%s.footfe.log 2>&1", footfe, deck,
           tmpdir, name, tmpdir, name);
  if (tu_run(cmd) != 0) TM_FAIL("%s: footfe failed (see %s/%s.footfe.log)", name, tmpdir, name);
  int nc, nf;
  /* A load-driven case compares the displacement, a displacement-driven one the reaction. */
  snprintf(path, sizeof(path), "%s/%s.dat", tmpdir, name);
  double uc = b->cube ? box_ccx_sum_z(path, "forces (fx,fy,fz)", &nc) : box_ccx_tip_uz(path, &nc);
  snprintf(path, sizeof(path), "%s/%s.out/node_print_TIP.csv", tmpdir, name);
  double uf = b->cube ? box_footfe_sum(path, "rfz", &nf) : box_footfe_tip_uz(path, &nf);
  if (nc == 0 || nf == 0 || nc != nf) TM_FAIL("%s: tip node counts ccx %d, footfe %d", name, nc, nf);
  double rel = fabs(uf - uc) / fabs(uc);
  if (!(rel <= tol)) TM_FAIL("%s: footfe %.9g, ccx %.9g: difference %.4f %% > %.2f %%", name, uf, uc, 100 * rel, 100 * tol);
  if (getenv("FF_TEST_VERBOSE")) printf("%-28s footfe %.9g  ccx %.9g  diff %.2e\n", name, uf, uc, rel);
}

int main(void) {
  if (!tu_have("ccx")) {
    printf("ccx (calculix-ccx) not installed: skipped\n");
    return 77;
  }
  if (tu_mkdtemp(tmpdir, sizeof(tmpdir), "footfe_ccx")) TM_FAIL("mkdtemp failed");
  const double E = 1000, nu = 0.3;
  /* Linear cantilever, *ELASTIC. */
  box_deck lin = {0, 20, 2, 2, 100, 10, 10, 0, E, nu, 0, 1, 1.0, 0};
  run_case("cantilever_linear", &lin, 0.005);
  /* NLGEOM cantilever, PL^2/EI = 2: St Venant-Kirchhoff (ccx's *ELASTIC under NLGEOM). */
  box_deck svk = {0, 20, 2, 2, 100, 10, 10, 0, E, nu, 1, 8, 2.0 * E * (10.0 * 1000 / 12) / (100.0 * 100), 0};
  run_case("cantilever_svk_nlgeom", &svk, 0.005);
  /* NLGEOM cantilever, neo-Hookean. */
  box_deck neo = svk;
  neo.neo = 1;
  neo.full = 1;
  run_case("cantilever_neo_nlgeom", &neo, 0.005);
  /* Block compressed by 30 %, neo-Hookean, nu = 0.45. */
  box_deck cube = {1, 4, 4, 4, 10, 10, 10, 1, 10, 0.45, 1, 6, 3.0, 1};
  run_case("block_neo_compression", &cube, 0.005);
  if (tu_rmrf(tmpdir) != 0) TM_FAIL("cannot remove %s", tmpdir);
  return 0;
}
