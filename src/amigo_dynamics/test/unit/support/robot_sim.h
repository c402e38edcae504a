/* The robot (robot.h) behind integrator.h for the tests that integrate it (test_robot, test_planar):
 * parameters, world and inputs in one struct, the right-hand side and the quaternion projection as
 * integrator callbacks, and the robot on flat ground. Test-only helper. */
#ifndef AMIGO_DYNAMICS_TEST_ROBOT_SIM_H
#define AMIGO_DYNAMICS_TEST_ROBOT_SIM_H

#include <string.h>

#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"
#include "body_fixtures.h"

typedef struct robot_sim {
    amigo_robot_params p;
    amigo_robot_world w;
    amigo_robot_input u;
} robot_sim;

/* amigo_ode_rhs_fn: user = robot_sim */
static inline int robot_sim_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    robot_sim *s = user;
    return amigo_robot_deriv(&s->p, &s->w, &s->u, y, yd, NULL) < 0 ? -1 : 0;
}

/* amigo_ode_project_fn: user = robot_sim */
static inline void robot_sim_project(double t, double *y, void *user)
{
    (void)t;
    robot_sim *s = user;
    (void)amigo_robot_project(&s->p, &s->w, y);
}

/* amigo_field eval of a uniform field: ctx = g [m/s^2] (double[3], A components); g_A = g, U = g . r, no
 * gradient. */
static inline amigo_status robot_sim_const_field(const void *ctx, const double r[3], amigo_field_sample *out)
{
    const double *g = ctx;
    memset(out, 0, sizeof *out);
    amigo_v3_copy(out->g_A_mps2, g);
    out->U_m2ps2 = amigo_v3_dot(g, r);
    return AMIGO_OK;
}

/* The default robot (amigo_robot_params_default) on the flat patch of body_fixtures.h (its mesh into sh; free
 * with body_bvh_free((amigo_bvh *)s->w.terrain, sh)), no gravity, zero inputs. */
static inline void robot_sim_on_flat_patch(robot_sim *s, amigo_shape *sh)
{
    s->p = amigo_robot_params_default();
    memset(&s->w, 0, sizeof s->w);
    s->w.terrain = body_bvh_flat_patch(sh);
    s->u = amigo_robot_input_zero();
}

#endif
