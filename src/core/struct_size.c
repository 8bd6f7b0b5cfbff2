/* sizeof every public struct by name (include/wrinkle/options.h
 * wr_struct_size): what bindings check their mirrors of the structs
 * against.  A struct added to a public header belongs here too
 * (tests/c/test_options.c compares the list with the headers). */
#include <string.h>

#include "internal.h"
#include "wrinkle/options.h"

#define S(type) {#type, sizeof(type)}

static const struct {
    const char *name;
    size_t size;
} sizes[] = {
    S(wr_analysis_params),
    S(wr_fourier_peaks),
    S(wr_defect),
    S(wr_ring_zones),
    S(wr_analysis_summary),
    S(wr_wrinkle_extent),
    S(wr_case),
    S(wr_case_result),
    S(wr_gl_options),
    S(wr_gl_background),
    S(wr_gl_energy),
    S(wr_gl_iter_info),
    S(wr_gl_min_options),
    S(wr_gl_min_result),
    S(wr_gl_defect),
    S(wr_gl_demod_options),
    S(wr_gl_demod_info),
    S(wr_grid_params),
    S(wr_pgm_info),
    S(wr_render_params),
    S(wr_option_info),
    S(wr_params),
    S(wr_dimensional),
    S(wr_warnings),
    S(wr_units),
    S(wr_protocol_options),
    S(wr_protocol_stage),
    S(wr_relax_options),
    S(wr_relax_energy),
    S(wr_relax_info),
    S(wr_relax_run_options),
    S(wr_relax_result),
    S(wr_residual_m),
    S(wr_residual_state),
    S(wr_pure_state),
    S(wr_sweep_case),
    S(wr_sweep_row),
    S(wr_phase_point),
    S(wr_phase_fit),
    S(wr_tft_point),
    S(wr_lame_point),
    S(wr_tft_energies),
};

size_t wr_struct_size(const char *name)
{
    for (size_t k = 0; name && k < sizeof sizes / sizeof *sizes; k++)
        if (!strcmp(name, sizes[k].name))
            return sizes[k].size;
    return 0;
}
