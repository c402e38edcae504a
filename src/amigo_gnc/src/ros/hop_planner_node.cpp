// Hop planner node (issue 5 item 6): the plan_hop service plans a route with the amigo_gnc planner
// core (planner.h: finite-burn shooting in polyhedral gravity) and the node publishes the plan
// (hop_plan, latched) and its predicted path (planned_path, nav_msgs/Path in asteroid_fixed, latched).
// Shim (GUIDE.md 4): the asteroid comes from bodies.h by name, the robot's mass from its URDF
// (robot_description through amigo_urdf), thrust / Isp / propellant from config/actuators.yaml
// (~actuators), the constraints from config/planner.yaml (~planner). A failed plan (negative status)
// publishes nothing, answers ok = false with amigo_status_str(), and is counted in /diagnostics.
#include <chrono>
#include <vector>

#include <amigo_msgs/HopPlan.h>
#include <amigo_msgs/PlanHop.h>
#include <nav_msgs/Path.h>

#include "shim_util.h"

extern "C" {
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/urdf_model.h"
#include "amigo_gnc/planner.h"
}

namespace amigo_ros {

class HopPlannerShim {
public:
    HopPlannerShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        body_ = param_string(pnh, "body");
        path_samples_ = param_int(pnh, "path_samples_per_leg", 2, 10000);
        load_world(pnh);
        p_ = amigo_planner_params_default();  // numerics: the core's defaults unless ~planner/<field> is set
        p_.period_s = body_info_->period_s;
        // robot: mass from the URDF, burn thrust = all 8 nozzles, Isp, propellant (config/actuators.yaml)
        std::string xml;
        if (!nh.getParam("robot_description", xml)) fatal(pnh, "required parameter 'robot_description' is missing");
        amigo_urdf_model m{};
        amigo_errbuf eb{};
        const amigo_status su = amigo_urdf_model_load_string(xml.c_str(), robot_.empty() ? "" : (robot_ + "/").c_str(), &m, &eb);
        if (su != AMIGO_OK) fatal(pnh, std::string("robot_description: ") + amigo_status_str(su) + ": " + eb.msg);
        p_.mass_kg = m.mass_kg;
        const ros::NodeHandle act(pnh, "actuators");
        p_.thrust_N = 8.0 * param_positive(act, "thrust_n");
        p_.isp_s = param_positive(act, "isp_s");
        p_.propellant_kg = param_positive(act, "propellant_kg");
        // constraints (physical / mission choices: required)
        const ros::NodeHandle pl(pnh, "planner");
        p_.burn_max_s = param_positive(pl, "burn_max_s");
        p_.cone_half_angle_rad = param_positive(pl, "cone_half_angle_rad");
        p_.escape_speed_frac = param_positive(pl, "escape_speed_frac");
        p_.terrain_clearance_m = param_double(pl, "terrain_clearance_m");
        p_.terrain_end_m = param_double(pl, "terrain_end_m");
        p_.max_hop_m = param_positive(pl, "max_hop_m");
        p_.mass_flow = param_int(pl, "mass_flow", 0, 1);
        p_.jacobi_guard = param_int(pl, "jacobi_guard", 0, 1);
        // numerics: optional overrides of the core's defaults
        optional(pl, "land_tol_m", p_.land_tol_m);
        optional(pl, "terrain_sample_s", p_.terrain_sample_s);
        optional(pl, "rtol", p_.rtol);
        optional(pl, "atol", p_.atol);
        require_ok(pnh, amigo_planner_params_validate(&p_), "amigo_planner_params_validate");
        amigo_planner *plh = nullptr;
        require_ok(pnh, amigo_planner_create(&p_, grav_, bvh_, &plh), "amigo_planner_create");
        planner_.reset(plh);
        // orbit model for the predicted path (same field and spin)
        orbit_ = amigo_orbit_params_default();
        orbit_.field = amigo_polygrav_field(grav_);
        require_ok(pnh, amigo_orbit_spin_from_period(p_.period_s, orbit_.omega_AN_A_radps), "amigo_orbit_spin_from_period");
        require_ok(pnh, amigo_polygrav_com(grav_, orbit_.r_CO_A_m), "amigo_polygrav_com");

        diag_.init(nh, "amigo_hop_planner " + robot_, robot_);
        diag_.note("body", body_);
        pub_plan_ = nh.advertise<amigo_msgs::HopPlan>("hop_plan", 1, true);
        pub_path_ = nh.advertise<nav_msgs::Path>("planned_path", 1, true);
        srv_ = nh.advertiseService("plan_hop", &HopPlannerShim::on_plan, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) {
            diag_.publish(ros::Time::now());
        });
    }

    ~HopPlannerShim() {
        planner_.reset();
        amigo_bvh_destroy(bvh_);
        amigo_polygrav_destroy(grav_);
        if (shape_loaded_) amigo_shape_free(&shape_);
    }

private:
    static void optional(const ros::NodeHandle &nh, const std::string &key, double &v) {
        if (nh.hasParam(key)) v = param_double(nh, key);
    }

    void load_world(const ros::NodeHandle &pnh) {
        body_info_ = amigo_body_find(body_.c_str());
        if (!body_info_) fatal(pnh, "unknown body '" + body_ + "' (bodies.h)");
        amigo_errbuf eb{};
        require_ok(pnh, amigo_body_load_shape(body_info_, nullptr, &shape_, &eb), std::string("amigo_body_load_shape: ") + eb.msg);
        shape_loaded_ = true;
        double rho = 0;
        require_ok(pnh, amigo_polygrav_density_for_gm(&shape_, body_info_->gm_m3s2, &rho), "amigo_polygrav_density_for_gm");
        require_ok(pnh, amigo_polygrav_create(&shape_, rho, &grav_), "amigo_polygrav_create");
        require_ok(pnh, amigo_bvh_create(&shape_, &bvh_), "amigo_bvh_create");
    }

    static geometry_msgs::Point pt(const double a[3]) {
        geometry_msgs::Point p;
        p.x = a[0]; p.y = a[1]; p.z = a[2];
        return p;
    }
    static geometry_msgs::Vector3 vec(const double a[3]) {
        geometry_msgs::Vector3 v;
        v.x = a[0]; v.y = a[1]; v.z = a[2];
        return v;
    }

    bool fail(amigo_msgs::PlanHop::Response &res, amigo_status s, const std::string &why) {
        diag_.core_error("plan", s);
        ROS_ERROR_THROTTLE(5.0, "hop_planner %s: %s", robot_.c_str(), why.c_str());
        res.ok = false;
        res.error = why;
        return true;  // the service call itself succeeded; nothing is published
    }

    bool on_plan(amigo_msgs::PlanHop::Request &req, amigo_msgs::PlanHop::Response &res) {
        diag_.inc("requests");
        std::vector<double> pts;
        auto add = [&pts](const geometry_msgs::Point &p) { pts.push_back(p.x); pts.push_back(p.y); pts.push_back(p.z); };
        add(req.from_m);
        for (const auto &v : req.via_m) add(v);
        add(req.to_m);
        const size_t n = pts.size() / 3;
        std::vector<double> projected(pts.size());
        std::vector<amigo_planner_hop> legs(4 * n + 16);
        size_t n_legs = 0;
        int failed = -1;
        const auto w0 = std::chrono::steady_clock::now();
        const amigo_status s = amigo_planner_route(planner_.get(), n, pts.data(), req.tof_s, projected.data(), legs.size(),
                                                   legs.data(), &n_legs, &failed);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        if (s < 0)
            return fail(res, s, std::string(amigo_status_str(s)) + (failed >= 0 ? " (leg " + std::to_string(failed) + ")" : ""));
        const ros::Time stamp = ros::Time::now();
        amigo_msgs::HopPlan plan;
        plan.header.stamp = stamp;
        plan.header.frame_id = "asteroid_fixed";
        plan.robot = robot_;
        plan.plan_wall_s = wall;
        nav_msgs::Path path;
        path.header = plan.header;
        for (size_t i = 0; i < n_legs; ++i) {
            const amigo_planner_hop &h = legs[i];
            amigo_msgs::HopLeg l;
            l.launch_m = pt(h.launch_A_m);
            l.target_m = pt(h.target_A_m);
            l.burn_dir = vec(h.burn_dir_A);
            l.burn_s = h.burn_s;
            l.burn_end_position_m = pt(h.burn_end_r_A_m);
            l.burn_end_velocity_mps = vec(h.burn_end_v_A_mps);
            l.tof_s = h.tof_s;
            l.landing_m = pt(h.landing_A_m);
            l.landing_error_m = h.landing_error_m;
            l.dv_mps = h.dv_mps;
            l.propellant_kg = h.propellant_kg;
            plan.legs.push_back(l);
            plan.total_dv_mps += h.dv_mps;
            plan.total_propellant_kg += h.propellant_kg;
            const amigo_status sp = append_path(h, stamp, path);
            if (sp < 0) return fail(res, sp, std::string("predicted path: ") + amigo_status_str(sp));
        }
        res.ok = true;
        res.plan = plan;
        pub_plan_.publish(plan);
        pub_path_.publish(path);
        diag_.inc("plans");
        return true;
    }

    // Path of one leg: the launch point, the burn end (the burn drawn as a straight segment: the robot
    // moves metres at constant thrust direction), then the exact coast (orbit.h) sampled to the landing.
    amigo_status append_path(const amigo_planner_hop &h, const ros::Time &stamp, nav_msgs::Path &path) {
        auto push = [&](const double r[3], double t) {
            geometry_msgs::PoseStamped ps;
            ps.header.frame_id = "asteroid_fixed";
            ps.header.stamp = stamp + ros::Duration(t);
            ps.pose.position = pt(r);
            ps.pose.orientation.w = 1.0;
            path.poses.push_back(ps);
        };
        const double t_launch = path.poses.empty() ? 0.0 : (path.poses.back().header.stamp - stamp).toSec();
        push(h.launch_A_m, t_launch);
        push(h.burn_end_r_A_m, t_launch + h.burn_s);
        amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
        amigo_orbit_prop *pr = nullptr;
        amigo_status s = amigo_orbit_prop_create(&orbit_, &o, &pr);
        if (s < 0) return s;
        s = amigo_orbit_prop_reset(pr, 0.0, h.burn_end_r_A_m, h.burn_end_v_A_mps);
        for (int k = 1; s >= 0 && k <= path_samples_; ++k) {
            double t = 0, r[3], v[3];
            s = amigo_orbit_prop_advance(pr, h.tof_s * k / path_samples_, &t, r, v, nullptr);
            if (s >= 0) push(r, t_launch + h.burn_s + t);
        }
        amigo_orbit_prop_destroy(pr);
        return s < 0 ? s : AMIGO_OK;
    }

    struct PlannerDel {
        void operator()(amigo_planner *p) const { amigo_planner_destroy(p); }
    };
    std::string robot_, body_;
    int path_samples_ = 0;
    const amigo_body_info *body_info_ = nullptr;
    amigo_shape shape_{};
    bool shape_loaded_ = false;
    amigo_polygrav *grav_ = nullptr;
    amigo_bvh *bvh_ = nullptr;
    amigo_planner_params p_{};
    std::unique_ptr<amigo_planner, PlannerDel> planner_;
    amigo_orbit_params orbit_{};
    Diagnostics diag_;
    ros::Publisher pub_plan_, pub_path_;
    ros::ServiceServer srv_;
    ros::Timer diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::HopPlannerShim, "hop_planner")
