/* Planar up-righting model (paper eqs 32-46, derived afresh). See planar.h. */
#include "amigo_dynamics/planar.h"

#include <math.h>
#include <string.h>

amigo_planar_params amigo_planar_params_default(void)
{
    amigo_planar_params p;
    memset(&p, 0, sizeof p);
    p.mass_kg = 1.0654585351138;
    p.J_kgm2 = 0.03735992909627015;
    p.g_mps2 = 1e-4;
    p.K_npm[0] = 400.0; /* one cube edge: 2 corners of contact.h at 200 N/m */
    p.K_npm[1] = 50.0;
    p.C_nspm[0] = 17.0;
    p.C_nspm[1] = 8.5;
    p.mu_d = 0.6;
    p.v_eps_mps = 1e-4;
    p.geometry = AMIGO_PLANAR_GEOM_RIGID;
    p.r_c1_m = 0.10092; /* |(0.05, 0.0376 + 0.05)| */
    p.r_c2_m = 0.5;
    p.corner_B_m[0] = 0.05;
    p.corner_B_m[1] = -(0.0376290517099 + 0.05);
    p.sphere_B_m[0] = 0.0;
    p.sphere_B_m[1] = 0.51237094829;
    p.sphere_radius_m = 0.5;
    return p;
}

static int pos_fin(double v) { return isfinite(v) && v > 0.0; }
static int nonneg_fin(double v) { return isfinite(v) && v >= 0.0; }

amigo_status amigo_planar_params_validate(const amigo_planar_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!pos_fin(p->mass_kg) || !pos_fin(p->J_kgm2) || !nonneg_fin(p->g_mps2)) return AMIGO_ERR_PARAM;
    for (int i = 0; i < 2; ++i)
        if (!pos_fin(p->K_npm[i]) || !nonneg_fin(p->C_nspm[i])) return AMIGO_ERR_PARAM;
    if (!nonneg_fin(p->mu_d) || !nonneg_fin(p->v_eps_mps)) return AMIGO_ERR_PARAM;
    if (p->geometry == AMIGO_PLANAR_GEOM_PAPER) {
        if (!pos_fin(p->r_c1_m) || !pos_fin(p->r_c2_m)) return AMIGO_ERR_PARAM;
    } else if (p->geometry == AMIGO_PLANAR_GEOM_RIGID) {
        for (int k = 0; k < 2; ++k)
            if (!isfinite(p->corner_B_m[k]) || !isfinite(p->sphere_B_m[k])) return AMIGO_ERR_PARAM;
        if (!pos_fin(p->sphere_radius_m)) return AMIGO_ERR_PARAM;
    } else {
        return AMIGO_ERR_PARAM;
    }
    return AMIGO_OK;
}

/* positions of the two contacts and their theta-derivatives */
static void contact_kinematics(const amigo_planar_params *p, const double *s, double xc[2], double yc[2], double Jx[2],
                               double Jy[2])
{
    const double x = s[0], y = s[1], th = s[2], c = cos(th), sn = sin(th);
    if (p->geometry == AMIGO_PLANAR_GEOM_PAPER) {
        const double r1 = p->r_c1_m, r2 = p->r_c2_m;
        xc[0] = x - r1 * c; yc[0] = y - r1 * sn; /* eqs 40-41 */
        Jx[0] = r1 * sn;    Jy[0] = -r1 * c;
        xc[1] = x + r2 * c; yc[1] = y - r2 * sn; /* eqs 42-43 */
        Jx[1] = -r2 * sn;   Jy[1] = -r2 * c;
        return;
    }
    /* rigid body: body point (l, h) at rho = l (sin, -cos) + h (cos, sin); material-point Jacobian
     * d rho / d theta = (-rho_y, rho_x) */
    double rx = p->corner_B_m[0] * sn + p->corner_B_m[1] * c;
    double ry = -p->corner_B_m[0] * c + p->corner_B_m[1] * sn;
    xc[0] = x + rx; yc[0] = y + ry;
    Jx[0] = -ry;    Jy[0] = rx;
    double sx = p->sphere_B_m[0] * sn + p->sphere_B_m[1] * c;
    double sy = -p->sphere_B_m[0] * c + p->sphere_B_m[1] * sn;
    /* the sphere's lowest point, a material point at rho = sphere centre - (0, R) */
    double px = sx, py = sy - p->sphere_radius_m;
    xc[1] = x + px; yc[1] = y + py;
    Jx[1] = -py;    Jy[1] = px;
}

static int state_finite(const double *s)
{
    for (int i = 0; i < AMIGO_PLANAR_NS; ++i)
        if (!isfinite(s[i])) return 0;
    return 1;
}

amigo_status amigo_planar_deriv(const amigo_planar_params *p, const double s[AMIGO_PLANAR_NS], double u_nm,
                                double ds[AMIGO_PLANAR_NS], amigo_planar_output *out)
{
    if (p == NULL || s == NULL || ds == NULL) return AMIGO_ERR_NULL;
    if (!state_finite(s) || !isfinite(u_nm)) return AMIGO_ERR_NONFINITE;
    amigo_planar_output o;
    memset(&o, 0, sizeof o);
    double Jx[2], Jy[2];
    contact_kinematics(p, s, o.x_c_m, o.y_c_m, Jx, Jy);
    const double xd = s[3], yd = s[4], thd = s[5];
    double Fx = 0.0, Fy = -p->mass_kg * p->g_mps2, Lth = u_nm;
    o.power_nc_w = u_nm * thd;
    int any = 0;
    for (int i = 0; i < 2; ++i) {
        o.xdot_c_mps[i] = xd + Jx[i] * thd;
        o.ydot_c_mps[i] = yd + Jy[i] * thd;
        if (!(o.y_c_m[i] < 0.0)) continue;
        any = 1;
        o.active[i] = 1;
        double inward = o.ydot_c_mps[i] < 0.0 ? -o.ydot_c_mps[i] : 0.0;
        double Fn = -p->K_npm[i] * o.y_c_m[i] + p->C_nspm[i] * inward;
        double v = o.xdot_c_mps[i], sat;
        if (p->v_eps_mps > 0.0) sat = fmax(-1.0, fmin(1.0, v / p->v_eps_mps));
        else sat = (v > 0.0) - (v < 0.0);
        double Ff = -p->mu_d * Fn * sat;
        o.Fn_n[i] = Fn;
        o.Ff_n[i] = Ff;
        Fx += Ff;
        Fy += Fn;
        Lth += Fn * Jy[i] + Ff * Jx[i];
        o.power_nc_w += Ff * v - p->C_nspm[i] * inward * inward;
    }
    ds[0] = xd;
    ds[1] = yd;
    ds[2] = thd;
    ds[3] = Fx / p->mass_kg;
    ds[4] = Fy / p->mass_kg;
    ds[5] = Lth / p->J_kgm2;
    if (out != NULL) *out = o;
    return any ? AMIGO_INFO_CONTACT : AMIGO_OK;
}

amigo_status amigo_planar_energy(const amigo_planar_params *p, const double s[AMIGO_PLANAR_NS], double *E_J)
{
    if (p == NULL || s == NULL || E_J == NULL) return AMIGO_ERR_NULL;
    if (!state_finite(s)) return AMIGO_ERR_NONFINITE;
    double xc[2], yc[2], Jx[2], Jy[2];
    contact_kinematics(p, s, xc, yc, Jx, Jy);
    double E = 0.5 * p->mass_kg * (s[3] * s[3] + s[4] * s[4]) + 0.5 * p->J_kgm2 * s[5] * s[5] +
               p->mass_kg * p->g_mps2 * s[1];
    for (int i = 0; i < 2; ++i)
        if (yc[i] < 0.0) E += 0.5 * p->K_npm[i] * yc[i] * yc[i];
    *E_J = E;
    return AMIGO_OK;
}
