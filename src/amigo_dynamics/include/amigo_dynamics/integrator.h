/**
 * @file integrator.h
 * @brief One ODE interface for SUNDIALS CVODE (Adams, BDF) and fixed-step classical RK4 (the
 *        paper's method), with event (root) location and an optional projection step.
 *
 * Usage: amigo_ode_params_default(), set n (and method, tolerances, h_s, n_roots), validate,
 * amigo_ode_create() once (all allocation happens here), amigo_ode_reset() with the initial
 * condition (and again after every discontinuity: it calls CVodeReInit), then amigo_ode_advance()
 * repeatedly. advance() and reset() never allocate.
 *
 * Methods and why:
 * - AMIGO_ODE_CVODE_ADAMS: variable-order (1..12) Adams-Moulton with a fixed-point (functional)
 *   nonlinear iteration (SUNNonlinSol_FixedPoint, no Anderson acceleration). Ballistic flight is
 *   non-stiff (time scales of the spin and the orbit, minutes to hours), so the fixed-point
 *   corrector converges in one to three iterations and needs no Jacobian: a Newton corrector would
 *   cost n extra right-hand sides (difference-quotient dense Jacobian) every Jacobian update, each of
 *   them a full polyhedron evaluation. This is CVODE's own recommendation for non-stiff problems.
 * - AMIGO_ODE_CVODE_BDF: variable-order (1..5) BDF with a Newton corrector and a dense direct linear
 *   solver (SUNDenseMatrix + SUNLinSol_Dense, CVODE's internal difference-quotient Jacobian): for
 *   stiff phases (penalty contact with regolith).
 * - AMIGO_ODE_RK4: classical fixed-step 4th-order Runge-Kutta with step h_s; the last step before
 *   t_out is shortened so that the solution lands exactly on t_out.
 *
 * Events: n_roots functions g_i(t, y). CVODE locates their zeros itself (CVodeRootInit). RK4 checks
 * for a sign change of each g_i between the ends of every step (a zero at the end counts as a
 * crossing; a zero at the start does not, so a stop exactly on a root is not reported twice) and
 * locates it with the Illinois variant of regula falsi (bisection safeguard) on t -> g(RK4 step of
 * length dt from the step's start): a dense re-step, 4th-order accurate like the steps themselves.
 * The returned state is on the far side of the crossing (g has changed sign or is 0), within
 * 4 eps max(|t|, |h|) of the root in time, so the next advance does not find the same crossing again.
 * CVODE refuses to continue after a root when an event function is exactly 0 both at the root and a
 * roundoff-sized step later (cancellation, e.g. |r| - R at |r| ~ 1e4 m); advance then restarts CVODE
 * from the root state (CVodeReInit) and goes on.
 *
 * Projection: proj(t, y) is applied after every accepted RK4 step (e.g. quaternion renormalisation)
 * and to the y_out of every advance (all methods). CVODE's internal solution is not projected
 * (CVODE's own projection, CVodeSetProjFn, is BDF-only and needs an error correction); its
 * constraint drift stays within the tolerances.
 *
 * Status of advance: AMIGO_OK (t_out reached), AMIGO_INFO_EVENT (stopped at an event); failures:
 * AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_STATE (no reset yet, or the direction of integration
 * changed without a reset), AMIGO_ERR_CAPACITY (more than max_steps steps would be needed; RK4 checks
 * this before stepping, CVODE reports it as it happens and keeps its progress), AMIGO_ERR_INTEGRATOR
 * (CVODE failure, a right-hand side or root function returned < 0 (RK4: != 0), a non-finite derivative
 * or state; after an unrecoverable right-hand side failure CVODE is refused further evaluations until
 * the next reset, so that its fixed-point corrector cannot shrink the step indefinitely).
 * On failure y_out, t_reached and roots are untouched; the integrator's internal state is then the
 * last successfully reached one (RK4) or CVODE's (call reset before continuing).
 */
#ifndef AMIGO_DYNAMICS_INTEGRATOR_H
#define AMIGO_DYNAMICS_INTEGRATOR_H

#include <stddef.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Right-hand side dy/dt = f(t, y).
 * @return 0 ok, > 0 recoverable (CVODE retries with a smaller step; RK4 treats it as a failure),
 *         < 0 unrecoverable
 */
typedef int (*amigo_ode_rhs_fn)(double t, const double *y, double *ydot, void *user);
/** Event functions g[0..n_roots-1](t, y); an event is a zero crossing. @return 0 ok, != 0 failure */
typedef int (*amigo_ode_root_fn)(double t, const double *y, double *g /*n_roots*/, void *user);
/** Projection onto the constraint manifold in place, e.g. renormalise a quaternion. */
typedef void (*amigo_ode_project_fn)(double t, double *y, void *user);

/** Integration method. */
typedef enum amigo_ode_method {
    AMIGO_ODE_RK4 = 0,         /**< fixed-step classical RK4 (paper) */
    AMIGO_ODE_CVODE_ADAMS = 1, /**< CVODE Adams-Moulton, fixed-point corrector (non-stiff flight) */
    AMIGO_ODE_CVODE_BDF = 2    /**< CVODE BDF, Newton + dense linear solver (stiff contact) */
} amigo_ode_method;

/** Integrator parameters. Start from amigo_ode_params_default() and set at least n. */
typedef struct amigo_ode_params {
    amigo_ode_method method; /**< method (default CVODE Adams) */
    size_t n;                /**< [-] state size, >= 1 (default 0: must be set) */
    double rtol, atol;       /**< CVODE relative tolerance (0 < rtol < 1) and absolute tolerance (>= 0, units of y) */
    double h_s;              /**< [s] RK4 fixed step (> 0 for RK4); CVODE: max step (0 = none) */
    size_t n_roots;          /**< number of event functions (0 = none; then g may be NULL) */
    long max_steps;          /**< > 0: steps allowed per advance call */
} amigo_ode_params;

/**
 * Defaults: CVODE Adams, n = 0 (set it), rtol 1e-9, atol 1e-9, h_s 0 (no CVODE step limit; RK4 needs
 * h_s > 0), no roots, max_steps 1000000.
 */
amigo_ode_params amigo_ode_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (bad method, n = 0, rtol/atol/h_s/max_steps out of range or NaN) */
amigo_status amigo_ode_params_validate(const amigo_ode_params *p);

/** Opaque integrator: CVODE memory, SUNDIALS context, work vectors; allocated only in create. */
typedef struct amigo_ode amigo_ode;

/**
 * Create an integrator (all allocation happens here). It needs amigo_ode_reset() before advancing.
 * @param p    validated parameters (copied)
 * @param f    right-hand side (required)
 * @param g    event functions (required when p->n_roots > 0, ignored otherwise)
 * @param proj projection (may be NULL)
 * @param user passed to f, g, proj
 * @param out  the integrator (written only on success)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM, AMIGO_ERR_NOMEM, AMIGO_ERR_INTEGRATOR (SUNDIALS setup failed)
 */
amigo_status amigo_ode_create(const amigo_ode_params *p, amigo_ode_rhs_fn f, amigo_ode_root_fn g,
                              amigo_ode_project_fn proj, void *user, amigo_ode **out);

/**
 * Restart from (t0, y0): CVodeReInit (no allocation), forget the direction of integration and the
 * event history. Call it after every discontinuity of f (burn on/off, contact mode change).
 * @param t0 [s] initial time (finite)
 * @param y0 initial state, n values (finite)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_INTEGRATOR (CVodeReInit or a root function failed)
 */
amigo_status amigo_ode_reset(amigo_ode *o, double t0, const double *y0);

/**
 * Integrate to t_out (either direction from the reset time, but always the same one until the next
 * reset; t_out equal to the current time returns the current state). CVODE runs with
 * CVodeSetStopTime(t_out) and CV_NORMAL, so it never steps past t_out.
 * When an event function crosses zero first, stops there and returns AMIGO_INFO_EVENT with
 * roots[i] = +1 (g_i increasing) / -1 (decreasing) for the functions that crossed, 0 otherwise.
 * @param t_out     [s] target time (finite)
 * @param t_reached [s] out: time reached (t_out, or the event time)
 * @param y_out     out: state there, n values (projected when proj is set)
 * @param roots     out: n_roots directions, or NULL
 * @return AMIGO_OK, AMIGO_INFO_EVENT, or a failure listed in the file documentation
 */
amigo_status amigo_ode_advance(amigo_ode *o, double t_out, double *t_reached, double *y_out, int *roots);

/** Release everything (NULL-safe). */
void amigo_ode_destroy(amigo_ode *o);

/** Counters since the last reset. */
typedef struct amigo_ode_stats {
    long n_steps;     /**< accepted steps (RK4: full and shortened steps, not event re-steps) */
    long n_rhs;       /**< right-hand side evaluations (CVODE: incl. difference-quotient Jacobians) */
    long n_root_evals;/**< event function evaluations */
    double t_s;       /**< [s] current time of the integrator */
    double h_last_s;  /**< [s] last step size taken (0 before any step) */
} amigo_ode_stats;

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_STATE (no reset yet), AMIGO_ERR_INTEGRATOR */
amigo_status amigo_ode_get_stats(const amigo_ode *o, amigo_ode_stats *out);

/** @return the last SUNDIALS error message of @p o ("" when none; never NULL, "" for a NULL o). */
const char *amigo_ode_last_error(const amigo_ode *o);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_INTEGRATOR_H */
