/**
 * @file field.h
 * @brief The gravity-field interface every consumer (dynamics, planner, tracker) calls.
 *
 * A field is a function pointer plus an immutable context, so the exact polyhedron
 * (amigo_polygrav), a point mass or a degree-2 harmonic model (amigo_env) can stand behind it.
 * Positions are r_PO_A: the field point P relative to the shape-file origin O, in asteroid_fixed
 * (A) components, metres. Convention (as in data/oracles): U > 0, g = +grad U, H = grad grad U.
 */
#ifndef AMIGO_DYNAMICS_FIELD_H
#define AMIGO_DYNAMICS_FIELD_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a field returns at one point. */
typedef struct amigo_field_sample {
    double U_m2ps2;        /**< [m^2/s^2] potential, > 0 */
    double g_A_mps2[3];    /**< [m/s^2]   acceleration = +grad U, asteroid_fixed */
    double H_A_ps2[6];     /**< [1/s^2]   grad grad U packed xx xy xz yy yz zz, asteroid_fixed */
    double laplacian_ps2;  /**< [1/s^2]   -4 pi G rho inside, 0 outside (from the model, not from trace H) */
} amigo_field_sample;

/**
 * Evaluate a field. Thread-safe for a const context; never allocates.
 * @param ctx      the model (const)
 * @param r_PO_A_m [m] field point, asteroid_fixed
 * @param out      sample (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
typedef amigo_status (*amigo_field_eval_fn)(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out);

/** A field: function plus context. */
typedef struct amigo_field {
    amigo_field_eval_fn eval; /**< evaluator */
    const void *ctx;          /**< model it evaluates */
} amigo_field;

/** Convenience: out = field(r). @return AMIGO_ERR_NULL when @p f or its eval is NULL. */
static inline amigo_status amigo_field_eval(const amigo_field *f, const double r_PO_A_m[3], amigo_field_sample *out)
{
    if (f == 0 || f->eval == 0) return AMIGO_ERR_NULL;
    return f->eval(f->ctx, r_PO_A_m, out);
}

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_FIELD_H */
