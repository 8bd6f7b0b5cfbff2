/* libwrinkle: coarse-grained (Ginzburg-Landau) energetics of wrinkle patterns
 * in thin elastic sheets.  Umbrella header: include this one. */
#ifndef WRINKLE_H
#define WRINKLE_H

#include "wrinkle/version.h"
#include "wrinkle/common.h"
#include "wrinkle/params.h"
#include "wrinkle/tft.h"
#include "wrinkle/residual.h"
#include "wrinkle/scales.h"
#include "wrinkle/npy.h"
#include "wrinkle/grid.h"
#include "wrinkle/gl.h"
#include "wrinkle/analysis.h"
#include "wrinkle/image.h"
#include "wrinkle/sweep.h"
#include "wrinkle/relax.h"
#include "wrinkle/protocol.h"
#include "wrinkle/case.h"
#include "wrinkle/names.h"

#endif
