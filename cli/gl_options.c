/* The option parser shared by both forms of `wrinkle gl` (cmd_gl.c, and
 * cmd_gl_from.c with gl_response.c): the energy options of wr_gl_options
 * (--hoop, --hoop-strain, --um, --msq, --shear, --um-pref, --psi-pref and
 * the preset --prefactors), by the names of the library's tables
 * (names.h), and their usage lines. */
#include <string.h>

#include "cli.h"

void cli_gl_energy_usage(FILE *f)
{
    char hoop[64], hs[64], um[64], msq[64], sh[64], ump[64], psip[64];
    CLI_NAMES(hoop, gl_hoop, wr_gl_hoop);
    CLI_NAMES(hs, gl_hoop_strain, wr_gl_hoop_strain);
    CLI_NAMES(um, gl_um_form, wr_gl_um_form);
    CLI_NAMES(msq, gl_msq, wr_gl_msq);
    CLI_NAMES(sh, gl_shear, wr_gl_shear);
    CLI_NAMES(ump, gl_um_prefactor, wr_gl_um_prefactor);
    CLI_NAMES(psip, gl_psi_prefactor, wr_gl_psi_prefactor);
    fprintf(f,
"                  [--hoop %s] [--hoop-strain %s]\n"
"                  [--um %s] [--msq %s] [--eta E]\n"
"                  [--shear %s] [--um-pref %s] [--psi-pref %s]\n"
"                  [--prefactors published|si]\n",
            hoop, hs, um, msq, sh, ump, psip);
}

/* Choose names[k] for v; error message listing the names and -1 if none
 * matches. */
int cli_gl_pick(const char *opt, const char *v, const char *const *names,
                int n, int *out)
{
    char list[256];
    size_t used = 0;
    for (int k = 0; k < n; k++)
        if (!strcmp(v, names[k])) {
            *out = k;
            return 0;
        }
    list[0] = '\0';
    for (int k = 0; k < n && used < sizeof list; k++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                 k ? ", " : "", names[k]);
    cli_error("gl: %s: '%s' is not one of %s", opt, v, list);
    return -1;
}

/* The energy options take the names of the library's tables (names.h);
 * --prefactors is a preset of three of them: published (eq10, eq16, eq15:
 * value 0 of each enum) or si (value 1 of each). */
int cli_gl_energy_option(const char *a, const char *v, wr_gl_options *o)
{
    wr_status s;
    if (!strcmp(a, "--hoop"))
        s = wr_gl_hoop_from_name(v, &o->hoop);
    else if (!strcmp(a, "--hoop-strain"))
        s = wr_gl_hoop_strain_from_name(v, &o->hoop_strain);
    else if (!strcmp(a, "--um"))
        s = wr_gl_um_form_from_name(v, &o->um_form);
    else if (!strcmp(a, "--msq"))
        s = wr_gl_msq_from_name(v, &o->msq);
    else if (!strcmp(a, "--shear"))
        s = wr_gl_shear_from_name(v, &o->shear);
    else if (!strcmp(a, "--um-pref"))
        s = wr_gl_um_prefactor_from_name(v, &o->um_prefactor);
    else if (!strcmp(a, "--psi-pref"))
        s = wr_gl_psi_prefactor_from_name(v, &o->psi_prefactor);
    else if (!strcmp(a, "--prefactors")) {
        static const char *const pf[] = {"published", "si"};
        int k = 0;
        if (cli_gl_pick(a, v, pf, 2, &k))
            return -1;
        if (k == 0) /* the published forms: wr_gl_options_published */
            return wr_gl_options_published(o) == WR_OK ? 0 : -1;
        o->um_prefactor = WR_GL_UM_PREF_SI; /* the SI prefactors only */
        o->psi_prefactor = WR_GL_PSI_PREF_SI;
        return 0;
    } else
        return 1; /* not an energy option */
    return cli_parse_name(a, s);
}

