/* test_foot_model_scan (a 270 000-triangle scan set made of the default bones, joint spaces
 * narrowed to about 1 mm, in metres, in a scanner's frame, through footfe model, check and mesh)
 * and then the model meshed at h = 3 with a standing step and solved: converged, the supports
 * carrying the 600 N to 1e-6 of it.
 * ctest-label: slow
 * ctest-timeout: 1800 */
#define FF_SCAN_STAND 1
#include "test_foot_model_scan.c"
