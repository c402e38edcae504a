/**
 * @file actuators.h
 * @brief The actuator bridge core: torque commands -> valve commands of the 8-nozzle thruster chip and
 *        wheel speed / motor torque commands, with the chip's levels, minimum valve on-time, valve
 *        update rate, propellant accounting by Isp, command refusal and a watchdog (paper "Control
 *        actuators", eq 8).
 *
 * Nozzle layout (ASSUMED: the paper gives no positions, NOTES.md). The chip is the cube's bottom face,
 * in the plane z = chip_z_B_m of the body frame (origin at the CoM); every nozzle thrusts along body
 * +z, so the torque of nozzle i is r_i x (F e_z) = F (y_i, -x_i, 0): a nozzle at +y torques +x, a
 * nozzle at -x torques +y. Per torque direction one inner (arm r_inner) and one outer (arm r_outer)
 * nozzle, 8 in all:
 *
 * | index | name  | position (x, y) [m]  | torque           |
 * |-------|-------|----------------------|------------------|
 * | 0     | px_inner | (0, +r_inner)        | +x, F r_inner    |
 * | 1     | px_outer | (0, +r_outer)        | +x, F r_outer    |
 * | 2     | mx_inner | (0, -r_inner)        | -x               |
 * | 3     | mx_outer | (0, -r_outer)        | -x               |
 * | 4     | py_inner | (-r_inner, 0)        | +y               |
 * | 5     | py_outer | (-r_outer, 0)        | +y               |
 * | 6     | my_inner | (+r_inner, 0)        | -y               |
 * | 7     | my_outer | (+r_outer, 0)        | -y               |
 *
 * Torque levels per axis direction (eq 8): u_min = F r_inner (inner alone), u_mid = F r_outer (outer
 * alone), u_max = F (r_inner + r_outer) (both). With 30 uN, 15 mm, 35 mm: 4.5e-7, 1.05e-6, 1.5e-6 N m.
 * Every firing also pushes the robot along +z (F per open nozzle); the hop burn opens all 8 (zero
 * torque, 8 F along +z). The up-righting lift (MODE_LIFT) opens the torque nozzles of the levels plus
 * both directions of an axis that needs no torque: up to 6 F of lift with u_max on the other axis.
 *
 * Valve timing (CHOICE, documented): on/off per valve period. The bridge is stepped once per valve
 * period (valve_period_s, the valve update rate); a valve commanded open stays open for the whole
 * period. A valve that opened stays open at least min_on_time_s (the minimum impulse bit F t_min):
 * when it is commanded closed before that, it is held open for the remainder (possibly a fraction of
 * the period), and the outputs report the actual on-time. No PWM: the chip's torques stay the three
 * levels (a fractional duty would make torques the chip's levels cannot make, and a MEMS valve's
 * impulse bit is the limiting resolution anyway).
 *
 * Wheel: the z torque command u_z (torque ON THE BODY) becomes a motor torque on the wheel
 * tau_m = -u_z (the body feels -tau_m, rigidbody.h), clamped to +-wheel_max_torque_nm, and reduced so
 * that the wheel speed command Omega + tau_m dt / J_w stays within +-wheel_max_speed_radps (5000 rpm).
 *
 * Shim pattern (GUIDE.md 4): amigo_actuators_submit() stores the latest command (refusing NaN and
 * out-of-limit ones, counted), amigo_actuators_step() runs once per valve period and produces the
 * valve and wheel commands; when the latest command is older than watchdog_timeout_s (or none came)
 * every valve is closed and the wheel motor torque is 0 (Astrobee-style propulsion watchdog).
 */
#ifndef AMIGO_GNC_ACTUATORS_H
#define AMIGO_GNC_ACTUATORS_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of nozzles on the thruster chip. */
#define AMIGO_ACTUATORS_N_NOZZLES 8

/** Actuator parameters (assumed values, config/actuators.yaml). Validate with amigo_actuators_params_validate(). */
typedef struct amigo_actuators_params {
    double thrust_n;              /**< [N] thrust per nozzle, > 0 (paper text: 30e-6; NOTES.md)          */
    double r_inner_m;             /**< [m] inner nozzle moment arm, > 0 (assumed 0.015)                  */
    double r_outer_m;             /**< [m] outer nozzle moment arm, > r_inner (assumed 0.035), <= 0.05 (chip) */
    double chip_z_B_m;            /**< [m] z of the chip plane in body axes from the CoM (force application
                                       point only: thrust along z gives no torque from this offset; default:
                                       the URDF robot's nozzle exits, amigo_robot_params_default()'s -0.08863) */
    double isp_s;                 /**< [s] specific impulse, > 0 (assumed 60, sublimate cold gas 50-70)  */
    double g0_mps2;               /**< [m/s^2] standard gravity for Isp, 9.80665                         */
    double propellant_kg;         /**< [kg] propellant load in the tank at init, >= 0 (assumed 0.010)    */
    double valve_period_s;        /**< [s] valve update period = bridge step, > 0 (assumed 0.5)          */
    double min_on_time_s;         /**< [s] minimum valve on-time, >= 0 (assumed 0.02)                    */
    double watchdog_timeout_s;    /**< [s] commands older than this switch the actuators off, > 0        */
    double wheel_J_kgm2;          /**< [kg m^2] wheel axial inertia, > 0 (paper 2.25e-5)                 */
    double wheel_max_speed_radps; /**< [rad/s] wheel speed limit, > 0 (paper 5000 rpm = 523.6 rad/s)     */
    double wheel_max_torque_nm;   /**< [N m] wheel motor torque limit, > 0 (assumed 1e-4)                */
    double cmd_tolerance_rel;     /**< [-] commands up to (1 + this) x the limit are accepted, >= 0      */
} amigo_actuators_params;

/** Command modes. */
typedef enum amigo_actuators_mode {
    AMIGO_ACTUATORS_MODE_OFF = 0,      /**< all valves closed, wheel torque 0 */
    AMIGO_ACTUATORS_MODE_ATTITUDE = 1, /**< x/y torque through the chip levels, z through the wheel */
    AMIGO_ACTUATORS_MODE_HOP_BURN = 2, /**< all 8 nozzles open (launch burn), z through the wheel */
    AMIGO_ACTUATORS_MODE_LIFT = 3      /**< up-righting lift: x/y torque levels as in ATTITUDE, and on an
                                            axis whose level is 0 all 4 of its nozzles (zero torque, 4 F of
                                            lift); both axes at 0 = the hop burn */
} amigo_actuators_mode;

/** A torque command (from the attitude controller or the sequencer). */
typedef struct amigo_actuators_command {
    double t_s;                   /**< [s] stamp of the command (same clock as amigo_actuators_step) */
    amigo_actuators_mode mode;    /**< what to do */
    double u_B_nm[3];             /**< [N m] torque on the body, body axes: x, y thrusters, z wheel */
} amigo_actuators_command;

/** Bridge state. */
typedef struct amigo_actuators_state {
    amigo_actuators_command cmd;   /**< latest accepted command */
    int have_cmd;                  /**< [-] 1 once a command was accepted */
    double open_s[AMIGO_ACTUATORS_N_NOZZLES];  /**< [s] how long each valve has been open continuously */
    double total_on_s[AMIGO_ACTUATORS_N_NOZZLES]; /**< [s] accumulated on-time per nozzle */
    double propellant_kg;          /**< [kg] propellant left */
    double propellant_used_kg;     /**< [kg] propellant used since init */
    unsigned stuck_closed_mask;    /**< [-] bit i set: nozzle i never opens (fault injection) */
    int watchdog_active;           /**< [-] 1 while the watchdog holds the actuators off */
    long n_accepted;               /**< [-] commands accepted */
    long n_quantised;              /**< [-] accepted commands whose x/y torque was not a chip level */
    long n_refused_nonfinite;      /**< [-] commands refused: NaN/Inf */
    long n_refused_range;          /**< [-] commands refused: out of limits or bad mode */
    long n_watchdog_trips;         /**< [-] transitions into the watchdog-off state */
    long n_steps;                  /**< [-] steps */
} amigo_actuators_state;

/** Per-step inputs. */
typedef struct amigo_actuators_input {
    double t_s;                    /**< [s] current time (same clock as the command stamps) */
    double wheel_speed_radps;      /**< [rad/s] measured wheel speed relative to the body */
} amigo_actuators_input;

/** Per-step outputs (averages over the valve period that starts at t_s). */
typedef struct amigo_actuators_output {
    int valve_cmd[AMIGO_ACTUATORS_N_NOZZLES];     /**< [-] 1: valve commanded open this period */
    double on_time_s[AMIGO_ACTUATORS_N_NOZZLES];  /**< [s] actual on-time within the period (0 if stuck) */
    double thrust_n[AMIGO_ACTUATORS_N_NOZZLES];   /**< [N] period-average thrust of each nozzle, along +z_B */
    double force_B_n[3];           /**< [N] period-average thrust force on the body, body axes */
    double torque_B_nm[3];         /**< [N m] period-average thrust torque about the CoM, body axes */
    int level_xy[2];               /**< [-] signed chip level of x and y commanded (0, +-1, +-2, +-3) */
    double wheel_speed_cmd_radps;  /**< [rad/s] wheel speed command at the end of the period */
    double wheel_torque_nm;        /**< [N m] motor torque on the wheel (the body feels -this about z) */
    double propellant_used_kg;     /**< [kg] propellant used in this period */
    int watchdog_off;              /**< [-] 1: the watchdog held everything off */
    int propellant_empty;          /**< [-] 1: the tank could not supply the whole period */
    int wheel_limited;             /**< [-] 1: the wheel torque or speed limit reduced the z torque */
} amigo_actuators_output;

/** AMIGO defaults (the values of config/actuators.yaml). */
amigo_actuators_params amigo_actuators_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (any bound in amigo_actuators_params violated, non-finite) */
amigo_status amigo_actuators_params_validate(const amigo_actuators_params *p);

/**
 * The three torque levels of eq 8 per axis direction: F r_inner, F r_outer, F (r_inner + r_outer).
 * @param levels_nm out [N m]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM
 */
amigo_status amigo_actuators_torque_levels(const amigo_actuators_params *p, double levels_nm[3]);

/**
 * Position of nozzle @p i on the chip (table above), body axes from the CoM; thrust along +z_B.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (i >= 8)
 */
amigo_status amigo_actuators_nozzle_position(const amigo_actuators_params *p, unsigned i, double r_B_m[3]);

/** Name of nozzle @p i ("px_inner", ...; same order and names as urdf/gen_urdf.py and NozzleState.msg), "?" when out of range. */
const char *amigo_actuators_nozzle_name(unsigned i);

/** Full tank, valves closed, no command (the watchdog holds everything off until one arrives).
 *  @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_actuators_init(const amigo_actuators_params *p, amigo_actuators_state *s);

/** Forget the command and close the valves; keeps the tank level, counters and faults.
 *  @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_actuators_reset(const amigo_actuators_params *p, amigo_actuators_state *s);

/**
 * Offer a command. x/y magnitudes that are not a chip level are quantised down by eq 8 (counted in
 * n_quantised), so that only torques the chip can make are applied.
 * @return AMIGO_OK; AMIGO_INFO_CLAMPED (accepted, quantised); AMIGO_ERR_NULL; AMIGO_ERR_NONFINITE
 *         (NaN/Inf stamp or torque: refused, counted); AMIGO_ERR_RANGE (|u_x|, |u_y| above u_max, |u_z|
 *         above the wheel torque limit, by more than cmd_tolerance_rel, or an unknown mode: refused,
 *         counted). A refused command leaves the previous one in force (the watchdog then times it out).
 */
amigo_status amigo_actuators_submit(const amigo_actuators_params *p, amigo_actuators_state *s,
                                     const amigo_actuators_command *cmd);

/**
 * Inject (stuck = 1) or clear (0) a stuck-closed fault of nozzle @p i: it never opens.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (i >= 8)
 */
amigo_status amigo_actuators_set_stuck_closed(const amigo_actuators_params *p, amigo_actuators_state *s,
                                              unsigned i, int stuck);

/**
 * One valve period starting at in->t_s: watchdog, valve states, minimum on-time, propellant, wheel.
 * @return AMIGO_OK; AMIGO_INFO_SATURATED (wheel limited or tank empty); AMIGO_ERR_NULL;
 *         AMIGO_ERR_NONFINITE (t or wheel speed NaN/Inf; state and outputs untouched)
 */
amigo_status amigo_actuators_step(const amigo_actuators_params *p, amigo_actuators_state *s,
                                  const amigo_actuators_input *in, amigo_actuators_output *out);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_ACTUATORS_H */
