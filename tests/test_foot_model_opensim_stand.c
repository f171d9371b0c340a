/* test_foot_model_opensim (the OpenSim gait2392 bones through footfe model and footfe check)
 * and then the model meshed at h = 3 with a standing step and solved: converged, the supports
 * carrying the 600 N to 1e-6 of it (about 80 s on 2 cores). Skips (77) without ../shared.
 * ctest-label: slow
 * ctest-timeout: 1800 */
#define FF_OSIM_STAND 1
#include "test_foot_model_opensim.c"
