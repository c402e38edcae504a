// Helpers shared by every AMIGO roscpp shim (amigo_dynamics, amigo_gnc): required parameters with no
// silent defaults, a fatal-error type that main() turns into a non-zero exit before anything is
// advertised, stale-input bookkeeping and /diagnostics counters (GUIDE.md section 4). Header-only.
#ifndef AMIGO_ROS_SHIM_UTIL_H
#define AMIGO_ROS_SHIM_UTIL_H

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

extern "C" {
#include "amigo_dynamics/status.h"
}

namespace amigo_ros {

/** Thrown by a shim constructor on a missing/invalid parameter (after ROS_FATAL); main() returns 1. */
struct FatalError : std::runtime_error {
    explicit FatalError(const std::string &m) : std::runtime_error(m) {}
};

[[noreturn]] inline void fatal(const ros::NodeHandle &nh, const std::string &msg) {
    ROS_FATAL("%s: %s", nh.getNamespace().c_str(), msg.c_str());
    throw FatalError(msg);
}

/** Required finite double. */
inline double param_double(const ros::NodeHandle &pnh, const std::string &key) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam(key, v)) fatal(pnh, "required parameter '" + pnh.resolveName(key) + "' is missing");
    double d;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) d = static_cast<double>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) d = static_cast<int>(v);
    else fatal(pnh, "parameter '" + pnh.resolveName(key) + "' must be a number");
    if (!std::isfinite(d)) fatal(pnh, "parameter '" + pnh.resolveName(key) + "' is not finite");
    return d;
}

/** Required finite double > 0. */
inline double param_positive(const ros::NodeHandle &pnh, const std::string &key) {
    const double d = param_double(pnh, key);
    if (!(d > 0.0)) fatal(pnh, "parameter '" + pnh.resolveName(key) + "' must be > 0");
    return d;
}

/** Required list of exactly n finite numbers. */
inline void param_vec(const ros::NodeHandle &pnh, const std::string &key, size_t n, double *out) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam(key, v)) fatal(pnh, "required parameter '" + pnh.resolveName(key) + "' is missing");
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || static_cast<size_t>(v.size()) != n)
        fatal(pnh, "parameter '" + pnh.resolveName(key) + "' must be a list of " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i) {
        XmlRpc::XmlRpcValue &e = v[static_cast<int>(i)];
        double d;
        if (e.getType() == XmlRpc::XmlRpcValue::TypeDouble) d = static_cast<double>(e);
        else if (e.getType() == XmlRpc::XmlRpcValue::TypeInt) d = static_cast<int>(e);
        else fatal(pnh, "parameter '" + pnh.resolveName(key) + "' must contain numbers only");
        if (!std::isfinite(d)) fatal(pnh, "parameter '" + pnh.resolveName(key) + "' contains a non-finite value");
        out[i] = d;
    }
}

/** Required string (non-empty). */
inline std::string param_string(const ros::NodeHandle &pnh, const std::string &key) {
    std::string s;
    if (!pnh.getParam(key, s) || s.empty())
        fatal(pnh, "required parameter '" + pnh.resolveName(key) + "' is missing or not a non-empty string");
    return s;
}

/** Required int within [lo, hi]. */
inline int param_int(const ros::NodeHandle &pnh, const std::string &key, int lo, int hi) {
    int i;
    if (!pnh.getParam(key, i)) fatal(pnh, "required parameter '" + pnh.resolveName(key) + "' is missing or not an int");
    if (i < lo || i > hi)
        fatal(pnh, "parameter '" + pnh.resolveName(key) + "' must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
    return i;
}

/** A validation status of a core's _params_validate: fatal unless OK. */
inline void require_ok(const ros::NodeHandle &pnh, amigo_status s, const std::string &what) {
    if (s != AMIGO_OK) fatal(pnh, what + " rejected the parameters: " + amigo_status_str(s));
}

/** Latest value of an input with its stamp (the time it was received, in the node's clock). */
template <class T>
struct Latest {
    T value{};
    ros::Time stamp;  // zero until received
    bool valid = false;
    void set(const T &v, const ros::Time &t) { value = v; stamp = t; valid = true; }
    bool fresh(const ros::Time &now, double timeout_s) const {
        return valid && (now - stamp).toSec() <= timeout_s && (now - stamp).toSec() >= -timeout_s;
    }
};

/** Named counters published on /diagnostics (ERROR level when any counter named err_* or rejected_* > 0). */
class Diagnostics {
public:
    Diagnostics() = default;
    void init(ros::NodeHandle &nh, const std::string &name, const std::string &hardware_id) {
        name_ = name;
        hw_ = hardware_id;
        pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    }
    void inc(const std::string &key, long n = 1) { counts_[key] += n; }
    void set(const std::string &key, long v) { counts_[key] = v; }
    void note(const std::string &key, const std::string &v) { notes_[key] = v; }
    long get(const std::string &key) const {
        auto it = counts_.find(key);
        return it == counts_.end() ? 0 : it->second;
    }
    /** Count a negative core status under err_<status words>. */
    void core_error(const std::string &where, amigo_status s) { inc("err_" + where + ": " + amigo_status_str(s)); }
    diagnostic_msgs::DiagnosticStatus status() const {
        diagnostic_msgs::DiagnosticStatus st;
        st.name = name_;
        st.hardware_id = hw_;
        st.level = diagnostic_msgs::DiagnosticStatus::OK;
        st.message = "ok";
        for (const auto &kv : counts_) {
            if (kv.second > 0 && (kv.first.rfind("err_", 0) == 0 || kv.first.rfind("rejected_", 0) == 0)) {
                st.level = diagnostic_msgs::DiagnosticStatus::WARN;
                st.message = "inputs rejected or core errors (see values)";
            }
            diagnostic_msgs::KeyValue kvm;
            kvm.key = kv.first;
            kvm.value = std::to_string(kv.second);
            st.values.push_back(kvm);
        }
        for (const auto &kv : notes_) {
            diagnostic_msgs::KeyValue kvm;
            kvm.key = kv.first;
            kvm.value = kv.second;
            st.values.push_back(kvm);
        }
        return st;
    }
    void publish(const ros::Time &stamp) {
        diagnostic_msgs::DiagnosticArray a;
        a.header.stamp = stamp;
        a.status.push_back(status());
        pub_.publish(a);
    }

private:
    std::string name_, hw_;
    ros::Publisher pub_;
    std::map<std::string, long> counts_;
    std::map<std::string, std::string> notes_;
};

/** Robot namespace of a node handle: "/amigo_1" -> "amigo_1" (the TF prefix, no leading slash). */
inline std::string robot_name_of(const ros::NodeHandle &nh) {
    std::string ns = nh.getNamespace();
    while (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
    return ns;
}

}  // namespace amigo_ros

#define AMIGO_ROS_MAIN(ShimClass, node_name)                  \
    int main(int argc, char **argv) {                         \
        ros::init(argc, argv, node_name);                     \
        ros::NodeHandle nh, pnh("~");                         \
        try {                                                 \
            ShimClass shim(nh, pnh);                          \
            ros::spin();                                      \
        } catch (const amigo_ros::FatalError &) {             \
            return 1;                                         \
        }                                                     \
        return 0;                                             \
    }

#endif  // AMIGO_ROS_SHIM_UTIL_H
