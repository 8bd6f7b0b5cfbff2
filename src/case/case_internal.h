/* Private helpers of the case layer (include/wrinkle/case.h).  Not
 * installed. */
#ifndef WRINKLE_CASE_INTERNAL_H
#define WRINKLE_CASE_INTERNAL_H

#include "wrinkle.h"

/* res zeroed with the "no value" measures: NaN extents, class flat. */
void wr_case_result_init(wr_case_result *res);

#endif
