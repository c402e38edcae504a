/**
 * @file vec.h
 * @brief Small inline 3-vector, 3x3 matrix and quaternion helpers shared by the AMIGO cores.
 *
 * Conventions (GUIDE.md section 3):
 * - 3x3 matrices are row-major `double m[9]`; symmetric tensors packed as `double s[6]` in the
 *   order xx, xy, xz, yy, yz, zz.
 * - Quaternions are scalar-last `q = [x y z w]` (the paper's q4 is the scalar; ROS uses the same
 *   order). `q_AB` maps B components into A: v_A = q_AB (x) v_B (x) q_AB^*.
 *   The paper's kinematics (eqs 3-5) are for q_NB with omega_BN_B; see amigo_q_deriv().
 * All functions are pure, allocation-free and do no argument checking (callers check isfinite()).
 */
#ifndef AMIGO_DYNAMICS_VEC_H
#define AMIGO_DYNAMICS_VEC_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

/** pi (strict C11 has no M_PI) */
#define AMIGO_PI 3.14159265358979323846264338327950288
/** Newtonian constant of gravitation [m^3 kg^-1 s^-2], CODATA 2018 (as in data/oracles). */
#define AMIGO_G_SI 6.67430e-11

/* ---------------- 3-vectors ---------------- */

static inline void amigo_v3_set(double out[3], double x, double y, double z) { out[0] = x; out[1] = y; out[2] = z; }
static inline void amigo_v3_copy(double out[3], const double a[3]) { out[0] = a[0]; out[1] = a[1]; out[2] = a[2]; }
static inline void amigo_v3_add(double out[3], const double a[3], const double b[3]) { out[0] = a[0] + b[0]; out[1] = a[1] + b[1]; out[2] = a[2] + b[2]; }
static inline void amigo_v3_sub(double out[3], const double a[3], const double b[3]) { out[0] = a[0] - b[0]; out[1] = a[1] - b[1]; out[2] = a[2] - b[2]; }
static inline void amigo_v3_scale(double out[3], double s, const double a[3]) { out[0] = s * a[0]; out[1] = s * a[1]; out[2] = s * a[2]; }
/** out = a + s b */
static inline void amigo_v3_axpy(double out[3], const double a[3], double s, const double b[3]) { out[0] = a[0] + s * b[0]; out[1] = a[1] + s * b[1]; out[2] = a[2] + s * b[2]; }
static inline double amigo_v3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double amigo_v3_norm(const double a[3]) { return sqrt(amigo_v3_dot(a, a)); }
/** out = a x b (out may alias neither a nor b) */
static inline void amigo_v3_cross(double out[3], const double a[3], const double b[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}
/** Normalise in place. @return the norm before normalisation (0 leaves a unchanged). */
static inline double amigo_v3_normalize(double a[3])
{
    double n = amigo_v3_norm(a);
    if (n > 0.0) { a[0] /= n; a[1] /= n; a[2] /= n; }
    return n;
}
static inline int amigo_v3_isfinite(const double a[3]) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }

/* ---------------- 3x3 matrices (row-major) ---------------- */

/** out = M a */
static inline void amigo_m33_mul_v3(double out[3], const double m[9], const double a[3])
{
    out[0] = m[0] * a[0] + m[1] * a[1] + m[2] * a[2];
    out[1] = m[3] * a[0] + m[4] * a[1] + m[5] * a[2];
    out[2] = m[6] * a[0] + m[7] * a[1] + m[8] * a[2];
}
/** out = M^T a */
static inline void amigo_m33t_mul_v3(double out[3], const double m[9], const double a[3])
{
    out[0] = m[0] * a[0] + m[3] * a[1] + m[6] * a[2];
    out[1] = m[1] * a[0] + m[4] * a[1] + m[7] * a[2];
    out[2] = m[2] * a[0] + m[5] * a[1] + m[8] * a[2];
}
/** out = A B (out may not alias) */
static inline void amigo_m33_mul(double out[9], const double a[9], const double b[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}
/** Unpack a symmetric tensor s = [xx xy xz yy yz zz] into a full row-major 3x3. */
static inline void amigo_sym6_to_m33(double out[9], const double s[6])
{
    out[0] = s[0]; out[1] = s[1]; out[2] = s[2];
    out[3] = s[1]; out[4] = s[3]; out[5] = s[4];
    out[6] = s[2]; out[7] = s[4]; out[8] = s[5];
}
/** out = S a for a packed symmetric S. */
static inline void amigo_sym6_mul_v3(double out[3], const double s[6], const double a[3])
{
    out[0] = s[0] * a[0] + s[1] * a[1] + s[2] * a[2];
    out[1] = s[1] * a[0] + s[3] * a[1] + s[4] * a[2];
    out[2] = s[2] * a[0] + s[4] * a[1] + s[5] * a[2];
}
/**
 * Invert a 3x3 matrix. @return the determinant; when |det| is 0 the output is not written.
 */
static inline double amigo_m33_inv(double out[9], const double m[9])
{
    double c00 = m[4] * m[8] - m[5] * m[7];
    double c01 = m[5] * m[6] - m[3] * m[8];
    double c02 = m[3] * m[7] - m[4] * m[6];
    double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    if (det == 0.0) return 0.0;
    double id = 1.0 / det;
    out[0] = c00 * id; out[1] = (m[2] * m[7] - m[1] * m[8]) * id; out[2] = (m[1] * m[5] - m[2] * m[4]) * id;
    out[3] = c01 * id; out[4] = (m[0] * m[8] - m[2] * m[6]) * id; out[5] = (m[2] * m[3] - m[0] * m[5]) * id;
    out[6] = c02 * id; out[7] = (m[1] * m[6] - m[0] * m[7]) * id; out[8] = (m[0] * m[4] - m[1] * m[3]) * id;
    return det;
}

/* ---------------- quaternions, scalar last [x y z w] ---------------- */

static inline void amigo_q_identity(double q[4]) { q[0] = 0.0; q[1] = 0.0; q[2] = 0.0; q[3] = 1.0; }
/** Normalise in place. @return the norm before normalisation. */
static inline double amigo_q_normalize(double q[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0) { q[0] /= n; q[1] /= n; q[2] /= n; q[3] /= n; }
    return n;
}
static inline void amigo_q_conj(double out[4], const double q[4]) { out[0] = -q[0]; out[1] = -q[1]; out[2] = -q[2]; out[3] = q[3]; }
/** Hamilton product out = a (x) b (out may not alias). q_AC = q_AB (x) q_BC. */
static inline void amigo_q_mul(double out[4], const double a[4], const double b[4])
{
    out[0] = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
    out[1] = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
    out[2] = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
    out[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}
/** Rotation matrix of q_AB (row-major): v_A = dcm_AB v_B. */
static inline void amigo_q_to_dcm(double dcm_AB[9], const double q[4])
{
    double x = q[0], y = q[1], z = q[2], w = q[3];
    dcm_AB[0] = 1 - 2 * (y * y + z * z); dcm_AB[1] = 2 * (x * y - z * w);     dcm_AB[2] = 2 * (x * z + y * w);
    dcm_AB[3] = 2 * (x * y + z * w);     dcm_AB[4] = 1 - 2 * (x * x + z * z); dcm_AB[5] = 2 * (y * z - x * w);
    dcm_AB[6] = 2 * (x * z - y * w);     dcm_AB[7] = 2 * (y * z + x * w);     dcm_AB[8] = 1 - 2 * (x * x + y * y);
}
/** Quaternion q_AB of a proper rotation matrix dcm_AB (Shepperd's method), scalar >= 0. */
static inline void amigo_dcm_to_q(double q[4], const double m[9])
{
    double tr = m[0] + m[4] + m[8];
    if (tr > m[0] && tr > m[4] && tr > m[8]) {
        double s = 2.0 * sqrt(1.0 + tr);
        q[3] = 0.25 * s; q[0] = (m[7] - m[5]) / s; q[1] = (m[2] - m[6]) / s; q[2] = (m[3] - m[1]) / s;
    } else if (m[0] > m[4] && m[0] > m[8]) {
        double s = 2.0 * sqrt(1.0 + m[0] - m[4] - m[8]);
        q[0] = 0.25 * s; q[3] = (m[7] - m[5]) / s; q[1] = (m[1] + m[3]) / s; q[2] = (m[2] + m[6]) / s;
    } else if (m[4] > m[8]) {
        double s = 2.0 * sqrt(1.0 + m[4] - m[0] - m[8]);
        q[1] = 0.25 * s; q[3] = (m[2] - m[6]) / s; q[0] = (m[1] + m[3]) / s; q[2] = (m[5] + m[7]) / s;
    } else {
        double s = 2.0 * sqrt(1.0 + m[8] - m[0] - m[4]);
        q[2] = 0.25 * s; q[3] = (m[3] - m[1]) / s; q[0] = (m[2] + m[6]) / s; q[1] = (m[5] + m[7]) / s;
    }
    if (q[3] < 0.0) { q[0] = -q[0]; q[1] = -q[1]; q[2] = -q[2]; q[3] = -q[3]; }
}
/** v_A = q_AB applied to v_B (out may not alias v). */
static inline void amigo_q_rotate(double v_A[3], const double q_AB[4], const double v_B[3])
{
    double d[9];
    amigo_q_to_dcm(d, q_AB);
    amigo_m33_mul_v3(v_A, d, v_B);
}
/** v_B = inverse rotation of q_AB applied to v_A. */
static inline void amigo_q_rotate_inv(double v_B[3], const double q_AB[4], const double v_A[3])
{
    double d[9];
    amigo_q_to_dcm(d, q_AB);
    amigo_m33t_mul_v3(v_B, d, v_A);
}
/**
 * Kinematics, paper eqs 3-5: for q = q_NB and omega = omega_BN_B,
 * dq_v/dt = 1/2 (skew(q_v) + q4 I) omega, dq4/dt = -1/2 q_v . omega.
 * (skew(q_v) omega = q_v x omega.)
 */
static inline void amigo_q_deriv(double dq[4], const double q[4], const double omega_B[3])
{
    dq[0] = 0.5 * (q[1] * omega_B[2] - q[2] * omega_B[1] + q[3] * omega_B[0]);
    dq[1] = 0.5 * (q[2] * omega_B[0] - q[0] * omega_B[2] + q[3] * omega_B[1]);
    dq[2] = 0.5 * (q[0] * omega_B[1] - q[1] * omega_B[0] + q[3] * omega_B[2]);
    dq[3] = -0.5 * (q[0] * omega_B[0] + q[1] * omega_B[1] + q[2] * omega_B[2]);
}

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_VEC_H */
