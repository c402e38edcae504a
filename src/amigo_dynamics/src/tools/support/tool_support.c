/* Shared command-line support of the AMIGO tools (amigo_tool.h): parsing, clocks, body options and
 * mesh loading. Prints to stderr by design: tool code, not core code. */
#include "amigo_tool.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "amigo_dynamics/polygrav.h"

int amigo_tool_parse_double(const char *s, double *x)
{
    if (s == NULL || *s == '\0') return -1;
    char *end = NULL;
    errno = 0;
    double d = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !isfinite(d)) return -1;
    *x = d;
    return 0;
}

int amigo_tool_parse_vec(const char *s, size_t n, double *v)
{
    if (s == NULL || n == 0) return -1;
    double tmp[64];
    if (n > sizeof tmp / sizeof tmp[0]) return -1;
    const char *c = s;
    for (size_t k = 0; k < n; ++k) {
        char *end = NULL;
        errno = 0;
        tmp[k] = strtod(c, &end);
        if (end == c || errno != 0 || !isfinite(tmp[k])) return -1;
        c = end;
        if (k + 1 < n) {
            if (*c != ',') return -1;
            ++c;
        }
    }
    if (*c != '\0') return -1;
    memcpy(v, tmp, n * sizeof *v);
    return 0;
}

static double clock_s(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double amigo_tool_wall_s(void) { return clock_s(CLOCK_MONOTONIC); }
double amigo_tool_thread_cpu_s(void) { return clock_s(CLOCK_THREAD_CPUTIME_ID); }
double amigo_tool_process_cpu_s(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

amigo_tool_body_opts amigo_tool_body_opts_init(void)
{
    amigo_tool_body_opts o = { NULL, NULL, NULL, 0, 0, NAN, NAN, NAN };
    return o;
}

static int positive(const char *prog, const char *opt, const char *val, const char *unit, double *dst)
{
    double x;
    if (amigo_tool_parse_double(val, &x) != 0 || !(x > 0.0)) {
        fprintf(stderr, "%s: %s must be a positive number [%s], got '%s' (see --help)\n", prog, opt, unit, val);
        return -1;
    }
    *dst = x;
    return 1;
}

int amigo_tool_body_arg(const char *prog, int argc, char **argv, int *i, unsigned accept, amigo_tool_body_opts *o)
{
    const char *a = argv[*i];
    int shape = (accept & AMIGO_TOOL_OPT_SHAPE) != 0;
    if (shape && strcmp(a, "--zero-based") == 0) {
        o->zero_based = 1;
        return 1;
    }
    if ((accept & AMIGO_TOOL_OPT_FLIP) && strcmp(a, "--flip-inward") == 0) {
        o->flip_inward = 1;
        return 1;
    }
    int known = (shape && (strcmp(a, "--shape") == 0 || strcmp(a, "--units") == 0 || strcmp(a, "--data-dir") == 0)) ||
                ((accept & AMIGO_TOOL_OPT_GM) && strcmp(a, "--gm") == 0) ||
                ((accept & AMIGO_TOOL_OPT_DENSITY) && strcmp(a, "--density") == 0) ||
                ((accept & AMIGO_TOOL_OPT_PERIOD) && strcmp(a, "--period-h") == 0);
    if (!known) return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: %s needs a value (see --help)\n", prog, a);
        return -1;
    }
    const char *v = argv[++*i];
    if (strcmp(a, "--shape") == 0) {
        o->shape = v;
    } else if (strcmp(a, "--units") == 0) {
        if (strcmp(v, "km") != 0 && strcmp(v, "m") != 0) {
            fprintf(stderr, "%s: --units must be km or m, got '%s' (see --help)\n", prog, v);
            return -1;
        }
        o->units = v;
    } else if (strcmp(a, "--data-dir") == 0) {
        o->data_dir = v;
    } else if (strcmp(a, "--gm") == 0) {
        return positive(prog, a, v, "m^3/s^2", &o->gm_m3s2);
    } else if (strcmp(a, "--density") == 0) {
        return positive(prog, a, v, "kg/m^3", &o->density_kgm3);
    } else {
        return positive(prog, a, v, "h", &o->period_h);
    }
    return 1;
}

amigo_tool_load_result amigo_tool_body_load(const char *prog, const amigo_tool_body_opts *o, amigo_tool_body *out)
{
    if (o->shape == NULL) {
        fprintf(stderr, "%s: --shape NAME|FILE is required (see --help)\n", prog);
        return AMIGO_TOOL_BAD_ARGS;
    }
    if (!isnan(o->gm_m3s2) && !isnan(o->density_kgm3)) {
        fprintf(stderr, "%s: give --gm or --density, not both (see --help)\n", prog);
        return AMIGO_TOOL_BAD_ARGS;
    }
    amigo_tool_body b;
    memset(&b, 0, sizeof b);
    b.name = o->shape;
    b.gm_m3s2 = o->gm_m3s2;
    b.period_h = o->period_h;
    amigo_shape_load_opts lo = amigo_shape_load_opts_default();
    lo.flip_inward = o->flip_inward;
    char path[4096];
    const char *file = o->shape;
    struct stat sb;
    if (stat(o->shape, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        b.info = amigo_body_find(o->shape);
        if (b.info == NULL) {
            fprintf(stderr, "%s: --shape '%s' is neither a readable file nor a named body; bodies:", prog, o->shape);
            for (size_t k = 0; k < amigo_body_count(); ++k) fprintf(stderr, " %s", amigo_body_at(k)->name);
            fprintf(stderr, " (see --help)\n");
            return AMIGO_TOOL_BAD_ARGS;
        }
        if (o->units != NULL || o->zero_based) {
            fprintf(stderr, "%s: --units/--zero-based apply to shape files; body '%s' has its own (%s, %s)\n", prog,
                    b.info->name, b.info->units == AMIGO_SHAPE_UNITS_KM ? "km" : "m",
                    b.info->zero_based ? "zero-based" : "one-based");
            return AMIGO_TOOL_BAD_ARGS;
        }
        if (amigo_body_shape_path(b.info, o->data_dir, path, sizeof path) != AMIGO_OK) {
            fprintf(stderr, "%s: data path too long\n", prog);
            return AMIGO_TOOL_BAD_ARGS;
        }
        file = path;
        lo.units = b.info->units;
        lo.zero_based = b.info->zero_based;
        if (isnan(b.gm_m3s2) && isnan(o->density_kgm3)) b.gm_m3s2 = b.info->gm_m3s2;
        if (isnan(b.period_h)) b.period_h = b.info->period_s / 3600.0;
    } else {
        lo.units = (o->units != NULL && strcmp(o->units, "m") == 0) ? AMIGO_SHAPE_UNITS_M : AMIGO_SHAPE_UNITS_KM;
        lo.zero_based = o->zero_based;
    }
    amigo_errbuf eb = { { 0 } };
    amigo_status st = amigo_shape_load(file, &lo, &b.shape, &eb);
    if (st < 0) {
        fprintf(stderr, "%s: cannot load the shape: %s (%s)\n", prog, eb.msg[0] ? eb.msg : file, amigo_status_str(st));
        return AMIGO_TOOL_BAD_SHAPE;
    }
    b.flipped = st == AMIGO_INFO_FLIPPED;
    if (b.flipped) fprintf(stderr, "%s: note: inward-wound mesh flipped\n", prog);
    *out = b;
    return AMIGO_TOOL_LOADED;
}

int amigo_tool_body_density(const char *prog, const amigo_tool_body_opts *o, const amigo_tool_body *b, double *rho_kgm3)
{
    if (!isnan(o->density_kgm3)) {
        *rho_kgm3 = o->density_kgm3;
        return 0;
    }
    if (isnan(b->gm_m3s2)) {
        fprintf(stderr, "%s: a shape file needs --gm GM or --density RHO (see --help)\n", prog);
        return -1;
    }
    if (amigo_polygrav_density_for_gm(&b->shape, b->gm_m3s2, rho_kgm3) != AMIGO_OK) {
        fprintf(stderr, "%s: cannot derive a density from GM %g\n", prog, b->gm_m3s2);
        return -1;
    }
    return 0;
}

void amigo_tool_body_free(amigo_tool_body *b)
{
    if (b != NULL) amigo_shape_free(&b->shape);
}

void amigo_tool_list_bodies(FILE *f)
{
    for (size_t i = 0; i < amigo_body_count(); ++i) {
        const amigo_body_info *b = amigo_body_at(i);
        fprintf(f, "  %-14s GM %.12g m^3/s^2, period %.7g h, %s\n", b->name, b->gm_m3s2, b->period_s / 3600.0,
                b->shape_file);
    }
}
