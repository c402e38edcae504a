/* ODE integrators behind one interface: SUNDIALS CVODE (Adams / BDF) and fixed-step RK4.
 * See integrator.h for the method choices, event semantics and status codes. */
#include "amigo_dynamics/integrator.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

struct amigo_ode {
    amigo_ode_params p;
    amigo_ode_rhs_fn f;
    amigo_ode_root_fn g;
    amigo_ode_project_fn proj;
    void *user;
    int ready;   /* reset has been called */
    int fatal;   /* CVODE: the right-hand side failed unrecoverably since the last reset */
    int after_root; /* CVODE: the last advance stopped at a root */
    int dir;     /* direction of integration since the last reset: 0 unknown, +1, -1 */
    double t;    /* current time */
    double *y;   /* current state (RK4: the integrator state; CVODE: a copy of the last output) */
    /* RK4 work */
    double *k1, *k2, *k3, *k4, *ytmp, *ynew, *ytrial;
    double *gprev, *gnew, *gtrial;
    int *rootdir;
    long n_steps, n_rhs, n_g;
    double h_last;
    /* CVODE */
    SUNContext ctx;
    N_Vector yv;
    SUNMatrix A;
    SUNLinearSolver LS;
    SUNNonlinearSolver NLS;
    void *mem;
    char last_error[256];
};

amigo_ode_params amigo_ode_params_default(void)
{
    amigo_ode_params p;
    memset(&p, 0, sizeof p);
    p.method = AMIGO_ODE_CVODE_ADAMS;
    p.n = 0;
    p.rtol = 1e-9;
    p.atol = 1e-9;
    p.h_s = 0.0;
    p.n_roots = 0;
    p.max_steps = 1000000;
    return p;
}

amigo_status amigo_ode_params_validate(const amigo_ode_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (p->method != AMIGO_ODE_RK4 && p->method != AMIGO_ODE_CVODE_ADAMS && p->method != AMIGO_ODE_CVODE_BDF)
        return AMIGO_ERR_PARAM;
    if (p->n < 1) return AMIGO_ERR_PARAM;
    if (!isfinite(p->rtol) || !(p->rtol > 0.0) || !(p->rtol < 1.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->atol) || p->atol < 0.0) return AMIGO_ERR_PARAM;
    if (!isfinite(p->h_s) || p->h_s < 0.0) return AMIGO_ERR_PARAM;
    if (p->method == AMIGO_ODE_RK4 && !(p->h_s > 0.0)) return AMIGO_ERR_PARAM;
    if (p->max_steps <= 0) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

/* ---------------- CVODE callbacks ---------------- */

static int cv_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    amigo_ode *o = (amigo_ode *)ud;
    /* Sticky failure: CVODE's fixed-point corrector (6.4) treats a failed right-hand side inside the
     * corrector as a convergence failure and keeps shrinking the step; refusing every later call
     * makes the failure reach CVode's return promptly. Cleared by reset. */
    if (o->fatal) return -1;
    double *yd = N_VGetArrayPointer(ydot);
    int rc = o->f(t, N_VGetArrayPointer(y), yd, o->user);
    if (rc < 0) {
        o->fatal = 1;
        return rc;
    }
    if (rc > 0) return rc;
    for (size_t i = 0; i < o->p.n; ++i)
        if (!isfinite(yd[i])) { /* a NaN derivative is a defect, not a step-size problem */
            o->fatal = 1;
            return -1;
        }
    return 0;
}

static int cv_root(realtype t, N_Vector y, realtype *gout, void *ud)
{
    amigo_ode *o = (amigo_ode *)ud;
    return o->g(t, N_VGetArrayPointer(y), gout, o->user);
}

/* The core never prints: SUNDIALS messages are kept for amigo_ode_last_error(). */
static void cv_err(int code, const char *module, const char *function, char *msg, void *ud)
{
    amigo_ode *o = (amigo_ode *)ud;
    snprintf(o->last_error, sizeof o->last_error, "%s:%s (%d): %s", module ? module : "?",
             function ? function : "?", code, msg ? msg : "");
}

/* ---------------- create / destroy ---------------- */

void amigo_ode_destroy(amigo_ode *o)
{
    if (o == NULL) return;
    if (o->mem) CVodeFree(&o->mem);
    if (o->NLS) SUNNonlinSolFree(o->NLS);
    if (o->LS) SUNLinSolFree(o->LS);
    if (o->A) SUNMatDestroy(o->A);
    if (o->yv) N_VDestroy(o->yv);
    if (o->ctx) SUNContext_Free(&o->ctx);
    free(o->y);
    free(o->k1);
    free(o->k2);
    free(o->k3);
    free(o->k4);
    free(o->ytmp);
    free(o->ynew);
    free(o->ytrial);
    free(o->gprev);
    free(o->gnew);
    free(o->gtrial);
    free(o->rootdir);
    free(o);
}

amigo_status amigo_ode_create(const amigo_ode_params *p, amigo_ode_rhs_fn f, amigo_ode_root_fn g,
                              amigo_ode_project_fn proj, void *user, amigo_ode **out)
{
    if (p == NULL || f == NULL || out == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_ode_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (p->n_roots > 0 && g == NULL) return AMIGO_ERR_NULL;

    amigo_ode *o = (amigo_ode *)calloc(1, sizeof *o);
    if (o == NULL) return AMIGO_ERR_NOMEM;
    o->p = *p;
    o->f = f;
    o->g = p->n_roots > 0 ? g : NULL;
    o->proj = proj;
    o->user = user;
    size_t n = p->n, nr = p->n_roots > 0 ? p->n_roots : 1;

    o->y = (double *)calloc(n, sizeof(double));
    o->gprev = (double *)calloc(nr, sizeof(double));
    o->gnew = (double *)calloc(nr, sizeof(double));
    o->gtrial = (double *)calloc(nr, sizeof(double));
    o->rootdir = (int *)calloc(nr, sizeof(int));
    if (!o->y || !o->gprev || !o->gnew || !o->gtrial || !o->rootdir) goto nomem;

    if (p->method == AMIGO_ODE_RK4) {
        o->k1 = (double *)calloc(n, sizeof(double));
        o->k2 = (double *)calloc(n, sizeof(double));
        o->k3 = (double *)calloc(n, sizeof(double));
        o->k4 = (double *)calloc(n, sizeof(double));
        o->ytmp = (double *)calloc(n, sizeof(double));
        o->ynew = (double *)calloc(n, sizeof(double));
        o->ytrial = (double *)calloc(n, sizeof(double));
        if (!o->k1 || !o->k2 || !o->k3 || !o->k4 || !o->ytmp || !o->ynew || !o->ytrial) goto nomem;
        *out = o;
        return AMIGO_OK;
    }

    /* CVODE (SUNDIALS 6.4: a SUNContext owns the profiler/logger; serial: comm = NULL) */
    if (SUNContext_Create(NULL, &o->ctx) != 0) goto fail;
    o->yv = N_VNew_Serial((sunindextype)n, o->ctx);
    if (o->yv == NULL) goto nomem;
    N_VConst(0.0, o->yv);
    o->mem = CVodeCreate(p->method == AMIGO_ODE_CVODE_BDF ? CV_BDF : CV_ADAMS, o->ctx);
    if (o->mem == NULL) goto nomem;
    if (CVodeSetErrHandlerFn(o->mem, cv_err, o) != CV_SUCCESS) goto fail;
    if (CVodeInit(o->mem, cv_rhs, 0.0, o->yv) != CV_SUCCESS) goto fail;
    if (CVodeSetUserData(o->mem, o) != CV_SUCCESS) goto fail;
    if (CVodeSStolerances(o->mem, p->rtol, p->atol) != CV_SUCCESS) goto fail;
    if (CVodeSetMaxNumSteps(o->mem, p->max_steps) != CV_SUCCESS) goto fail;
    if (p->h_s > 0.0 && CVodeSetMaxStep(o->mem, p->h_s) != CV_SUCCESS) goto fail;
    if (p->method == AMIGO_ODE_CVODE_BDF) {
        o->A = SUNDenseMatrix((sunindextype)n, (sunindextype)n, o->ctx);
        if (o->A == NULL) goto nomem;
        o->LS = SUNLinSol_Dense(o->yv, o->A, o->ctx);
        if (o->LS == NULL) goto nomem;
        if (CVodeSetLinearSolver(o->mem, o->LS, o->A) != CV_SUCCESS) goto fail;
    } else {
        o->NLS = SUNNonlinSol_FixedPoint(o->yv, 0, o->ctx);
        if (o->NLS == NULL) goto nomem;
        if (CVodeSetNonlinearSolver(o->mem, o->NLS) != CV_SUCCESS) goto fail;
    }
    if (p->n_roots > 0 && CVodeRootInit(o->mem, (int)p->n_roots, cv_root) != CV_SUCCESS) goto fail;
    *out = o;
    return AMIGO_OK;
nomem:
    amigo_ode_destroy(o);
    return AMIGO_ERR_NOMEM;
fail:
    amigo_ode_destroy(o);
    return AMIGO_ERR_INTEGRATOR;
}

/* ---------------- reset ---------------- */

amigo_status amigo_ode_reset(amigo_ode *o, double t0, const double *y0)
{
    if (o == NULL || y0 == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t0)) return AMIGO_ERR_NONFINITE;
    for (size_t i = 0; i < o->p.n; ++i)
        if (!isfinite(y0[i])) return AMIGO_ERR_NONFINITE;
    if (o->p.method == AMIGO_ODE_RK4) {
        if (o->g) {
            if (o->g(t0, y0, o->gtrial, o->user) != 0) return AMIGO_ERR_INTEGRATOR;
            memcpy(o->gprev, o->gtrial, o->p.n_roots * sizeof(double));
        }
    } else {
        memcpy(N_VGetArrayPointer(o->yv), y0, o->p.n * sizeof(double));
        if (CVodeReInit(o->mem, t0, o->yv) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
    }
    memcpy(o->y, y0, o->p.n * sizeof(double));
    o->t = t0;
    o->dir = 0;
    o->ready = 1;
    o->fatal = 0;
    o->after_root = 0;
    o->n_steps = o->n_rhs = o->n_g = 0;
    o->h_last = 0.0;
    return AMIGO_OK;
}

/* ---------------- RK4 ---------------- */

/* One classical RK4 step of (signed) length h from (t, y) with k1 = f(t, y) given; result in yout
 * (projected). @return 0 ok, != 0 when f failed or the result is not finite. */
static int rk4_step(amigo_ode *o, double t, const double *y, double h, double *yout)
{
    size_t n = o->p.n;
    double hh = 0.5 * h;
    for (size_t i = 0; i < n; ++i) o->ytmp[i] = y[i] + hh * o->k1[i];
    if (o->f(t + hh, o->ytmp, o->k2, o->user) != 0) return 1;
    for (size_t i = 0; i < n; ++i) o->ytmp[i] = y[i] + hh * o->k2[i];
    if (o->f(t + hh, o->ytmp, o->k3, o->user) != 0) return 1;
    for (size_t i = 0; i < n; ++i) o->ytmp[i] = y[i] + h * o->k3[i];
    if (o->f(t + h, o->ytmp, o->k4, o->user) != 0) return 1;
    o->n_rhs += 3;
    double h6 = h / 6.0;
    for (size_t i = 0; i < n; ++i) {
        yout[i] = y[i] + h6 * (o->k1[i] + 2.0 * o->k2[i] + 2.0 * o->k3[i] + o->k4[i]);
        if (!isfinite(yout[i])) return 1;
    }
    if (o->proj) o->proj(t + h, yout, o->user);
    return 0;
}

/* a crossing between a (start of the step, not counted when 0) and b (end; 0 counts) */
static int crossed(double a, double b) { return a != 0.0 && (b == 0.0 || (a < 0.0) != (b < 0.0)); }

/* Locate the zero of g_i(t + dt, RK4 step of dt from y) for dt in (0, h] (signed), given the
 * crossing between ga = g_i(0) and gb = g_i(h). Illinois regula falsi with bisection guard.
 * @return 0 and *dt_after (the bracket end past the crossing), != 0 on failure */
static int rk4_locate(amigo_ode *o, size_t i, double t, const double *y, double h, double ga, double gb,
                      double *dt_after)
{
    double a = 0.0, b = h;
    const int sa = ga < 0.0 ? -1 : 1;
    const double tol = 4.0 * DBL_EPSILON * fmax(fabs(t), fabs(h));
    int side = 0;
    for (int it = 0; it < 200 && gb != 0.0 && fabs(b - a) > tol; ++it) {
        double c = (a * gb - b * ga) / (gb - ga);
        /* keep c strictly inside the bracket; fall back to bisection */
        if (!isfinite(c) || !((c - a) * (b - c) > 0.0)) c = 0.5 * (a + b);
        if (c == a || c == b) break;
        if (rk4_step(o, t, y, c, o->ytrial) != 0) return 1;
        if (o->g(t + c, o->ytrial, o->gtrial, o->user) != 0) return 1;
        o->n_g++;
        double gc = o->gtrial[i];
        if (!isfinite(gc)) return 1;
        if (gc == 0.0 || (gc < 0.0 ? -1 : 1) != sa) { /* c is past the crossing */
            b = c;
            gb = gc;
            if (side == -1) ga *= 0.5;
            side = -1;
        } else {
            a = c;
            ga = gc;
            if (side == 1) gb *= 0.5;
            side = 1;
        }
    }
    *dt_after = b;
    return 0;
}

static amigo_status rk4_advance(amigo_ode *o, double t_out, double *t_reached, double *y_out, int *roots)
{
    const size_t n = o->p.n, nr = o->g ? o->p.n_roots : 0;
    const double span = fabs(t_out - o->t), h = o->p.h_s;
    const double dir = t_out > o->t ? 1.0 : -1.0;
    /* steps needed; a last step within 1e-12 h of a full one is merged into it */
    double nd = ceil(span / h * (1.0 - 1e-12));
    if (nd > (double)o->p.max_steps) return AMIGO_ERR_CAPACITY;
    for (;;) {
        double rem = fabs(t_out - o->t);
        int last = rem <= h * (1.0 + 1e-12);
        double hs = dir * (last ? rem : h);
        if (o->f(o->t, o->y, o->k1, o->user) != 0) return AMIGO_ERR_INTEGRATOR;
        o->n_rhs++;
        if (rk4_step(o, o->t, o->y, hs, o->ynew) != 0) return AMIGO_ERR_INTEGRATOR;
        double tnew = last ? t_out : o->t + hs;
        if (nr > 0) {
            if (o->g(tnew, o->ynew, o->gnew, o->user) != 0) return AMIGO_ERR_INTEGRATOR;
            o->n_g++;
            double best = 0.0;
            int any = 0;
            for (size_t i = 0; i < nr; ++i) {
                if (!isfinite(o->gnew[i])) return AMIGO_ERR_INTEGRATOR;
                if (!crossed(o->gprev[i], o->gnew[i])) continue;
                double dt;
                if (rk4_locate(o, i, o->t, o->y, hs, o->gprev[i], o->gnew[i], &dt) != 0) return AMIGO_ERR_INTEGRATOR;
                if (!any || fabs(dt) < fabs(best)) best = dt;
                any = 1;
            }
            if (any) {
                double te = (best == hs) ? tnew : o->t + best;
                if (best != hs) {
                    if (rk4_step(o, o->t, o->y, best, o->ynew) != 0) return AMIGO_ERR_INTEGRATOR;
                    if (o->g(te, o->ynew, o->gnew, o->user) != 0) return AMIGO_ERR_INTEGRATOR;
                    o->n_g++;
                }
                for (size_t i = 0; i < nr; ++i)
                    o->rootdir[i] = crossed(o->gprev[i], o->gnew[i]) ? (o->gnew[i] > o->gprev[i] ? 1 : -1) : 0;
                o->n_steps++;
                o->h_last = best;
                o->t = te;
                memcpy(o->y, o->ynew, n * sizeof(double));
                memcpy(o->gprev, o->gnew, nr * sizeof(double));
                *t_reached = te;
                memcpy(y_out, o->y, n * sizeof(double));
                if (roots) memcpy(roots, o->rootdir, nr * sizeof(int));
                return AMIGO_INFO_EVENT;
            }
            memcpy(o->gprev, o->gnew, nr * sizeof(double));
        }
        o->n_steps++;
        o->h_last = hs;
        o->t = tnew;
        memcpy(o->y, o->ynew, n * sizeof(double));
        if (last) break;
    }
    *t_reached = o->t;
    memcpy(y_out, o->y, n * sizeof(double));
    if (roots)
        for (size_t i = 0; i < nr; ++i) roots[i] = 0;
    return AMIGO_OK;
}

/* ---------------- CVODE ---------------- */

static amigo_status cv_advance(amigo_ode *o, double t_out, double *t_reached, double *y_out, int *roots)
{
    const size_t n = o->p.n, nr = o->g ? o->p.n_roots : 0;
    if (CVodeSetStopTime(o->mem, t_out) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
    realtype tret = o->t;
    int flag = CVode(o->mem, t_out, o->yv, &tret, CV_NORMAL);
    if (flag == CV_ILL_INPUT && o->after_root) {
        /* CVODE (cvRcheck2) refuses to go on when an event function is exactly 0 both at the root it
         * returned and a roundoff-sized step later ("root found at and very near t"): this happens
         * when g has cancellation (|r| - R at |r| ~ 1e4 m). Restart from the root state: CVODE then
         * treats the zero at the initial time as inactive until g leaves 0. */
        memcpy(N_VGetArrayPointer(o->yv), o->y, n * sizeof(double));
        if (CVodeReInit(o->mem, o->t, o->yv) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        if (CVodeSetStopTime(o->mem, t_out) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        flag = CVode(o->mem, t_out, o->yv, &tret, CV_NORMAL);
    }
    o->after_root = 0;
    const double *yv = N_VGetArrayPointer(o->yv);
    amigo_status st;
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) {
        st = AMIGO_OK;
        tret = t_out; /* the stop time is hit exactly */
    } else if (flag == CV_ROOT_RETURN) {
        st = AMIGO_INFO_EVENT;
        if (CVodeGetRootInfo(o->mem, o->rootdir) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        o->after_root = 1;
    } else if (o->fatal) {
        return AMIGO_ERR_INTEGRATOR;
    } else if (flag == CV_TOO_MUCH_WORK) {
        o->t = tret;
        memcpy(o->y, yv, n * sizeof(double));
        return AMIGO_ERR_CAPACITY;
    } else {
        return AMIGO_ERR_INTEGRATOR;
    }
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(yv[i])) return AMIGO_ERR_INTEGRATOR;
    o->t = tret;
    memcpy(o->y, yv, n * sizeof(double));
    *t_reached = tret;
    memcpy(y_out, o->y, n * sizeof(double));
    if (o->proj) o->proj(tret, y_out, o->user);
    if (roots)
        for (size_t i = 0; i < nr; ++i) roots[i] = st == AMIGO_INFO_EVENT ? o->rootdir[i] : 0;
    return st;
}

amigo_status amigo_ode_advance(amigo_ode *o, double t_out, double *t_reached, double *y_out, int *roots)
{
    if (o == NULL || t_reached == NULL || y_out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_out)) return AMIGO_ERR_NONFINITE;
    if (!o->ready) return AMIGO_ERR_STATE;
    const size_t nr = o->g ? o->p.n_roots : 0;
    if (t_out == o->t) {
        *t_reached = o->t;
        memcpy(y_out, o->y, o->p.n * sizeof(double));
        if (o->proj) o->proj(o->t, y_out, o->user);
        if (roots)
            for (size_t i = 0; i < nr; ++i) roots[i] = 0;
        return AMIGO_OK;
    }
    int dir = t_out > o->t ? 1 : -1;
    if (o->dir != 0 && dir != o->dir) return AMIGO_ERR_STATE;
    o->dir = dir;
    return o->p.method == AMIGO_ODE_RK4 ? rk4_advance(o, t_out, t_reached, y_out, roots)
                                        : cv_advance(o, t_out, t_reached, y_out, roots);
}

amigo_status amigo_ode_get_stats(const amigo_ode *o, amigo_ode_stats *out)
{
    if (o == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!o->ready) return AMIGO_ERR_STATE;
    amigo_ode_stats s;
    memset(&s, 0, sizeof s);
    s.t_s = o->t;
    if (o->p.method == AMIGO_ODE_RK4) {
        s.n_steps = o->n_steps;
        s.n_rhs = o->n_rhs;
        s.n_root_evals = o->n_g;
        s.h_last_s = o->h_last;
    } else {
        long ns = 0, nf = 0, nfl = 0, ng = 0;
        realtype hl = 0.0;
        if (CVodeGetNumSteps(o->mem, &ns) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        if (CVodeGetNumRhsEvals(o->mem, &nf) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        if (o->p.method == AMIGO_ODE_CVODE_BDF && CVodeGetNumLinRhsEvals(o->mem, &nfl) != CV_SUCCESS)
            return AMIGO_ERR_INTEGRATOR;
        if (o->g && CVodeGetNumGEvals(o->mem, &ng) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        if (CVodeGetLastStep(o->mem, &hl) != CV_SUCCESS) return AMIGO_ERR_INTEGRATOR;
        s.n_steps = ns;
        s.n_rhs = nf + nfl;
        s.n_root_evals = ng;
        s.h_last_s = hl;
    }
    *out = s;
    return AMIGO_OK;
}

const char *amigo_ode_last_error(const amigo_ode *o) { return o ? o->last_error : ""; }
