/* The robot (robot.h) behind integrator.h for the tests that integrate it (test_robot, test_planar):
 * parameters, world and inputs in one struct, the right-hand side and the quaternion projection as
 * integrator callbacks. Test-only helper. */
#ifndef AMIGO_DYNAMICS_TEST_ROBOT_SIM_H
#define AMIGO_DYNAMICS_TEST_ROBOT_SIM_H

#include "amigo_dynamics/robot.h"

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

#endif
