/* Taylor cache of an exact gravity field about an anchor (field_cache.h: model, error bound, use). */
#include "amigo_dynamics/field_cache.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_field_cache_params amigo_field_cache_params_default(void)
{
    amigo_field_cache_params p;
    p.rel_accel_tol = 1e-6;
    p.d3u_factor = 20.0; /* >= the 99th percentile near the surface of Itokawa (field_cache.h) */
    p.radius_m = 0.0;
    p.radius_max_m = 1.0;
    p.fallback_factor = 4.0;
    return p;
}

amigo_status amigo_field_cache_params_validate(const amigo_field_cache_params *p)
{
    if (!p) return AMIGO_ERR_NULL;
    if (!isfinite(p->rel_accel_tol) || !isfinite(p->d3u_factor) || !isfinite(p->radius_m) || !isfinite(p->radius_max_m) ||
        !isfinite(p->fallback_factor))
        return AMIGO_ERR_NONFINITE;
    if (!(p->rel_accel_tol > 0.0 && p->rel_accel_tol <= 0.1)) return AMIGO_ERR_PARAM;
    if (!(p->d3u_factor >= 1.0 && p->d3u_factor <= 1e6)) return AMIGO_ERR_PARAM;
    if (!(p->radius_m >= 0.0)) return AMIGO_ERR_PARAM;
    if (!(p->radius_max_m > 0.0)) return AMIGO_ERR_PARAM;
    if (!(p->fallback_factor >= 1.0)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_field_cache_init(const amigo_field_cache_params *p, const amigo_field *exact, amigo_field_cache *c)
{
    if (!p || !exact || !c || !exact->eval) return AMIGO_ERR_NULL;
    amigo_status st = amigo_field_cache_params_validate(p);
    if (st < 0) return st;
    memset(c, 0, sizeof *c);
    c->p = *p;
    c->exact = *exact;
    return AMIGO_OK;
}

amigo_status amigo_field_cache_reset(amigo_field_cache *c)
{
    if (!c) return AMIGO_ERR_NULL;
    c->valid = 0;
    c->n_exact = 0;
    c->radius_now_m = 0.0;
    memset(c->r0_PO_A_m, 0, sizeof c->r0_PO_A_m);
    memset(&c->s0, 0, sizeof c->s0);
    return AMIGO_OK;
}

/* Frobenius norm of a packed symmetric tensor (xx xy xz yy yz zz) */
static double sym6_frob(const double h[6])
{
    return sqrt(h[0] * h[0] + h[3] * h[3] + h[5] * h[5] + 2.0 * (h[1] * h[1] + h[2] * h[2] + h[4] * h[4]));
}

/* Re-anchor radius of an anchor sample: fixed, or |g0|/|H0|_F sqrt(2 eps / k) capped at radius_max_m
 * (from E(d) = k/2 |H0|^2/|g0| d^2 <= eps |g0|, field_cache.h). */
static double radius_of(const amigo_field_cache_params *p, const amigo_field_sample *s)
{
    if (p->radius_m > 0.0) return p->radius_m;
    double hn = sym6_frob(s->H_A_ps2), gn = amigo_v3_norm(s->g_A_mps2);
    if (!(hn > 0.0)) return p->radius_max_m;
    double r = gn / hn * sqrt(2.0 * p->rel_accel_tol / p->d3u_factor);
    return r < p->radius_max_m ? r : p->radius_max_m;
}

amigo_status amigo_field_cache_anchor(amigo_field_cache *c, const double r_PO_A_m[3])
{
    if (!c || !r_PO_A_m || !c->exact.eval) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    amigo_field_sample s;
    amigo_status st = amigo_field_eval(&c->exact, r_PO_A_m, &s);
    if (st < 0) return st;
    c->s0 = s;
    amigo_v3_copy(c->r0_PO_A_m, r_PO_A_m);
    c->radius_now_m = radius_of(&c->p, &s);
    c->valid = 1;
    c->n_exact++;
    return AMIGO_OK;
}

amigo_status amigo_field_cache_update(amigo_field_cache *c, const double r_PO_A_m[3], int *reanchored)
{
    if (!c || !r_PO_A_m) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    if (c->valid) {
        double d[3];
        amigo_v3_sub(d, r_PO_A_m, c->r0_PO_A_m);
        if (amigo_v3_norm(d) <= c->radius_now_m) {
            if (reanchored) *reanchored = 0;
            return AMIGO_OK;
        }
    }
    amigo_status st = amigo_field_cache_anchor(c, r_PO_A_m);
    if (st < 0) return st;
    if (reanchored) *reanchored = 1;
    return AMIGO_OK;
}

/* U = U0 + g0.d + d.H0 d / 2, g = g0 + H0 d, H = H0, laplacian = lap0 (field_cache.h) */
static void taylor(const double d[3], const amigo_field_sample *s0, amigo_field_sample *out)
{
    double Hd[3];
    amigo_sym6_mul_v3(Hd, s0->H_A_ps2, d);
    amigo_field_sample o;
    amigo_v3_add(o.g_A_mps2, s0->g_A_mps2, Hd);
    o.U_m2ps2 = s0->U_m2ps2 + amigo_v3_dot(s0->g_A_mps2, d) + 0.5 * amigo_v3_dot(d, Hd);
    memcpy(o.H_A_ps2, s0->H_A_ps2, sizeof o.H_A_ps2);
    o.laplacian_ps2 = s0->laplacian_ps2;
    *out = o;
}

amigo_status amigo_field_cache_eval(const amigo_field_cache *c, const double r_PO_A_m[3], amigo_field_sample *out)
{
    if (!c || !r_PO_A_m || !out) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    if (!c->valid) return AMIGO_ERR_STATE;
    double d[3];
    amigo_v3_sub(d, r_PO_A_m, c->r0_PO_A_m);
    if (amigo_v3_norm(d) > c->p.fallback_factor * c->radius_now_m) return amigo_field_eval(&c->exact, r_PO_A_m, out);
    taylor(d, &c->s0, out);
    return AMIGO_OK;
}

amigo_status amigo_field_cache_taylor(const double r0_PO_A_m[3], const amigo_field_sample *s0, const double r_PO_A_m[3],
                                      amigo_field_sample *out)
{
    if (!r0_PO_A_m || !s0 || !r_PO_A_m || !out) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r0_PO_A_m) || !amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    double d[3];
    amigo_v3_sub(d, r_PO_A_m, r0_PO_A_m);
    taylor(d, s0, out);
    return AMIGO_OK;
}

static amigo_status cache_eval_cb(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out)
{
    return amigo_field_cache_eval((const amigo_field_cache *)ctx, r_PO_A_m, out);
}

amigo_field amigo_field_cache_field(const amigo_field_cache *c)
{
    amigo_field f;
    f.eval = cache_eval_cb;
    f.ctx = c;
    return f;
}

amigo_status amigo_field_cache_error_bound(const amigo_field_cache *c, double d_m, double *bound_mps2)
{
    if (!c || !bound_mps2) return AMIGO_ERR_NULL;
    if (!isfinite(d_m)) return AMIGO_ERR_NONFINITE;
    if (d_m < 0.0) return AMIGO_ERR_RANGE;
    if (!c->valid) return AMIGO_ERR_STATE;
    double gn = amigo_v3_norm(c->s0.g_A_mps2), hn = sym6_frob(c->s0.H_A_ps2);
    *bound_mps2 = gn > 0.0 ? 0.5 * c->p.d3u_factor * hn * hn / gn * d_m * d_m : INFINITY;
    return AMIGO_OK;
}
