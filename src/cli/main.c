/* footfe command-line front end: argument parsing, logging to the terminal, and the
 * subcommands. Exit codes: 0 converged / done, 1 bad input, 2 did not converge, 3 internal error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "footfe %s - nonlinear finite-element solver of the human foot (units: mm, N, MPa, s)\n"
          "\n"
          "usage:\n"
          "  footfe solve DECK.inp -o DIR [--threads N] [--quiet] [--no-series] [--method newton|bfgs]\n"
          "               [--tol-force R] [--tol-energy E]\n"
          "      Solve an Abaqus/CalculiX deck; write result.vtu, result.pvd, nodes.csv, elements.csv,\n"
          "      summary.json (and the deck's *NODE PRINT / *EL PRINT requests as CSV, the increments\n"
          "      their FREQUENCY= asks for) into DIR. --method: iterations within an increment by BFGS\n"
          "      updates of a factorised tangent (bfgs, the default) or a fresh tangent every iteration\n"
          "      (newton). An increment converges when ||R|| <= R * max(||f_ext||, ||reactions||) + 1e-9 N\n"
          "      (R default 1e-4) and |du . R| <= E * (the first iteration's) (E default 1e-6).\n"
          "  footfe mesh MODEL.yaml -o DIR [--h H] [--threads N] [--stand N] [--tissues FILE]\n"
          "              [--incline DEG [--pivot heel|ankle|forefoot] [--toes-flat]]\n"
          "              [--tolerate-self-crossing] [--quiet]\n"
          "      Mesh a foot model file (bones, cartilage, fat pad, ligament rods, labelled regions); write\n"
          "      mesh.vtu, mesh.inp and mesh_report.json into DIR. --stand N adds a standing step: plantar\n"
          "      skin fixed, talar trochlea held in x and y (the ankle mortise), N newtons down on it.\n"
          "  footfe --help | --version\n"
          "\n"
          "exit codes: 0 converged, 1 bad input, 2 did not converge, 3 internal error\n",
          FF_VERSION);
}

int main(int argc, char **argv) {
  /* OpenMP threads that spin after the parallel assembly steal the cores from OpenBLAS's threads
   * in the factorisation that follows (measured: factorisation 10-15 % slower). libgomp reads
   * OMP_WAIT_POLICY when it is loaded, before main, so footfe sets it and starts itself again
   * once; a user's own setting is kept. Likewise glibc's malloc is asked to back its large
   * blocks (the factor, hundreds of MB) with transparent huge pages: the first factorisation
   * spends much of its time faulting in fresh pages (measured on the 27k cantilever: first
   * factorisation 3.2 -> 2.8 s, repeated ones 1.9 -> 1.7 s). glibc before 2.35 ignores it. */
  int reexec = 0;
  if (!getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    reexec = 1;
  }
  if (!getenv("GLIBC_TUNABLES")) {
    setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
    reexec = 1;
  }
  if (reexec) execv("/proc/self/exe", argv); /* if exec fails (no /proc), carry on as we are */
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
  fprintf(stderr, "footfe: unknown command '%s' (try footfe --help)\n", argv[1]);
  return FF_EXIT_INPUT;
}
