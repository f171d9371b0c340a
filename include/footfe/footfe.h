/* footfe: nonlinear finite-element solver of the human foot. The umbrella header.
 * Units throughout: mm, N, MPa (N/mm^2), s. */
#ifndef FOOTFE_H
#define FOOTFE_H

#include "footfe/core.h"
#include "footfe/diag.h"
#include "footfe/element.h"
#include "footfe/foot.h"
#include "footfe/io.h"
#include "footfe/material.h"
#include "footfe/mesh.h"
#include "footfe/model.h"
#include "footfe/result.h"
#include "footfe/runtime.h"
#include "footfe/solver.h"
#include "footfe/tensor.h"

#endif
