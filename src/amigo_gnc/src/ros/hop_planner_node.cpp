// Hop planner node (issue 5 item 6): the plan_hop service returns a hop plan and the node publishes it
// (hop_plan, latched) with its predicted path (planned_path, nav_msgs/Path in asteroid_fixed, latched).
// Shim (GUIDE.md 4): the shooting planner is the amigo_gnc core's. Until that core lands the service
// answers ok = false with the reason, and nothing is published (a negative status publishes nothing).
#include <amigo_msgs/HopPlan.h>
#include <amigo_msgs/PlanHop.h>
#include <nav_msgs/Path.h>

#include "shim_util.h"

namespace amigo_ros {

class HopPlannerShim {
public:
    HopPlannerShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        body_ = param_string(pnh, "body");  // asteroid name (bodies.h); GM and spin come from the core's table
        diag_.init(nh, "amigo_hop_planner " + robot_, robot_);
        diag_.note("body", body_);
        pub_plan_ = nh.advertise<amigo_msgs::HopPlan>("hop_plan", 1, true);
        pub_path_ = nh.advertise<nav_msgs::Path>("planned_path", 1, true);
        srv_ = nh.advertiseService("plan_hop", &HopPlannerShim::on_plan, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) {
            diag_.publish(ros::Time::now());
        });
    }

private:
    bool on_plan(amigo_msgs::PlanHop::Request &req, amigo_msgs::PlanHop::Response &res) {
        diag_.inc("requests");
        const double v[3] = {req.from_m.x, req.to_m.x, req.tof_s};
        for (double d : v)
            if (!std::isfinite(d)) {
                diag_.inc("rejected_request_nonfinite");
                res.ok = false;
                res.error = "non-finite request";
                return true;
            }
        res.ok = false;
        res.error = "hop planner core not available in this build";
        diag_.core_error("plan", AMIGO_ERR_UNSUPPORTED);
        ROS_ERROR_THROTTLE(5.0, "hop_planner %s: %s", robot_.c_str(), amigo_status_str(AMIGO_ERR_UNSUPPORTED));
        return true;
    }

    std::string robot_, body_;
    Diagnostics diag_;
    ros::Publisher pub_plan_, pub_path_;
    ros::ServiceServer srv_;
    ros::Timer diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::HopPlannerShim, "hop_planner")
