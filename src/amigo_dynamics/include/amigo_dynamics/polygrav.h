/**
 * @file polygrav.h
 * @brief Exact gravity of a constant-density polyhedron (Werner & Scheeres 1997, Celest. Mech. 65:313;
 *        the paper's eq 1 gravity term): potential U, acceleration g = +grad U, gradient tensor
 *        H = grad grad U and Laplacian, at any point, on the surface included.
 *
 * Convention (as in data/oracles): U > 0 (U -> +GM/r far away), g = +grad U,
 *   U   =  G rho/2 [ sum_e L_e r_e.E_e.r_e - sum_f w_f r_f.F_f.r_f ]
 *   g   =  G rho   [-sum_e L_e E_e r_e     + sum_f w_f F_f r_f     ]
 *   H   =  G rho   [ sum_e L_e E_e         - sum_f w_f F_f         ]
 *   lap = -G rho sum_f w_f   (-4 pi G rho inside, 0 outside)
 * with r_e, r_f from the field point to a vertex of edge e / face f, F_f = n_f n_f^T,
 * E_e = n_A n_e^A^T + n_B n_e^B^T, L_e = ln((r1+r2+e)/(r1+r2-e)), w_f the signed solid angle of face f.
 *
 * The asteroid-fixed frame A is the shape file's frame: no recentring (positions r_PO_A from the file
 * origin O; the centre of mass is reported by amigo_polygrav_com()).
 *
 * Points on the surface: on a face (in its plane, inside the triangle) that face's w_f is set to 0,
 * the mean of its two one-sided limits +-2 pi; on an edge (or at a vertex) the edge's L_e is set to 0.
 * U and g are continuous there and these are their exact values; the Laplacian is then -G rho times
 * the solid angle of the body seen from the point (-2 pi G rho on a face). H itself is discontinuous
 * across a face (the returned value is the mean of the two sides) and diverges logarithmically at an
 * edge: there the returned H omits the divergent edge term (a regularised value, finite, not a limit).
 * "On" means within a relative 1e-14 of the face plane / edge line.
 *
 * Kernels: the plain double-precision scalar reference (amigo_polygrav_eval_ref, always present) and,
 * when the CPU has AVX2 + FMA (runtime check; the file is built with -mavx2 -mfma on x86-64), two
 * vectorised kernels with their own 1-2 ulp log/atan2 (one division each): a 4-point kernel (one point
 * per SIMD lane; amigo_polygrav_eval_batch) and a 1-point kernel (four faces/edges per lane group;
 * amigo_polygrav_eval). Both agree with the reference to ~1e-13 relative (tested at 1e-12).
 * Measured with `amigo_gravity --shape itokawa --bench` (49152-face Itokawa Q64, 1000 points near the
 * body, AMD EPYC with AVX2/FMA, no AVX-512, 2 cores): 9.6 ns per face and point on one core for U + g + H
 * (9.8-10.3 ns of thread CPU time on a loaded machine), 4.9 ns with both cores (speed-up 1.98); the
 * scalar reference takes 92 ns. The esa/polyhedral-gravity-model peer is quoted at ~400 ns (issue 3):
 * ~40x slower than this kernel on one core.
 * See amigo_polygrav_kernel_name() for the kernel in use.
 */
#ifndef AMIGO_DYNAMICS_POLYGRAV_H
#define AMIGO_DYNAMICS_POLYGRAV_H

#include <stddef.h>

#include "amigo_dynamics/field.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque model: per-face and per-edge dyads (precomputed once), per-thread workspaces. */
typedef struct amigo_polygrav amigo_polygrav;

/** Which evaluation kernel a model uses. */
typedef enum amigo_polygrav_kernel {
    AMIGO_POLYGRAV_KERNEL_AUTO = 0,   /**< fastest available on this CPU */
    AMIGO_POLYGRAV_KERNEL_SCALAR = 1, /**< plain double-precision reference loop */
    AMIGO_POLYGRAV_KERNEL_AVX2 = 2    /**< AVX2+FMA kernels (AMIGO_ERR_UNSUPPORTED when the CPU/build lacks them) */
} amigo_polygrav_kernel;

/** Creation options. Start from amigo_polygrav_opts_default(). */
typedef struct amigo_polygrav_opts {
    amigo_polygrav_kernel kernel; /**< kernel choice (default AUTO) */
    int max_threads;              /**< [-] batch threads at most; 0 = online cores (default). Workspaces
                                       for max_threads + 2 concurrent callers are allocated at create. */
} amigo_polygrav_opts;

/** @return defaults: AUTO kernel, max_threads = 0 (all online cores). */
amigo_polygrav_opts amigo_polygrav_opts_default(void);

/**
 * Build the model of a validated, outward-wound mesh at constant density (the mesh is copied: it
 * may be freed afterwards).
 * @param s            mesh (amigo_shape_load / _from_arrays), metres, asteroid_fixed
 * @param density_kgm3 [kg/m^3] > 0
 * @param out          new model (written only on success); free with amigo_polygrav_destroy()
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (density <= 0),
 *         AMIGO_ERR_MESH (not closed / not consistently wound / non-positive volume), AMIGO_ERR_NOMEM
 */
amigo_status amigo_polygrav_create(const amigo_shape *s, double density_kgm3, amigo_polygrav **out);

/**
 * As amigo_polygrav_create() with options (NULL = defaults).
 * @return as amigo_polygrav_create(), plus AMIGO_ERR_PARAM (bad options) and AMIGO_ERR_UNSUPPORTED
 *         (AVX2 kernel requested on a CPU/build without it)
 */
amigo_status amigo_polygrav_create_ex(const amigo_shape *s, double density_kgm3, const amigo_polygrav_opts *opts,
                                      amigo_polygrav **out);

/** Free a model (NULL-safe). */
void amigo_polygrav_destroy(amigo_polygrav *g);

/**
 * U, g, H and Laplacian at one point. Thread-safe on a const model; never allocates (uses one of the
 * model's workspaces when one is free, otherwise the scalar reference kernel).
 * @param g        model
 * @param r_PO_A_m [m] field point relative to the file origin, asteroid_fixed; anywhere (surface included)
 * @param out      sample (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_polygrav_eval(const amigo_polygrav *g, const double r_PO_A_m[3], amigo_field_sample *out);

/**
 * The plain double-precision scalar reference evaluation (same conventions as amigo_polygrav_eval;
 * what the fast kernel is tested against). Thread-safe, no allocation, no workspace.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_polygrav_eval_ref(const amigo_polygrav *g, const double r_PO_A_m[3], amigo_field_sample *out);

/**
 * Many points per sweep (the fast kernel evaluates four points per pass over the mesh), split over
 * threads (pthreads, created per call when n_threads > 1; the evaluation itself does not allocate).
 * @param n         number of points (0 allowed)
 * @param r_PO_A_m  [m] 3n coordinates, asteroid_fixed
 * @param out       n samples (all untouched on failure)
 * @param n_threads threads to use, 0 = all (clamped to the model's max_threads)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (any point), AMIGO_ERR_RANGE (n_threads < 0)
 */
amigo_status amigo_polygrav_eval_batch(const amigo_polygrav *g, size_t n, const double *r_PO_A_m,
                                       amigo_field_sample *out, int n_threads);

/** @return the field interface (eval = amigo_polygrav_eval, ctx = g) for field.h consumers. */
amigo_field amigo_polygrav_field(const amigo_polygrav *g);

/** @return [m^3/s^2] G rho V of the model (0 for NULL). */
double amigo_polygrav_gm(const amigo_polygrav *g);

/** @return [kg/m^3] the model's density (0 for NULL). */
double amigo_polygrav_density(const amigo_polygrav *g);

/** @return [m^3] the enclosed volume (0 for NULL). */
double amigo_polygrav_volume(const amigo_polygrav *g);

/** Centre of mass relative to the file origin. @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_polygrav_com(const amigo_polygrav *g, double com_PO_A_m[3]);

/** @return number of faces of the model (0 for NULL). */
size_t amigo_polygrav_n_faces(const amigo_polygrav *g);

/** @return "avx2" or "scalar": the kernel amigo_polygrav_eval / _eval_batch use ("none" for NULL). */
const char *amigo_polygrav_kernel_name(const amigo_polygrav *g);

/**
 * Density that gives a body's GM with this mesh: GM / (G V).
 * @param gm_m3s2      [m^3/s^2] > 0
 * @param density_kgm3 result [kg/m^3] (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (gm <= 0 or volume <= 0)
 */
amigo_status amigo_polygrav_density_for_gm(const amigo_shape *s, double gm_m3s2, double *density_kgm3);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_POLYGRAV_H */
