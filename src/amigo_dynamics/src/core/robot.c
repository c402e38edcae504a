/* Full robot dynamics in the rotating asteroid frame: translation (eq 1), gyrostat attitude (eqs 3-6
 * extended), thrusters, gravity gradient, contact. See robot.h. */
#include "amigo_dynamics/robot.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/rigidbody.h"
#include "amigo_dynamics/vec.h"

amigo_robot_params amigo_robot_params_default(void)
{
    amigo_robot_params p;
    memset(&p, 0, sizeof p);
    /* urdf/amigo.urdf (gen_urdf.py): links cube 0.93 kg (I = 0.00155), sphere 0.0554585 kg (thin Mylar
     * shell, I = 0.00924309), chip 0.02 kg, wheel 0.05 kg, cameras 2 x 0.005 kg; CoM 0.037629 m above
     * the cube centre. Inertia about the CoM by the parallel-axis theorem (checked against the URDF). */
    p.mass_kg = 1.0654585351138;
    p.J_B_kgm2[0] = 0.03738492909627015;
    p.J_B_kgm2[4] = 0.03735992909627015;
    p.J_B_kgm2[8] = 0.010862589185639966;
    p.J_wheel_kgm2 = 2.25e-5;          /* paper, "Reaction Wheels" */
    p.wheel_axis_B[2] = 1.0;
    p.wheel_torque_max_nm = 1e-3;      /* ASSUMED (paper: none) */
    p.wheel_speed_max_radps = 5000.0 * 2.0 * AMIGO_PI / 60.0; /* paper: 5000 rpm */
    const double zc = -0.0376290517099, zn = -0.0886290517099;
    const double nz[8][2] = {{0, 0.015}, {0, 0.035}, {0, -0.015}, {0, -0.035},
                             {-0.015, 0}, {-0.035, 0}, {0.015, 0}, {0.035, 0}};
    for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) {
        amigo_v3_set(p.r_nozzle_B_m[i], nz[i][0], nz[i][1], zn);
        amigo_v3_set(p.thrust_axis_B[i], 0.0, 0.0, 1.0);
    }
    p.thrust_max_n = 30e-6; /* paper text: 30 uN per nozzle (NOTES.md) */
    p.isp_s = 60.0;         /* ASSUMED: sublimate cold gas 50-70 s (NOTES.md) */
    p.contact_shape.n_corners = 8;
    for (int k = 0; k < 8; ++k)
        amigo_v3_set(p.contact_shape.r_corner_B_m[k], (k & 1) ? 0.05 : -0.05, (k & 2) ? 0.05 : -0.05,
                     zc + ((k & 4) ? 0.05 : -0.05));
    amigo_v3_set(p.contact_shape.r_sphere_B_m, 0.0, 0.0, 0.51237094829);
    p.contact_shape.sphere_radius_m = 0.5;
    p.contact = amigo_contact_params_default();
    p.gravity_gradient = 1;
    return p;
}

static int unit_axis(const double a[3]) { return amigo_v3_isfinite(a) && fabs(amigo_v3_norm(a) - 1.0) <= 1e-9; }

amigo_status amigo_robot_params_validate(const amigo_robot_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(isfinite(p->mass_kg) && p->mass_kg > 0.0)) return AMIGO_ERR_PARAM;
    amigo_gyrostat_params g;
    memcpy(g.J_B_kgm2, p->J_B_kgm2, sizeof g.J_B_kgm2);
    g.J_wheel_kgm2 = p->J_wheel_kgm2;
    amigo_v3_copy(g.wheel_axis_B, p->wheel_axis_B);
    if (amigo_gyrostat_params_validate(&g) != AMIGO_OK) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->wheel_torque_max_nm) && p->wheel_torque_max_nm > 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->wheel_speed_max_radps) && p->wheel_speed_max_radps > 0.0)) return AMIGO_ERR_PARAM;
    for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i)
        if (!amigo_v3_isfinite(p->r_nozzle_B_m[i]) || !unit_axis(p->thrust_axis_B[i])) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->thrust_max_n) && p->thrust_max_n > 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->isp_s) && p->isp_s > 0.0)) return AMIGO_ERR_PARAM;
    if (amigo_contact_shape_validate(&p->contact_shape) != AMIGO_OK) return AMIGO_ERR_PARAM;
    if (amigo_contact_params_validate(&p->contact) != AMIGO_OK) return AMIGO_ERR_PARAM;
    if (p->gravity_gradient != 0 && p->gravity_gradient != 1) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_robot_input amigo_robot_input_zero(void)
{
    amigo_robot_input u;
    memset(&u, 0, sizeof u);
    return u;
}

amigo_status amigo_robot_state_pack(const amigo_robot_state *s, double *y)
{
    if (s == NULL || y == NULL) return AMIGO_ERR_NULL;
    memcpy(y + AMIGO_ROBOT_Y_R, s->r_BO_A_m, 3 * sizeof(double));
    memcpy(y + AMIGO_ROBOT_Y_V, s->v_BO_A_mps, 3 * sizeof(double));
    memcpy(y + AMIGO_ROBOT_Y_Q, s->q_AB, 4 * sizeof(double));
    memcpy(y + AMIGO_ROBOT_Y_W, s->omega_BN_B_radps, 3 * sizeof(double));
    y[AMIGO_ROBOT_Y_WHEEL] = s->wheel_speed_radps;
    y[AMIGO_ROBOT_Y_PROP] = s->m_prop_used_kg;
    memcpy(y + AMIGO_ROBOT_Y_S, s->s_contact_A_m, 3 * AMIGO_CONTACT_MAX_POINTS * sizeof(double));
    return AMIGO_OK;
}

amigo_status amigo_robot_state_unpack(const double *y, amigo_robot_state *s)
{
    if (s == NULL || y == NULL) return AMIGO_ERR_NULL;
    memcpy(s->r_BO_A_m, y + AMIGO_ROBOT_Y_R, 3 * sizeof(double));
    memcpy(s->v_BO_A_mps, y + AMIGO_ROBOT_Y_V, 3 * sizeof(double));
    memcpy(s->q_AB, y + AMIGO_ROBOT_Y_Q, 4 * sizeof(double));
    memcpy(s->omega_BN_B_radps, y + AMIGO_ROBOT_Y_W, 3 * sizeof(double));
    s->wheel_speed_radps = y[AMIGO_ROBOT_Y_WHEEL];
    s->m_prop_used_kg = y[AMIGO_ROBOT_Y_PROP];
    memcpy(s->s_contact_A_m, y + AMIGO_ROBOT_Y_S, 3 * AMIGO_CONTACT_MAX_POINTS * sizeof(double));
    return AMIGO_OK;
}

static int all_finite(const double *a, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(a[i])) return 0;
    return 1;
}

/* contact pose from the packed state */
static void make_pose(const amigo_robot_world *w, const double *y, const double dcm_AB[9], amigo_contact_pose *pose,
                      double omega_BA_B[3])
{
    double wB[3];
    amigo_m33t_mul_v3(wB, dcm_AB, w->omega_AN_A_radps);
    amigo_v3_sub(omega_BA_B, y + AMIGO_ROBOT_Y_W, wB);
    amigo_v3_copy(pose->r_BO_A_m, y + AMIGO_ROBOT_Y_R);
    memcpy(pose->q_AB, y + AMIGO_ROBOT_Y_Q, 4 * sizeof(double));
    amigo_v3_copy(pose->v_BO_A_mps, y + AMIGO_ROBOT_Y_V);
    amigo_v3_copy(pose->omega_BA_B_radps, omega_BA_B);
}

amigo_status amigo_robot_deriv(const amigo_robot_params *p, const amigo_robot_world *w, const amigo_robot_input *u,
                               const double *y, double *ydot, amigo_robot_output *diag)
{
    if (p == NULL || w == NULL || u == NULL || y == NULL || ydot == NULL) return AMIGO_ERR_NULL;
    if (!all_finite(y, AMIGO_ROBOT_NY) || !all_finite(u->thrust_n, AMIGO_ROBOT_N_NOZZLES) ||
        !isfinite(u->wheel_torque_nm) || !amigo_v3_isfinite(u->F_extra_A_n) || !amigo_v3_isfinite(u->L_extra_B_nm) ||
        !amigo_v3_isfinite(w->omega_AN_A_radps) || !amigo_v3_isfinite(w->r_CO_A_m))
        return AMIGO_ERR_NONFINITE;
    for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i)
        if (u->thrust_n[i] < 0.0 || u->thrust_n[i] > p->thrust_max_n * (1.0 + 1e-12)) return AMIGO_ERR_RANGE;
    if (fabs(u->wheel_torque_nm) > p->wheel_torque_max_nm * (1.0 + 1e-12)) return AMIGO_ERR_RANGE;
    const double *q = y + AMIGO_ROBOT_Y_Q;
    double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (fabs(qn - 1.0) > 1e-3) return AMIGO_ERR_RANGE;

    amigo_robot_output o;
    memset(&o, 0, sizeof o);
    amigo_status result = AMIGO_OK;
    double qu[4] = {q[0] / qn, q[1] / qn, q[2] / qn, q[3] / qn};
    double dcm[9];
    amigo_q_to_dcm(dcm, qu);
    const double *r = y + AMIGO_ROBOT_Y_R, *v = y + AMIGO_ROBOT_Y_V, *wbn = y + AMIGO_ROBOT_Y_W;
    const double m = p->mass_kg;

    /* gravity and its gradient torque */
    if (w->gravity.eval != NULL) {
        amigo_status st = amigo_field_eval(&w->gravity, r, &o.gravity);
        if (st < 0) return st;
        amigo_v3_scale(o.F_gravity_A_n, m, o.gravity.g_A_mps2);
        if (p->gravity_gradient) {
            double H_A[9], HB[9], tmp[9], HJ[9], dcmT[9];
            amigo_sym6_to_m33(H_A, o.gravity.H_A_ps2);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) dcmT[3 * i + j] = dcm[3 * j + i];
            amigo_m33_mul(tmp, H_A, dcm);   /* H_A R_AB */
            amigo_m33_mul(HB, dcmT, tmp);   /* R_BA H_A R_AB */
            amigo_m33_mul(HJ, HB, p->J_B_kgm2);
            /* (L_gg)_i = -eps_ijk (H J)_kj */
            o.L_gg_B_nm[0] = HJ[1 * 3 + 2] - HJ[2 * 3 + 1];
            o.L_gg_B_nm[1] = HJ[2 * 3 + 0] - HJ[0 * 3 + 2];
            o.L_gg_B_nm[2] = HJ[0 * 3 + 1] - HJ[1 * 3 + 0];
        }
    }
    /* thrusters */
    double Fth_B[3] = {0.0, 0.0, 0.0}, thrust_sum = 0.0;
    for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) {
        double f[3], mo[3];
        amigo_v3_scale(f, u->thrust_n[i], p->thrust_axis_B[i]);
        amigo_v3_add(Fth_B, Fth_B, f);
        amigo_v3_cross(mo, p->r_nozzle_B_m[i], f);
        amigo_v3_add(o.L_thrust_B_nm, o.L_thrust_B_nm, mo);
        thrust_sum += u->thrust_n[i];
    }
    amigo_m33_mul_v3(o.F_thrust_A_n, dcm, Fth_B);
    /* contact */
    double omega_BA_B[3];
    amigo_contact_pose pose;
    make_pose(w, y, dcm, &pose, omega_BA_B);
    memcpy(pose.q_AB, qu, sizeof qu);
    const double(*s)[3] = (const double(*)[3])(y + AMIGO_ROBOT_Y_S);
    double ds[AMIGO_CONTACT_MAX_POINTS][3];
    if (w->terrain != NULL) {
        amigo_status st = amigo_contact_eval(&p->contact, &p->contact_shape, w->terrain, &pose, s, &o.contact);
        if (st < 0) return st;
        if (st == AMIGO_INFO_CONTACT) result = AMIGO_INFO_CONTACT;
        memcpy(ds, o.contact.ds_A_mps, sizeof ds);
    } else {
        for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i) amigo_v3_scale(ds[i], -1.0 / p->contact.tau_release_s, s[i]);
    }
    /* totals */
    for (int k = 0; k < 3; ++k) {
        o.F_total_A_n[k] = o.F_gravity_A_n[k] + o.F_thrust_A_n[k] + o.contact.F_A_n[k] + u->F_extra_A_n[k];
        o.L_total_B_nm[k] = o.L_thrust_B_nm[k] + o.L_gg_B_nm[k] + o.contact.L_B_nm[k] + u->L_extra_B_nm[k];
    }
    /* translation, eq 1 */
    const double *om = w->omega_AN_A_radps;
    double rc[3], wxr[3], wxwxr[3], wxv[3];
    amigo_v3_sub(rc, r, w->r_CO_A_m);
    amigo_v3_cross(wxr, om, rc);
    amigo_v3_cross(wxwxr, om, wxr);
    amigo_v3_cross(wxv, om, v);
    for (int k = 0; k < 3; ++k) o.a_BO_A_mps2[k] = o.F_total_A_n[k] / m - 2.0 * wxv[k] - wxwxr[k];
    /* wheel speed limit: the motor cannot drive the wheel beyond it */
    double tau = u->wheel_torque_nm, Om = y[AMIGO_ROBOT_Y_WHEEL];
    if ((Om >= p->wheel_speed_max_radps && tau > 0.0) || (Om <= -p->wheel_speed_max_radps && tau < 0.0)) {
        tau = 0.0;
        if (result == AMIGO_OK) result = AMIGO_INFO_SATURATED;
    }
    o.wheel_torque_applied_nm = tau;
    /* attitude: gyrostat with inertial rates, kinematics with rates relative to A */
    amigo_gyrostat_params g;
    memcpy(g.J_B_kgm2, p->J_B_kgm2, sizeof g.J_B_kgm2);
    g.J_wheel_kgm2 = p->J_wheel_kgm2;
    amigo_v3_copy(g.wheel_axis_B, p->wheel_axis_B);
    double dq_unused[4], domega[3], dwheel;
    amigo_status st = amigo_gyrostat_deriv(&g, qu, wbn, Om, tau, o.L_total_B_nm, dq_unused, domega, &dwheel);
    if (st != AMIGO_OK) return st;

    amigo_v3_copy(ydot + AMIGO_ROBOT_Y_R, v);
    amigo_v3_copy(ydot + AMIGO_ROBOT_Y_V, o.a_BO_A_mps2);
    amigo_q_deriv(ydot + AMIGO_ROBOT_Y_Q, q, omega_BA_B);
    amigo_v3_copy(ydot + AMIGO_ROBOT_Y_W, domega);
    ydot[AMIGO_ROBOT_Y_WHEEL] = dwheel;
    ydot[AMIGO_ROBOT_Y_PROP] = thrust_sum / (p->isp_s * AMIGO_ROBOT_G0);
    memcpy(ydot + AMIGO_ROBOT_Y_S, ds, sizeof ds);
    if (diag != NULL) *diag = o;
    return result;
}

amigo_status amigo_robot_project(const amigo_robot_params *p, const amigo_robot_world *w, double *y)
{
    if (p == NULL || w == NULL || y == NULL) return AMIGO_ERR_NULL;
    if (!all_finite(y, AMIGO_ROBOT_NY)) return AMIGO_ERR_NONFINITE;
    double *q = y + AMIGO_ROBOT_Y_Q;
    if (amigo_q_normalize(q) == 0.0) return AMIGO_ERR_NONFINITE;
    double(*s)[3] = (double(*)[3])(y + AMIGO_ROBOT_Y_S);
    if (w->terrain == NULL) {
        memset(s, 0, 3 * AMIGO_CONTACT_MAX_POINTS * sizeof(double));
        return AMIGO_OK;
    }
    double dcm[9], omega_BA_B[3];
    amigo_q_to_dcm(dcm, q);
    amigo_contact_pose pose;
    make_pose(w, y, dcm, &pose, omega_BA_B);
    amigo_contact_output co;
    amigo_status st = amigo_contact_eval(&p->contact, &p->contact_shape, w->terrain, &pose, (const double(*)[3])s, &co);
    if (st < 0) return st;
    return amigo_contact_project(&p->contact, &co, s);
}

amigo_status amigo_robot_q_NA(const amigo_robot_world *w, double t_s, double q_NA[4])
{
    if (w == NULL || q_NA == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s) || !amigo_v3_isfinite(w->omega_AN_A_radps)) return AMIGO_ERR_NONFINITE;
    double ax[3];
    amigo_v3_copy(ax, w->omega_AN_A_radps);
    double rate = amigo_v3_normalize(ax);
    double half = 0.5 * rate * t_s;
    double sh = sin(half);
    q_NA[0] = ax[0] * sh;
    q_NA[1] = ax[1] * sh;
    q_NA[2] = ax[2] * sh;
    q_NA[3] = cos(half);
    return AMIGO_OK;
}

amigo_status amigo_robot_momentum_N(const amigo_robot_params *p, const amigo_robot_world *w, double t_s, const double *y,
                                    double h_N_nms[3])
{
    if (p == NULL || w == NULL || y == NULL || h_N_nms == NULL) return AMIGO_ERR_NULL;
    if (!all_finite(y, AMIGO_ROBOT_NY)) return AMIGO_ERR_NONFINITE;
    double q_NA[4], q_NB[4], h_B[3];
    amigo_status st = amigo_robot_q_NA(w, t_s, q_NA);
    if (st != AMIGO_OK) return st;
    double qab[4];
    memcpy(qab, y + AMIGO_ROBOT_Y_Q, sizeof qab);
    amigo_q_normalize(qab);
    amigo_q_mul(q_NB, q_NA, qab);
    amigo_m33_mul_v3(h_B, p->J_B_kgm2, y + AMIGO_ROBOT_Y_W);
    amigo_v3_axpy(h_B, h_B, p->J_wheel_kgm2 * y[AMIGO_ROBOT_Y_WHEEL], p->wheel_axis_B);
    amigo_q_rotate(h_N_nms, q_NB, h_B);
    return AMIGO_OK;
}

amigo_status amigo_robot_jacobi(const amigo_robot_params *p, const amigo_robot_world *w, const double *y, double *E_J)
{
    if (p == NULL || w == NULL || y == NULL || E_J == NULL) return AMIGO_ERR_NULL;
    if (!all_finite(y, AMIGO_ROBOT_NY) || !amigo_v3_isfinite(w->omega_AN_A_radps) || !amigo_v3_isfinite(w->r_CO_A_m))
        return AMIGO_ERR_NONFINITE;
    double U = 0.0;
    if (w->gravity.eval != NULL) {
        amigo_field_sample fs;
        amigo_status st = amigo_field_eval(&w->gravity, y + AMIGO_ROBOT_Y_R, &fs);
        if (st < 0) return st;
        U = fs.U_m2ps2;
    }
    double rc[3], wxr[3];
    amigo_v3_sub(rc, y + AMIGO_ROBOT_Y_R, w->r_CO_A_m);
    amigo_v3_cross(wxr, w->omega_AN_A_radps, rc);
    const double *v = y + AMIGO_ROBOT_Y_V;
    *E_J = p->mass_kg * (0.5 * amigo_v3_dot(v, v) - 0.5 * amigo_v3_dot(wxr, wxr) - U);
    return AMIGO_OK;
}
