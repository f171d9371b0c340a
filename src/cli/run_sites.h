/* The sites of a run (src/cli/sites.c): what footfe run adds to every result directory. */
#ifndef FF_CLI_RUN_SITES_H
#define FF_CLI_RUN_SITES_H

#include "cli/run_job.h"

/* model_labels.json from the job's model, then sites.csv, sites_table4.csv, sites.md and the
 * pictures, read back from outdir as footfe sites reads them (result.vtu and summary.json must
 * be there already). Table 4 comes from the shipped copy; if it cannot be read that is a warning
 * and sites.md says so. */
int ff_run_sites(const ff_run_job *job, const char *outdir, ff_ctx *ctx);

#endif
