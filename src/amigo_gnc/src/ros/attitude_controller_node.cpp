// Attitude controller node: the ASMC of amigo_gnc (asmc.h, paper eqs 8-15) on one robot.
// Shim (GUIDE.md 4): callbacks store the latest odometry and target with their stamps; a ros::Timer at
// the control period (sim time) runs amigo_asmc_step and publishes torque_cmd. Stale odometry or no
// target -> zero torque (thrusters off, wheel torque 0) and the adaptation restarts when control
// resumes. Topics and parameters: docs/ros_api.md.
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
        timer_ = nh.createTimer(ros::Duration(p_.dt_s), &AttitudeControllerShim::step, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) {
            diag_.set("steps", s_.n_steps);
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

    void step(const ros::TimerEvent &) {
        const ros::Time now = ros::Time::now();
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
    bool active_ = false;
    Latest<nav_msgs::Odometry> odom_;
    Latest<geometry_msgs::QuaternionStamped> target_;
    Diagnostics diag_;
    ros::Publisher pub_;
    ros::Subscriber sub_odom_, sub_target_;
    ros::Timer timer_, diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::AttitudeControllerShim, "attitude_controller")
