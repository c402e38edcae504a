/**
 * @file gravity.c
 * @brief amigo_gravity (`./amigo gravity`): exact polyhedron gravity (polygrav.h) at the points of a
 *        CSV file, or a speed benchmark.
 *
 *   amigo_gravity --shape NAME|FILE [--units km|m] [--zero-based] [--flip-inward]
 *                 (--gm GM | --density RHO) --points PTS.csv
 *   amigo_gravity --shape NAME|FILE ... --bench
 *
 * Input CSV: header `x,y,z`, then one point per line in metres, asteroid_fixed (shape-file frame).
 * Output CSV on stdout: `x,y,z,U,gx,gy,gz,Hxx,Hxy,Hxz,Hyy,Hyz,Hzz,laplacian` (SI, %.17g).
 * --bench prints exactly `ns_per_face_point_1core: X` and `ns_per_face_point_all: Y` on stdout
 * (U + g + H for 1000 points outside and near the body), details on stderr.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"
#include "amigo_tool.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo_gravity --shape NAME|FILE [--units km|m] [--zero-based] [--flip-inward]\n"
            "                     (--gm GM | --density RHO) --points PTS.csv\n"
            "       amigo_gravity --shape NAME|FILE [...] --bench\n"
            "\n"
            "Exact constant-density polyhedron gravity (Werner & Scheeres 1997). Convention: U > 0, g = +grad U.\n"
            "  --shape NAME|FILE  a named body (below) or a shape file (OBJ, PDS v/f .tab, bare \"nv nf\")\n"
            "  --units km|m       unit of a shape file's coordinates (default km)\n"
            "  --zero-based       the shape file's face indices start at 0 (default 1)\n"
            "  --flip-inward      flip an inward-wound mesh instead of refusing it\n"
            "  --gm GM            [m^3/s^2] sets the density to GM / (G V); a named body brings its own GM\n"
            "  --density RHO      [kg/m^3] constant density\n"
            "  --points FILE      CSV with header x,y,z, metres, asteroid_fixed (shape-file frame); '-' = stdin\n"
            "                     output on stdout: x,y,z,U,gx,gy,gz,Hxx,Hxy,Hxz,Hyy,Hyz,Hzz,laplacian (SI)\n"
            "  --bench            time U+g+H at 1000 points outside and near the body; prints\n"
            "                     ns_per_face_point_1core: X and ns_per_face_point_all: Y\n"
            "  --kernel auto|scalar  evaluation kernel (default auto = AVX2 when the CPU has it)\n"
            "  --threads N        threads for the evaluation (default 0 = all cores)\n"
            "  --data-dir DIR     data directory of the named bodies (default %s)\n"
            "  --help             this text\n"
            "named bodies:\n",
            amigo_body_data_dir());
    amigo_tool_list_bodies(f);
}

/** Strip trailing CR/LF and surrounding blanks in place. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') ++s;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
    return s;
}

/** Read the points CSV. @return 0 ok (malloc'd *pts, *n), -1 error (message printed) */
static int read_points(const char *path, double **pts, size_t *n)
{
    FILE *fp = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    if (fp == NULL) {
        fprintf(stderr, "amigo_gravity: %s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    char *line = NULL;
    size_t cap = 0, ln = 0, cnt = 0, pcap = 0;
    double *p = NULL;
    int header = 0, rc = 0;
    while (getline(&line, &cap, fp) >= 0) {
        ++ln;
        char *s = trim(line);
        if (*s == '\0' || *s == '#') continue;
        if (!header) {
            char h[64];
            size_t k = 0;
            for (const char *c = s; *c && k + 1 < sizeof h; ++c)
                if (*c != ' ' && *c != '\t') h[k++] = *c;
            h[k] = '\0';
            if (strcmp(h, "x,y,z") != 0) {
                fprintf(stderr, "amigo_gravity: %s:%zu: expected the header 'x,y,z', got '%.60s'\n", path, ln, s);
                rc = -1;
                break;
            }
            header = 1;
            continue;
        }
        double x[3];
        char *c = s;
        int ok = 1;
        for (int i = 0; i < 3 && ok; ++i) {
            char *end = NULL;
            errno = 0;
            x[i] = strtod(c, &end);
            if (end == c || errno != 0 || !isfinite(x[i])) ok = 0;
            c = end;
            while (ok && (*c == ' ' || *c == '\t')) ++c;
            if (ok && i < 2) {
                if (*c != ',') ok = 0;
                else ++c;
            }
        }
        if (!ok || *c != '\0') {
            fprintf(stderr, "amigo_gravity: %s:%zu: expected three finite numbers x,y,z, got '%.60s'\n", path, ln, s);
            rc = -1;
            break;
        }
        if (cnt == pcap) {
            pcap = pcap ? 2 * pcap : 1024;
            double *q = realloc(p, 3 * pcap * sizeof *q);
            if (q == NULL) {
                fprintf(stderr, "amigo_gravity: out of memory\n");
                rc = -1;
                break;
            }
            p = q;
        }
        memcpy(p + 3 * cnt, x, sizeof x);
        ++cnt;
    }
    if (rc == 0 && !header) {
        fprintf(stderr, "amigo_gravity: %s:%zu: empty file: expected the header 'x,y,z'\n", path, ln ? ln : 1);
        rc = -1;
    }
    free(line);
    if (fp != stdin) fclose(fp);
    if (rc != 0) {
        free(p);
        return -1;
    }
    *pts = p;
    *n = cnt;
    return 0;
}

/** 1000 points outside and near the body: vertex directions from the CoM, 1.02 to 1.5 times as far. */
static double *bench_points(const amigo_shape *s, const double com[3], size_t n)
{
    double *p = malloc(3 * n * sizeof *p);
    if (p == NULL) return NULL;
    unsigned long long st = 0x9e3779b97f4a7c15ULL;
    for (size_t i = 0; i < n; ++i) {
        st ^= st << 13; st ^= st >> 7; st ^= st << 17;
        size_t v = (size_t)(st % s->n_vertices);
        double fac = 1.02 + 0.48 * (double)i / (double)(n > 1 ? n - 1 : 1);
        for (int j = 0; j < 3; ++j) p[3 * i + j] = com[j] + fac * (s->v_PO_A_m[3 * v + j] - com[j]);
    }
    return p;
}

int main(int argc, char **argv)
{
    static const char prog[] = "amigo_gravity";
    const char *points = NULL, *kernel_arg = "auto";
    int bench = 0, threads = 0;
    amigo_tool_body_opts bo = amigo_tool_body_opts_init();
    const unsigned accept = AMIGO_TOOL_OPT_SHAPE | AMIGO_TOOL_OPT_FLIP | AMIGO_TOOL_OPT_GM | AMIGO_TOOL_OPT_DENSITY;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int has_val = i + 1 < argc;
        int used = amigo_tool_body_arg(prog, argc, argv, &i, accept, &bo);
        if (used < 0) return 2;
        if (used > 0) continue;
#define NEED_VAL                                                                 \
    do {                                                                         \
        if (!has_val) {                                                          \
            fprintf(stderr, "amigo_gravity: %s needs a value (see --help)\n", a); \
            return 2;                                                            \
        }                                                                        \
    } while (0)
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--points") == 0) {
            NEED_VAL;
            points = argv[++i];
        } else if (strcmp(a, "--bench") == 0) {
            bench = 1;
        } else if (strcmp(a, "--kernel") == 0) {
            NEED_VAL;
            kernel_arg = argv[++i];
            if (strcmp(kernel_arg, "auto") != 0 && strcmp(kernel_arg, "scalar") != 0) {
                fprintf(stderr, "amigo_gravity: --kernel must be auto or scalar, got '%s'\n", kernel_arg);
                return 2;
            }
        } else if (strcmp(a, "--threads") == 0) {
            NEED_VAL;
            double t;
            if (amigo_tool_parse_double(argv[++i], &t) || t < 0 || t > 256 || t != floor(t)) {
                fprintf(stderr, "amigo_gravity: --threads must be an integer 0..256, got '%s'\n", argv[i]);
                return 2;
            }
            threads = (int)t;
        } else {
            fprintf(stderr, "amigo_gravity: unknown argument '%s' (see --help)\n", a);
            return 2;
        }
#undef NEED_VAL
    }
    if (bo.shape == NULL) {
        fprintf(stderr, "amigo_gravity: --shape NAME|FILE is required (see --help)\n");
        return 2;
    }
    if (!bench && points == NULL) {
        fprintf(stderr, "amigo_gravity: --points PTS.csv (or --bench) is required (see --help)\n");
        return 2;
    }

    /* shape and density */
    amigo_tool_body body;
    amigo_tool_load_result lr = amigo_tool_body_load(prog, &bo, &body);
    if (lr != AMIGO_TOOL_LOADED) return lr == AMIGO_TOOL_BAD_ARGS ? 2 : 1;
    amigo_shape shape = body.shape;
    double rho;
    if (bench && isnan(body.gm_m3s2) && isnan(bo.density_kgm3)) {
        rho = 2000.0;
        fprintf(stderr, "amigo_gravity: no --gm/--density: benchmark at 2000 kg/m^3\n");
    } else if (amigo_tool_body_density(prog, &bo, &body, &rho) != 0) {
        amigo_tool_body_free(&body);
        return isnan(body.gm_m3s2) ? 2 : 1;
    }
    amigo_status st;
    amigo_polygrav_opts po = amigo_polygrav_opts_default();
    po.kernel = strcmp(kernel_arg, "scalar") == 0 ? AMIGO_POLYGRAV_KERNEL_SCALAR : AMIGO_POLYGRAV_KERNEL_AUTO;
    amigo_polygrav *g = NULL;
    st = amigo_polygrav_create_ex(&shape, rho, &po, &g);
    if (st != AMIGO_OK) {
        fprintf(stderr, "amigo_gravity: cannot build the gravity model: %s\n", amigo_status_str(st));
        amigo_tool_body_free(&body);
        return 1;
    }
    double com[3];
    amigo_polygrav_com(g, com);
    fprintf(stderr, "amigo_gravity: %s: %zu vertices, %zu faces, volume %.9g m^3, density %.9g kg/m^3, GM %.9g m^3/s^2, "
            "CoM (%.6g, %.6g, %.6g) m from the file origin, kernel %s\n", body.name, shape.n_vertices,
            shape.n_faces, amigo_polygrav_volume(g), rho, amigo_polygrav_gm(g), com[0], com[1], com[2],
            amigo_polygrav_kernel_name(g));

    int rc = 0;
    if (bench) {
        const size_t n = 1000;
        double *P = bench_points(&shape, com, n);
        amigo_field_sample *out = malloc(n * sizeof *out);
        if (P == NULL || out == NULL) {
            fprintf(stderr, "amigo_gravity: out of memory\n");
            rc = 1;
        } else {
            amigo_polygrav_eval_batch(g, 8, P, out, 1); /* warm-up (workspace pages, caches) */
            double nf = (double)shape.n_faces;
            double c0 = amigo_tool_thread_cpu_s();
            double t0 = amigo_tool_wall_s();
            amigo_polygrav_eval_batch(g, n, P, out, 1);
            double t1 = amigo_tool_wall_s();
            double c1 = amigo_tool_thread_cpu_s();
            amigo_polygrav_eval_batch(g, n, P, out, threads);
            double t2 = amigo_tool_wall_s();
            double ns1 = (t1 - t0) * 1e9 / ((double)n * nf), nsa = (t2 - t1) * 1e9 / ((double)n * nf);
            double chk = 0.0;
            for (size_t i = 0; i < n; ++i) chk += out[i].U_m2ps2;
            fprintf(stderr, "amigo_gravity: bench %zu points x %zu faces, 1 core %.3f s wall (%.3f s CPU: %.3f ns per face-point), "
                    "all cores %.3f s wall (speed-up %.2f), mean U %.9g m^2/s^2\n", n, shape.n_faces, t1 - t0, c1 - c0,
                    (c1 - c0) * 1e9 / ((double)n * nf), t2 - t1, ns1 / nsa, chk / (double)n);
            printf("ns_per_face_point_1core: %.3f\n", ns1);
            printf("ns_per_face_point_all: %.3f\n", nsa);
        }
        free(P);
        free(out);
    } else {
        double *P = NULL;
        size_t n = 0;
        if (read_points(points, &P, &n) != 0) {
            rc = 1;
        } else {
            amigo_field_sample *out = malloc((n ? n : 1) * sizeof *out);
            if (out == NULL) {
                fprintf(stderr, "amigo_gravity: out of memory\n");
                rc = 1;
            } else if ((st = amigo_polygrav_eval_batch(g, n, P, out, threads)) != AMIGO_OK) {
                fprintf(stderr, "amigo_gravity: evaluation failed: %s\n", amigo_status_str(st));
                rc = 1;
            } else {
                printf("x,y,z,U,gx,gy,gz,Hxx,Hxy,Hxz,Hyy,Hyz,Hzz,laplacian\n");
                for (size_t i = 0; i < n; ++i) {
                    const amigo_field_sample *f = out + i;
                    printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", P[3 * i],
                           P[3 * i + 1], P[3 * i + 2], f->U_m2ps2, f->g_A_mps2[0], f->g_A_mps2[1], f->g_A_mps2[2],
                           f->H_A_ps2[0], f->H_A_ps2[1], f->H_A_ps2[2], f->H_A_ps2[3], f->H_A_ps2[4], f->H_A_ps2[5],
                           f->laplacian_ps2);
                }
                if (fflush(stdout) != 0 || ferror(stdout)) {
                    fprintf(stderr, "amigo_gravity: write error on stdout\n");
                    rc = 1;
                }
            }
            free(out);
        }
        free(P);
    }
    amigo_polygrav_destroy(g);
    amigo_tool_body_free(&body);
    return rc;
}
