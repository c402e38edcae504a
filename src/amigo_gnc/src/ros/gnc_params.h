// Parameter loading of the amigo_gnc shims: every field of the core's params struct from the private
// namespace, required (no silent defaults), then the core's _params_validate (GUIDE.md 4). The YAML files
// are config/asmc.yaml and config/actuators.yaml (keys = struct field names).
#ifndef AMIGO_GNC_ROS_GNC_PARAMS_H
#define AMIGO_GNC_ROS_GNC_PARAMS_H

#include <string>

#include "shim_util.h"

extern "C" {
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/asmc.h"
}

namespace amigo_ros {

/** Actuator parameters from @p nh (e.g. "~" or "~actuators"), validated. */
inline amigo_actuators_params load_actuators_params(const ros::NodeHandle &nh) {
    amigo_actuators_params p = amigo_actuators_params_default();
    p.thrust_n = param_positive(nh, "thrust_n");
    p.r_inner_m = param_positive(nh, "r_inner_m");
    p.r_outer_m = param_positive(nh, "r_outer_m");
    p.chip_z_B_m = param_double(nh, "chip_z_B_m");
    p.isp_s = param_positive(nh, "isp_s");
    p.g0_mps2 = param_positive(nh, "g0_mps2");
    p.propellant_kg = param_double(nh, "propellant_kg");
    p.valve_period_s = param_positive(nh, "valve_period_s");
    p.min_on_time_s = param_double(nh, "min_on_time_s");
    p.watchdog_timeout_s = param_positive(nh, "watchdog_timeout_s");
    p.wheel_J_kgm2 = param_positive(nh, "wheel_J_kgm2");
    p.wheel_max_speed_radps = param_positive(nh, "wheel_max_speed_radps");
    p.wheel_max_torque_nm = param_positive(nh, "wheel_max_torque_nm");
    p.cmd_tolerance_rel = param_double(nh, "cmd_tolerance_rel");
    require_ok(nh, amigo_actuators_params_validate(&p), "amigo_actuators_params_validate");
    return p;
}

/** ASMC parameters from @p nh; the x/y torque levels come from the actuator parameters in
 *  @p act_nh through amigo_actuators_torque_levels (not copied into asmc.yaml). Validated. */
inline amigo_asmc_params load_asmc_params(const ros::NodeHandle &nh, const ros::NodeHandle &act_nh) {
    amigo_asmc_params p = amigo_asmc_params_default();
    p.k1 = param_positive(nh, "k1");
    param_vec(nh, "tau", 3, p.tau);
    param_vec(nh, "sigma", 3, p.sigma);
    p.beta = param_double(nh, "beta");
    p.p = param_double(nh, "p");
    p.k2_0 = param_double(nh, "k2_0");
    p.k3_0 = param_double(nh, "k3_0");
    p.k2_max = param_double(nh, "k2_max");
    p.k3_max = param_double(nh, "k3_max");
    p.adapt_deadzone = param_double(nh, "adapt_deadzone");
    p.omega_slew_max = param_double(nh, "omega_slew_max");
    p.u_max_z = param_positive(nh, "u_max_z");
    p.dt_s = param_positive(nh, "dt_s");
    const amigo_actuators_params a = load_actuators_params(act_nh);
    require_ok(nh, amigo_actuators_torque_levels(&a, p.u_levels_xy), "amigo_actuators_torque_levels");
    require_ok(nh, amigo_asmc_params_validate(&p), "amigo_asmc_params_validate");
    return p;
}

}  // namespace amigo_ros
#endif
