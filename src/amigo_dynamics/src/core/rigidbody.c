/* Gyrostat attitude dynamics (paper eqs 3-6 with the reaction wheel's momentum); see rigidbody.h. */
#include "amigo_dynamics/rigidbody.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_gyrostat_params amigo_gyrostat_params_default(void)
{
    amigo_gyrostat_params p;
    memset(&p, 0, sizeof p);
    p.J_wheel_kgm2 = 2.25e-5; /* paper, "Reaction Wheels" */
    p.wheel_axis_B[2] = 1.0;
    return p;
}

amigo_status amigo_gyrostat_params_validate(const amigo_gyrostat_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    for (int i = 0; i < 9; ++i)
        if (!isfinite(p->J_B_kgm2[i])) return AMIGO_ERR_PARAM;
    if (!isfinite(p->J_wheel_kgm2) || p->J_wheel_kgm2 <= 0.0 || !amigo_v3_isfinite(p->wheel_axis_B)) return AMIGO_ERR_PARAM;
    const double *J = p->J_B_kgm2;
    double scale = fabs(J[0]) + fabs(J[4]) + fabs(J[8]);
    if (fabs(J[1] - J[3]) > 1e-12 * scale || fabs(J[2] - J[6]) > 1e-12 * scale || fabs(J[5] - J[7]) > 1e-12 * scale)
        return AMIGO_ERR_PARAM;
    /* Sylvester: leading principal minors > 0 */
    double m1 = J[0], m2 = J[0] * J[4] - J[1] * J[3];
    double Ji[9];
    double m3 = amigo_m33_inv(Ji, J);
    if (!(m1 > 0.0 && m2 > 0.0 && m3 > 0.0)) return AMIGO_ERR_PARAM;
    if (fabs(amigo_v3_norm(p->wheel_axis_B) - 1.0) > 1e-9) return AMIGO_ERR_PARAM;
    /* the body without the wheel's axial spin must still be positive definite: J - J_w a a^T */
    double a[3];
    amigo_v3_copy(a, p->wheel_axis_B);
    double Jr[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Jr[3 * i + j] = J[3 * i + j] - p->J_wheel_kgm2 * a[i] * a[j];
    if (!(amigo_m33_inv(Ji, Jr) > 0.0 && Jr[0] > 0.0 && Jr[0] * Jr[4] - Jr[1] * Jr[3] > 0.0)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_gyrostat_momentum(const amigo_gyrostat_params *p, const double omega_BN_B[3],
                                     double wheel_speed_radps, double h_B_nms[3])
{
    if (p == NULL || omega_BN_B == NULL || h_B_nms == NULL) return AMIGO_ERR_NULL;
    double Jw[3];
    amigo_m33_mul_v3(Jw, p->J_B_kgm2, omega_BN_B);
    amigo_v3_axpy(h_B_nms, Jw, p->J_wheel_kgm2 * wheel_speed_radps, p->wheel_axis_B);
    return AMIGO_OK;
}

double amigo_gyrostat_energy(const amigo_gyrostat_params *p, const double omega_BN_B[3], double wheel_speed_radps)
{
    double Jw[3];
    amigo_m33_mul_v3(Jw, p->J_B_kgm2, omega_BN_B);
    double aw = amigo_v3_dot(p->wheel_axis_B, omega_BN_B);
    return 0.5 * amigo_v3_dot(omega_BN_B, Jw) +
           0.5 * p->J_wheel_kgm2 * ((aw + wheel_speed_radps) * (aw + wheel_speed_radps) - aw * aw);
}

amigo_status amigo_gyrostat_deriv(const amigo_gyrostat_params *p, const double q_NB[4], const double omega_BN_B[3],
                                  double wheel_speed_radps, double tau_motor_nm, const double L_B_nm[3],
                                  double dq[4], double domega[3], double *dwheel)
{
    if (p == NULL || q_NB == NULL || omega_BN_B == NULL || L_B_nm == NULL || dq == NULL || domega == NULL ||
        dwheel == NULL)
        return AMIGO_ERR_NULL;
    if (!isfinite(q_NB[0]) || !isfinite(q_NB[1]) || !isfinite(q_NB[2]) || !isfinite(q_NB[3]) ||
        !amigo_v3_isfinite(omega_BN_B) || !isfinite(wheel_speed_radps) || !isfinite(tau_motor_nm) ||
        !amigo_v3_isfinite(L_B_nm))
        return AMIGO_ERR_NONFINITE;
    const double *a = p->wheel_axis_B;
    double h[3], wxh[3], rhs[3], Jr[9], Jri[9];
    amigo_gyrostat_momentum(p, omega_BN_B, wheel_speed_radps, h);
    amigo_v3_cross(wxh, omega_BN_B, h);
    for (int i = 0; i < 3; ++i) rhs[i] = -wxh[i] - tau_motor_nm * a[i] + L_B_nm[i];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Jr[3 * i + j] = p->J_B_kgm2[3 * i + j] - p->J_wheel_kgm2 * a[i] * a[j];
    if (amigo_m33_inv(Jri, Jr) <= 0.0) return AMIGO_ERR_PARAM;
    double dw[3];
    amigo_m33_mul_v3(dw, Jri, rhs);
    amigo_q_deriv(dq, q_NB, omega_BN_B);
    amigo_v3_copy(domega, dw);
    *dwheel = tau_motor_nm / p->J_wheel_kgm2 - amigo_v3_dot(a, dw);
    return AMIGO_OK;
}
