// Actuator bridge node: torque commands -> the 8 valves and the wheel (amigo_gnc actuators.h).
// Shim (GUIDE.md 4): callbacks store the latest torque command and wheel state with their stamps; a
// ros::Timer at the valve period (sim time) hands the command to amigo_actuators_submit (which refuses
// and counts NaN / out-of-limit commands) and runs amigo_actuators_step, whose watchdog turns every
// valve off when commands stop. Publishes nozzle_cmd, wheel_cmd, wrench_cmd (to the dynamics node) and
// robot_status. Topics and parameters: docs/ros_api.md.
#include <amigo_msgs/RobotStatus.h>
#include <std_msgs/Bool.h>

#include "gnc_convert.h"
#include "gnc_params.h"
#include "shim_util.h"

namespace amigo_ros {

class ActuatorBridgeShim {
public:
    ActuatorBridgeShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        base_ = robot_.empty() ? "base_link" : robot_ + "/base_link";
        p_ = load_actuators_params(pnh);
        require_ok(pnh, amigo_actuators_init(&p_, &s_), "amigo_actuators_init");

        diag_.init(nh, "amigo_actuator_bridge " + robot_, robot_);
        pub_nozzle_ = nh.advertise<amigo_msgs::NozzleState>("nozzle_cmd", 10);
        pub_wheel_ = nh.advertise<amigo_msgs::WheelState>("wheel_cmd", 10);
        pub_wrench_ = nh.advertise<geometry_msgs::WrenchStamped>("wrench_cmd", 10);
        pub_status_ = nh.advertise<amigo_msgs::RobotStatus>("robot_status", 10, true);
        sub_torque_ = nh.subscribe("torque_cmd", 10, &ActuatorBridgeShim::on_torque, this);
        sub_wheel_ = nh.subscribe("wheel_state", 10, &ActuatorBridgeShim::on_wheel, this);
        sub_burn_ = nh.subscribe("hop_burn_cmd", 10, &ActuatorBridgeShim::on_burn, this);
        timer_ = nh.createTimer(ros::Duration(p_.valve_period_s), &ActuatorBridgeShim::step, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) { publish_diag(); });
    }

private:
    void on_torque(const geometry_msgs::WrenchStamped::ConstPtr &m) {
        if (!m->header.frame_id.empty() && m->header.frame_id != base_) {
            diag_.inc("rejected_torque_cmd_frame");
            return;
        }
        torque_.set(*m, ros::Time::now());
        new_cmd_ = true;
    }
    // hop burn: true = fire all 8 nozzles while asserted (re-send within watchdog_timeout_s, or the
    // watchdog ends the burn); false = back to the torque commands
    void on_burn(const std_msgs::Bool::ConstPtr &m) {
        burn_.set(m->data, ros::Time::now());
        new_cmd_ = true;
    }
    void on_wheel(const amigo_msgs::WheelState::ConstPtr &m) {
        if (!std::isfinite(m->speed_radps)) {
            diag_.inc("rejected_wheel_state_nonfinite");
            return;
        }
        wheel_.set(*m, ros::Time::now());
    }

    void step(const ros::TimerEvent &) {
        const ros::Time now = ros::Time::now();
        if (new_cmd_) {
            new_cmd_ = false;
            // the command's time is its receive time in this node's clock (the watchdog's reference)
            amigo_actuators_command c = to_actuators_command(torque_.value, torque_.stamp.toSec());
            if (burn_.valid && burn_.value) {  // all nozzles; z torque (wheel) from the latest torque command
                c.mode = AMIGO_ACTUATORS_MODE_HOP_BURN;
                c.t_s = burn_.stamp.toSec();
                c.u_B_nm[0] = c.u_B_nm[1] = 0.0;
                if (!torque_.valid) c.u_B_nm[2] = 0.0;
            }
            const amigo_status st = amigo_actuators_submit(&p_, &s_, &c);
            if (st < 0)
                ROS_ERROR_THROTTLE(5.0, "actuator_bridge %s: command refused: %s", robot_.c_str(), amigo_status_str(st));
        }
        amigo_actuators_input in;
        in.t_s = now.toSec();
        in.wheel_speed_radps = wheel_.valid ? wheel_.value.speed_radps : 0.0;
        amigo_actuators_output out;
        const amigo_status st = amigo_actuators_step(&p_, &s_, &in, &out);
        if (st < 0) {
            diag_.core_error("actuators_step", st);
            ROS_ERROR_THROTTLE(5.0, "actuator_bridge %s: amigo_actuators_step: %s", robot_.c_str(), amigo_status_str(st));
            return;  // publish nothing: the dynamics node's command timeout applies zero thrust
        }
        pub_nozzle_.publish(to_nozzle_cmd(p_, s_, out, now, base_));
        pub_wheel_.publish(to_wheel_cmd(p_, out, in.wheel_speed_radps, now, base_));
        pub_wrench_.publish(to_wrench_cmd(out, now, base_));
        publish_status(now, out);
    }

    void publish_status(const ros::Time &now, const amigo_actuators_output &out) {
        // until the hop sequencer node exists the bridge reports the actuator side of the robot status
        uint32_t faults = 0;
        if (out.watchdog_off && s_.have_cmd) faults |= amigo_msgs::RobotStatus::FAULT_WATCHDOG;
        if (s_.stuck_closed_mask) faults |= amigo_msgs::RobotStatus::FAULT_NOZZLE_STUCK;
        if (s_.n_refused_nonfinite + s_.n_refused_range > 0) faults |= amigo_msgs::RobotStatus::FAULT_BAD_INPUT;
        if (out.propellant_empty) faults |= amigo_msgs::RobotStatus::FAULT_PROPELLANT_LOW;
        // IDLE while the watchdog holds everything off or the command is zero; COAST (attitude control in
        // progress) while a non-zero torque is commanded. The hop sequencer node will own the full mode.
        const bool active = !out.watchdog_off && s_.have_cmd &&
                            (s_.cmd.u_B_nm[0] != 0.0 || s_.cmd.u_B_nm[1] != 0.0 || s_.cmd.u_B_nm[2] != 0.0);
        uint8_t mode = active ? amigo_msgs::RobotStatus::MODE_COAST : amigo_msgs::RobotStatus::MODE_IDLE;
        if (!out.watchdog_off && s_.have_cmd && s_.cmd.mode == AMIGO_ACTUATORS_MODE_HOP_BURN)
            mode = amigo_msgs::RobotStatus::MODE_BURN;
        if (published_status_ && mode == last_mode_ && faults == last_faults_ && (now - last_status_).toSec() < 1.0)
            return;  // every transition is published; otherwise 1 Hz
        amigo_msgs::RobotStatus rs;
        rs.header.stamp = now;
        rs.header.frame_id = base_;
        rs.robot = robot_;
        rs.mode = mode;
        rs.mode_name = mode == amigo_msgs::RobotStatus::MODE_IDLE ? "IDLE" : mode == amigo_msgs::RobotStatus::MODE_BURN ? "BURN" : "COAST";
        rs.previous_mode = published_status_ ? last_mode_ : mode;
        rs.propellant_kg = s_.propellant_kg;
        rs.faults = faults;
        pub_status_.publish(rs);
        published_status_ = true;
        last_mode_ = mode;
        last_faults_ = faults;
        last_status_ = now;
    }

    void publish_diag() {
        diag_.set("accepted", s_.n_accepted);
        diag_.set("quantised", s_.n_quantised);
        diag_.set("rejected_nonfinite", s_.n_refused_nonfinite);
        diag_.set("rejected_range", s_.n_refused_range);
        diag_.set("watchdog_trips", s_.n_watchdog_trips);
        diag_.set("steps", s_.n_steps);
        diag_.publish(ros::Time::now());
    }

    std::string robot_, base_;
    amigo_actuators_params p_{};
    amigo_actuators_state s_{};
    bool new_cmd_ = false, published_status_ = false;
    uint8_t last_mode_ = 0;
    uint32_t last_faults_ = 0;
    ros::Time last_status_;
    Latest<geometry_msgs::WrenchStamped> torque_;
    Latest<amigo_msgs::WheelState> wheel_;
    Latest<bool> burn_;
    Diagnostics diag_;
    ros::Publisher pub_nozzle_, pub_wheel_, pub_wrench_, pub_status_;
    ros::Subscriber sub_torque_, sub_wheel_, sub_burn_;
    ros::Timer timer_, diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::ActuatorBridgeShim, "actuator_bridge")
