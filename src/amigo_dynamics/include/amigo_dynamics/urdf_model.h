/**
 * @file urdf_model.h
 * @brief Robot mass properties and frames from the URDF (urdf/amigo.urdf) through urdfdom.
 *
 * Implemented in C++17 (src/urdf/urdf_model.cpp) and built as its own library `amigo_urdf`
 * (cmake/urdf.cmake) so that the C core `amigo_dynamics_core` keeps no urdfdom dependency. Link
 * against `amigo_urdf` to use it; the interface is plain C.
 *
 * What it computes (issue 2 item 5: "the dynamics core takes mass, centre of mass and inertia from this
 * URDF through urdfdom"):
 *  - total mass: sum of every link's <inertial> mass;
 *  - centre of mass in <prefix>base_link: mass-weighted mean of each link's inertial origin carried to
 *    base_link through the chain of joint origins (all joints at their zero position);
 *  - inertia about that CoM in base_link axes: each link's inertia tensor rotated into base_link axes
 *    (R I R^T, R = rotation of the inertial frame into base_link) and shifted with the parallel-axis
 *    theorem  J += I_i + m_i (|d|^2 E - d d^T), d = r_i - r_CoM;
 *  - the frames the dynamics, the contact model and the actuator model need, found by link name
 *    (<prefix> + name): nozzle_0..7 (position and thrust axis = the frame's +z), sphere_link (<sphere>
 *    collision: centre and radius), cube_link (<box> collision: centre, size, 8 corners), wheel_link with
 *    wheel_joint (axis and the rotor's axial inertia a^T I a), camera_{left,right}_optical_frame.
 *
 * Frames: B = <prefix>base_link, the robot body frame, origin at its centre of mass by construction
 * (urdf/gen_urdf.py); r_CM_B_m reports the computed CoM so a caller can check or shift by it.
 */
#ifndef AMIGO_DYNAMICS_URDF_MODEL_H
#define AMIGO_DYNAMICS_URDF_MODEL_H

#include <stddef.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of thruster nozzles on the chip (order: src/amigo_msgs/msg/NozzleState.msg). */
#define AMIGO_URDF_N_NOZZLES 8
/** Number of cameras (stereo pair: 0 = left, 1 = right). */
#define AMIGO_URDF_N_CAMERAS 2

/** Mass properties and frames of one robot, all in base_link (B) axes, SI. */
typedef struct amigo_urdf_model {
    double mass_kg;                      /**< [kg] total mass, sum of every link's inertial mass, > 0 */
    double r_CM_B_m[3];                  /**< [m] centre of mass relative to the base_link origin, B axes (~0) */
    double J_C_B_kgm2[9];                /**< [kg m^2] inertia about the CoM, B axes, row-major, incl. the wheel rotor as rigid mass */
    double r_nozzle_B_m[AMIGO_URDF_N_NOZZLES][3];  /**< [m] nozzle_i frame origin relative to base_link origin, B axes */
    double thrust_axis_B[AMIGO_URDF_N_NOZZLES][3]; /**< [-] unit thrust direction on the robot (nozzle_i +z), B axes */
    double r_sphere_B_m[3];              /**< [m] inflatable sphere centre relative to base_link origin, B axes */
    double sphere_radius_m;              /**< [m] sphere radius (sphere_link collision geometry) */
    double r_cube_B_m[3];                /**< [m] cube centre relative to base_link origin, B axes */
    double cube_size_m[3];               /**< [m] cube edge lengths along its own axes (cube_link collision box) */
    double cube_corners_B_m[8][3];       /**< [m] the 8 cube corners relative to base_link origin, B axes;
                                              corner k has signs (k&1 ? + : -, k&2 ? + : -, k&4 ? + : -) in the cube frame */
    double wheel_axis_B[3];              /**< [-] unit reaction wheel spin axis (wheel_joint axis), B axes */
    double r_wheel_B_m[3];               /**< [m] wheel centre relative to base_link origin, B axes */
    double J_wheel_kgm2;                 /**< [kg m^2] wheel rotor inertia about its spin axis, > 0 */
    double wheel_max_speed_radps;        /**< [rad/s] wheel_joint velocity limit (0 when the URDF has none) */
    double r_camera_B_m[AMIGO_URDF_N_CAMERAS][3];  /**< [m] camera optical frame origin, B axes (0 left, 1 right) */
    double q_B_camera[AMIGO_URDF_N_CAMERAS][4];    /**< [-] optical frame orientation, maps camera components into B, scalar last */
    size_t n_links_with_mass;            /**< [-] links whose <inertial> entered the sums */
} amigo_urdf_model;

/**
 * Parse a URDF file and compute the model.
 * @param path    URDF file path
 * @param prefix  frame prefix of this robot's links, e.g. "amigo_1/" ("" or NULL for none)
 * @param out     result (untouched on failure)
 * @param eb      error detail (may be NULL)
 * @return AMIGO_OK; AMIGO_ERR_NULL (path or out NULL); AMIGO_ERR_IO (file unreadable);
 *         AMIGO_ERR_PARSE (urdfdom rejected the XML); AMIGO_ERR_PARAM (a required link/joint/geometry is
 *         missing or wrong, e.g. no <prefix>base_link root, no nozzle_7, sphere_link without a sphere,
 *         non-positive total mass or wheel inertia, inertia not positive definite); AMIGO_ERR_NONFINITE
 */
amigo_status amigo_urdf_model_load_file(const char *path, const char *prefix, amigo_urdf_model *out, amigo_errbuf *eb);

/**
 * As amigo_urdf_model_load_file() from the XML text (e.g. the robot_description parameter).
 * @return as amigo_urdf_model_load_file(), without AMIGO_ERR_IO
 */
amigo_status amigo_urdf_model_load_string(const char *xml, const char *prefix, amigo_urdf_model *out, amigo_errbuf *eb);

struct amigo_robot_params;

/**
 * Fill the URDF-derived fields of the robot dynamics parameters (robot.h): mass_kg, J_B_kgm2,
 * J_wheel_kgm2, wheel_axis_B, wheel_speed_max_radps (when the URDF gives a velocity limit),
 * r_nozzle_B_m and thrust_axis_B (relative to the CoM: the base_link origin minus r_CM_B_m),
 * contact_shape (8 cube corners, sphere centre and radius, relative to the CoM). Every other field
 * (thrust level, Isp, wheel torque limit, contact parameters, gravity_gradient) is left as the caller set it.
 * @return AMIGO_OK, AMIGO_ERR_NULL
 */
amigo_status amigo_urdf_model_fill_robot_params(const amigo_urdf_model *m, struct amigo_robot_params *p);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_URDF_MODEL_H */
