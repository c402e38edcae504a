// Attitude controller node: the ASMC of amigo_gnc (asmc.h, paper eqs 8-15) on one robot.
// Shim (GUIDE.md 4): callbacks store the latest odometry and target with their stamps; a ros::Timer at
// the control period (sim time) runs amigo_asmc_step and publishes torque_cmd. Stale odometry or no
// target -> zero torque (thrusters off, wheel torque 0) and the adaptation restarts when control
// resumes. The sequencer node's attitude_gate (amigo_msgs/AttitudeGate, the hop executive's output,
// hopexec.h) gates it once one has been received, and then paces it: each gate is one control step at the
// executive's step time (the gate's stamp), so that executive, controller and bridge run in lockstep as
// in the batch runner and no step is lost when a /clock tick is missed (a ros::Timer skips missed
// periods). Inactive gate -> zero torque (the ASMC not stepped); a new reset_count -> amigo_asmc_reset
// before the step; xy_quiet -> x/y torque zeroed (the wheel keeps working); direct -> the gate's torque
// (up-righting mode 1, eq 47) is published as torque_cmd instead of the ASMC's; no gate for more than
// odom_timeout_s -> zero torque from the timer. Without any gate (tests driving target_attitude directly)
// the behaviour is the ungated, timer-driven one above. Topics and parameters: docs/ros_api.md.
#include <amigo_msgs/AttitudeGate.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <nav_msgs/Odometry.h>

#include "gnc_convert.h"
#include "gnc_params.h"
#include "shim_util.h"

namespace amigo_ros {

class AttitudeControllerShim {
public:
    AttitudeControllerShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        base_ = robot_.empty() ? "base_link" : robot_ + "/base_link";
        p_ = load_asmc_params(pnh, ros::NodeHandle(pnh, "actuators"));
        odom_timeout_s_ = param_positive(pnh, "odom_timeout_s");
        require_ok(pnh, amigo_asmc_init(&p_, &s_), "amigo_asmc_init");

        diag_.init(nh, "amigo_attitude_controller " + robot_, robot_);
        pub_ = nh.advertise<geometry_msgs::WrenchStamped>("torque_cmd", 10);
        sub_odom_ = nh.subscribe("odom", 10, &AttitudeControllerShim::on_odom, this);
        sub_target_ = nh.subscribe("target_attitude", 10, &AttitudeControllerShim::on_target, this);
        sub_gate_ = nh.subscribe("attitude_gate", 10, &AttitudeControllerShim::on_gate, this);
        timer_ = nh.createTimer(ros::Duration(p_.dt_s), &AttitudeControllerShim::step, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) {
            diag_.set("steps", s_.n_steps);
            diag_.set("gate_resets", n_gate_resets_);
            diag_.set("gated_off_steps", n_gated_off_);
            diag_.publish(ros::Time::now());
        });
    }

private:
    void on_odom(const nav_msgs::Odometry::ConstPtr &m) { odom_.set(*m, ros::Time::now()); }
    void on_target(const geometry_msgs::QuaternionStamped::ConstPtr &m) {
        if (!m->header.frame_id.empty() && m->header.frame_id != "asteroid_fixed") {
            diag_.inc("rejected_target_frame");
            return;
        }
        target_.set(*m, ros::Time::now());
    }

    void on_gate(const amigo_msgs::AttitudeGate::ConstPtr &m) {
        if (!m->header.frame_id.empty() && m->header.frame_id != base_) {
            diag_.inc("rejected_gate_frame");
            return;
        }
        if (m->direct && !(std::isfinite(m->torque_B_nm.x) && std::isfinite(m->torque_B_nm.y) &&
                           std::isfinite(m->torque_B_nm.z))) {
            diag_.inc("rejected_gate_nonfinite");
            return;
        }
        if (!gate_.valid || m->reset_count != gate_.value.reset_count) reset_pending_ = true;
        gate_.set(*m, ros::Time::now());
        gated_step(m->header.stamp.isZero() ? ros::Time::now() : m->header.stamp);
    }

    // the gated step (a gate has been received): the sequencer's executive decides when the ASMC runs
    void gated_step(const ros::Time &now) {
        if (reset_pending_) {  // the executive restarted the adaptation (before this step, as the batch runner)
            amigo_asmc_reset(&p_, &s_);
            reset_pending_ = false;
            ++n_gate_resets_;
        }
        const amigo_msgs::AttitudeGate &g = gate_.value;  // the gate of this step
        amigo_asmc_output zero{};
        if (!g.active && !g.direct) {
            ++n_gated_off_;
            pub_.publish(to_torque_cmd(zero, now, base_));
            return;
        }
        if (g.direct) {  // up-righting mode 1: the executive's eq 47 torque, x/y quiet applied as for the ASMC
            amigo_asmc_output d{};
            d.u_B[0] = g.xy_quiet ? 0.0 : g.torque_B_nm.x;
            d.u_B[1] = g.xy_quiet ? 0.0 : g.torque_B_nm.y;
            d.u_B[2] = g.torque_B_nm.z;
            pub_.publish(to_torque_cmd(d, now, base_));
            return;
        }
        amigo_asmc_input in;
        const bool have = odom_.fresh(ros::Time::now(), odom_timeout_s_) && target_.valid;
        if (!have || !to_asmc_input(odom_.value, target_.value, &in)) {
            if (have) diag_.inc("rejected_odom_or_target");
            diag_.inc("stale_inputs");
            pub_.publish(to_torque_cmd(zero, now, base_));
            return;
        }
        amigo_asmc_output out;
        const amigo_status st = amigo_asmc_step(&p_, &s_, &in, &out);
        if (st < 0) {
            diag_.core_error("asmc_step", st);
            ROS_ERROR_THROTTLE(5.0, "attitude_controller %s: amigo_asmc_step: %s", robot_.c_str(), amigo_status_str(st));
            return;  // publish nothing: the bridge's watchdog turns the thrusters off
        }
        if (g.xy_quiet) out.u_B[0] = out.u_B[1] = 0.0;  // after a touchdown the chip stays quiet, the wheel works
        pub_.publish(to_torque_cmd(out, now, base_));
    }

    void step(const ros::TimerEvent &) {
        const ros::Time now = ros::Time::now();
        if (gate_.valid) {  // paced by the gates; the timer only covers a sequencer that went silent
            if (!gate_.fresh(now, odom_timeout_s_)) {
                diag_.inc("stale_gate");
                amigo_asmc_output zero{};
                pub_.publish(to_torque_cmd(zero, now, base_));
            }
            return;
        }
        amigo_asmc_input in;
        const bool have = odom_.fresh(now, odom_timeout_s_) && target_.valid;
        if (!have || !to_asmc_input(odom_.value, target_.value, &in)) {
            if (have) diag_.inc("rejected_odom_or_target");
            if (active_) {  // safe output, and restart the adaptation when control resumes
                diag_.inc("stale_inputs");
                amigo_asmc_reset(&p_, &s_);
                active_ = false;
            }
            amigo_asmc_output zero{};
            pub_.publish(to_torque_cmd(zero, now, base_));
            return;
        }
        amigo_asmc_output out;
        const amigo_status st = amigo_asmc_step(&p_, &s_, &in, &out);
        if (st < 0) {
            diag_.core_error("asmc_step", st);
            ROS_ERROR_THROTTLE(5.0, "attitude_controller %s: amigo_asmc_step: %s", robot_.c_str(), amigo_status_str(st));
            return;  // publish nothing: the bridge's watchdog turns the thrusters off
        }
        active_ = true;
        pub_.publish(to_torque_cmd(out, now, base_));
    }

    std::string robot_, base_;
    amigo_asmc_params p_{};
    amigo_asmc_state s_{};
    double odom_timeout_s_ = 0;
    bool active_ = false, reset_pending_ = false;
    long n_gate_resets_ = 0, n_gated_off_ = 0;
    Latest<amigo_msgs::AttitudeGate> gate_;
    Latest<nav_msgs::Odometry> odom_;
    Latest<geometry_msgs::QuaternionStamped> target_;
    Diagnostics diag_;
    ros::Publisher pub_;
    ros::Subscriber sub_odom_, sub_target_, sub_gate_;
    ros::Timer timer_, diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::AttitudeControllerShim, "attitude_controller")
