/* footfe command-line front end: argument parsing, logging to the terminal, and the
 * subcommands. Exit codes: 0 converged / done, 1 bad input, 2 did not converge, 3 internal error. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "footfe/runtime.h"

static void usage(FILE *f) {
  fprintf(f,
          "footfe %s - nonlinear finite-element solver of the human foot (units: mm, N, MPa, s)\n"
          "\n"
          "usage:\n"
          "  footfe solve DECK.inp -o DIR [--threads N] [--quiet] [--no-series] [--method newton|bfgs]\n"
          "               [--tol-force R] [--tol-energy E] [--linear-solver cholmod|umfpack]\n"
          "      Solve an Abaqus/CalculiX deck; write result.vtu, result.pvd, nodes.csv, elements.csv,\n"
          "      summary.json (and the deck's *NODE PRINT / *EL PRINT requests as CSV, the increments\n"
          "      their FREQUENCY= asks for) into DIR. --method: iterations within an increment by BFGS\n"
          "      updates of a factorised tangent (bfgs, the default) or a fresh tangent every iteration\n"
          "      (newton). An increment converges when ||R|| <= R * max(||f_ext||, ||reactions||) + 1e-9 N\n"
          "      (R default 1e-4) and |du . R| <= E * (the first iteration's) (E default 1e-6).\n"
          "      --linear-solver: the tangent factorised by CHOLMOD's Cholesky (cholmod, the default) or\n"
          "      UMFPACK's LU (umfpack: slower, for tangents that are far from positive definite).\n"
          "  footfe mesh MODEL.yaml -o DIR [--h H] [--threads N] [--stand N] [--tissues FILE]\n"
          "              [--incline DEG [--pivot heel|ankle|forefoot] [--toes-flat]]\n"
          "              [--tolerate-self-crossing] [--quiet]\n"
          "      Mesh a foot model file (bones, cartilage, fat pad, ligament rods, labelled regions); write\n"
          "      mesh.vtu, mesh.inp and mesh_report.json into DIR. --stand N adds a standing step: plantar\n"
          "      skin fixed, talar trochlea held in x and y (the ankle mortise), N newtons down on it.\n"
          "  footfe run CASE.yaml -o DIR [--h H] [--threads N] [--quiet] [--dry-run]\n"
          "      Run one load case (a stance subphase, cases/*.yaml): mesh and position the foot, put it on the\n"
          "      ground by contact, apply the case's loads, solve; write result.vtu and summary.json into DIR.\n"
          "      --dry-run: build and print the loads and their balance only. Virtual surgery on top of the\n"
          "      case's own 'surgery:' list (docs/surgery.md): --remove BONE|BUNDLE[:R1,R2..]  --cut\n"
          "      PX,PY,PZ,NX,NY,NZ  --fuse A,B  --scale TISSUE=F[@BONE|@BUNDLE]  --reattach LOAD=REGION\n"
          "      --drop-load LOAD (each may repeat).\n"
          "  footfe stance -o DIR [--h H] [--cases DIR] [--jobs N] [--resume] [--threads N] [--quiet]\n"
          "      Run the six stance subphases of seed 001 (cases/<subphase>.yaml) into DIR/<subphase>/ and write\n"
          "      the stance report (stance.csv, stance_report.md, stance_grf.png). --jobs N: N subphases at a\n"
          "      time, each in a process of its own. --resume: a subphase that converged in an earlier run into\n"
          "      DIR of this same footfe, case, model, tissue and tendon files and --h is taken as it is.\n"
          "  footfe sites RESULT_DIR [-o DIR] [--table4 FILE] [--no-pictures] [--quiet]\n"
          "      Sites of elevated von Mises stress of a run's results (every run writes them too): per bone and\n"
          "      aspect the max and a robust figure, where, the nearest landmark, attachments; compared with\n"
          "      Table 4 of seed 001. Writes sites.csv, sites_table4.csv, sites.md, sites_<bone>.png (docs/sites.md).\n"
          "  footfe compare BEFORE AFTER -o DIR [--quiet]\n"
          "      Compare two run results (surgery, resolution): stresses per bone, sites that appear, vanish or\n"
          "      move, plantar pressure, bundle forces, ground reaction; difference.vtu over the matched elements;\n"
          "      compare.md with pictures (docs/sites.md).\n"
          "  footfe model BONES_DIR -o MODEL.yaml [--template FILE] [--scale S] [--quiet]\n"
          "      A model file for a folder of your own bone surfaces (calcaneus.stl, talus.stl, ...): the\n"
          "      template's bones found by name (missing ones taken out with what hangs on them), aligned,\n"
          "      every attachment point moved onto your bones; then checked (docs/foot_model.md).\n"
          "  footfe check MODEL.yaml [--h H] [--quiet]\n"
          "      Check a foot model file and its surfaces before meshing, every problem at its line: files,\n"
          "      closed and oriented surfaces, units, the ground, overlaps, joint spaces against h, contacts\n"
          "      that are not articulations, attachment points off their bones. Exit 1 on any error.\n"
          "  footfe sweep BASE.yaml VARIANT.yaml... -o DIR [--h H] [--threads N] [--jobs N] [--resume] [--quiet]\n"
          "      Run a case and its variants (e.g. cases/standing.yaml cases/surgery/*.yaml) into DIR/<name>/,\n"
          "      compare each with the base (DIR/<name>/compare/) and rank them by the largest rise of a bone's\n"
          "      robust von Mises stress: ranking.md, ranking.csv (docs/surgery.md). --jobs, --resume: as for\n"
          "      stance.\n"
          "  footfe --help | --version\n"
          "\n"
          "exit codes: 0 converged, 1 bad input, 2 did not converge, 3 internal error\n",
          FF_VERSION);
}

int main(int argc, char **argv) {
  /* The program owns its process: the heap on huge pages, SuiteSparse's allocators footfe's,
   * OpenBLAS's threads and CHOLMOD's OpenMP regions as measured fastest (footfe/runtime.h). First
   * thing, before the heap has grown. */
  ff_runtime_opts rt;
  ff_runtime_opts_default(&rt);
  ff_runtime_tune(&rt, NULL);
  if (argc < 2) {
    usage(stderr);
    return FF_EXIT_INPUT;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(stdout);
    return FF_EXIT_OK;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("footfe %s\n", FF_VERSION);
    return FF_EXIT_OK;
  }
  if (!strcmp(argv[1], "solve")) return ff_cli_solve(argc - 1, argv + 1);
  if (!strcmp(argv[1], "mesh")) return ff_cli_mesh(argc - 1, argv + 1);
  if (!strcmp(argv[1], "run")) return ff_cli_run(argc - 1, argv + 1);
  if (!strcmp(argv[1], "stance")) return ff_cli_stance(argc - 1, argv + 1);
  if (!strcmp(argv[1], "sites")) return ff_cli_sites(argc - 1, argv + 1);
  if (!strcmp(argv[1], "compare")) return ff_cli_compare(argc - 1, argv + 1);
  if (!strcmp(argv[1], "sweep")) return ff_cli_sweep(argc - 1, argv + 1);
  if (!strcmp(argv[1], "check")) return ff_cli_check(argc - 1, argv + 1);
  if (!strcmp(argv[1], "model")) return ff_cli_model(argc - 1, argv + 1);
  fprintf(stderr, "footfe: unknown command '%s' (try footfe --help)\n", argv[1]);
  return FF_EXIT_INPUT;
}
