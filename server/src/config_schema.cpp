#include "config_schema.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "hilbench/controller/axes.hpp"

namespace hilbench::server::schema {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    std::ostringstream s;
    s << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    return s.str();
  }
};

constexpr Range positive(double hi) { return {0.0, hi, true, false}; }
constexpr Range non_negative(double hi) { return {0.0, hi, false, false}; }
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range open(double lo, double hi) { return {lo, hi, true, true}; }

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

double parse_number(const ConfigEntry& entry, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(entry, key, "expected a number");
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    fail(entry, key, "expected a number, got '" + node.Scalar() + "'");
  }
  return value;
}

double checked_number(const ConfigEntry& entry, const YAML::Node& node, const std::string& key,
                      const Range& range) {
  const double value = parse_number(entry, node, key);
  if (!range.contains(value)) {
    fail(entry, key, "must be in " + range.text() + ", got " + node.Scalar());
  }
  return value;
}

using NumberRef = std::function<double&(BenchConfig&)>;
using VectorRef = std::function<Eigen::Vector3d&(BenchConfig&)>;

Field number(std::string key, Range range, std::string description, NumberRef ref) {
  Field f;
  f.type_text = "number in " + range.text();
  f.description = std::move(description);
  f.apply = [key, range, ref](BenchConfig& c, const ConfigEntry& e) {
    ref(c) = checked_number(e, e.value, key, range);
  };
  f.show = [ref](const BenchConfig& c) { return format_number(ref(const_cast<BenchConfig&>(c))); };
  f.key = std::move(key);
  return f;
}

Field vector3(std::string key, Range range, std::string description, VectorRef ref) {
  Field f;
  f.type_text = "list of 3 numbers in " + range.text();
  f.description = std::move(description);
  f.apply = [key, range, ref](BenchConfig& c, const ConfigEntry& e) {
    if (!e.value.IsSequence() || e.value.size() != 3) {
      fail(e, key, "expected a list of 3 numbers, e.g. [1.0, 2.0, 3.0]");
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = checked_number(e, e.value[i], key, range);
    ref(c) = v;
  };
  f.show = [ref](const BenchConfig& c) {
    const Eigen::Vector3d& v = ref(const_cast<BenchConfig&>(c));
    std::ostringstream text;  // (not operator+: GCC 12 -Wrestrict false positive at -O3)
    text.precision(10);
    text << '[' << v[0] << ", " << v[1] << ", " << v[2] << ']';
    return text.str();
  };
  f.key = std::move(key);
  return f;
}

Field integer(std::string key, long lo, long hi, std::string description,
              std::function<void(BenchConfig&, long)> set,
              std::function<long(const BenchConfig&)> get) {
  Field f;
  f.type_text = "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  f.description = std::move(description);
  f.apply = [key, lo, hi, set](BenchConfig& c, const ConfigEntry& e) {
    long value = 0;
    if (!e.value.IsScalar() || !YAML::convert<long>::decode(e.value, value)) {
      fail(e, key,
           "expected an integer, got '" + (e.value.IsScalar() ? e.value.Scalar() : "") + "'");
    }
    if (value < lo || value > hi) {
      fail(e, key,
           "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               e.value.Scalar());
    }
    set(c, value);
  };
  f.show = [get](const BenchConfig& c) { return std::to_string(get(c)); };
  f.key = std::move(key);
  return f;
}

Field boolean(std::string key, std::string description, std::function<bool&(BenchConfig&)> ref) {
  Field f;
  f.type_text = "true or false";
  f.description = std::move(description);
  f.apply = [key, ref](BenchConfig& c, const ConfigEntry& e) {
    bool value = false;
    if (!e.value.IsScalar() || !YAML::convert<bool>::decode(e.value, value)) {
      fail(e, key,
           "expected true or false, got '" + (e.value.IsScalar() ? e.value.Scalar() : "") + "'");
    }
    ref(c) = value;
  };
  f.show = [ref](const BenchConfig& c) {
    return std::string(ref(const_cast<BenchConfig&>(c)) ? "true" : "false");
  };
  f.key = std::move(key);
  return f;
}

/// A string. `problem` says what is wrong with a value, or returns "" when it is fine.
Field text(std::string key, std::string type_text, std::string description,
           std::function<std::string&(BenchConfig&)> ref,
           std::function<std::string(const std::string&)> problem) {
  Field f;
  f.type_text = std::move(type_text);
  f.description = std::move(description);
  f.apply = [key, ref, problem](BenchConfig& c, const ConfigEntry& e) {
    // (a null value, "key:" with nothing after it, is not a scalar)
    if (!e.value.IsScalar()) fail(e, key, "expected a string");
    const std::string what = problem(e.value.Scalar());
    if (!what.empty()) fail(e, key, what + ", got '" + e.value.Scalar() + "'");
    ref(c) = e.value.Scalar();
  };
  f.show = [ref](const BenchConfig& c) { return ref(const_cast<BenchConfig&>(c)); };
  f.key = std::move(key);
  return f;
}

std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

/// dds.bench_id: it names the bench in DDS topics and keys, so it stays a plain identifier.
std::string bench_id_problem(const std::string& value) {
  constexpr std::size_t kMaxLength = 31;
  if (value.empty() || value.size() > kMaxLength) return "must be 1 to 31 characters";
  for (const char ch : value) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    if (!ok) return "may only hold the characters A-Z a-z 0-9 _ -";
  }
  return "";
}

template <typename E>
Field choice(std::string key, std::vector<std::pair<std::string, E>> names, std::string description,
             std::function<E&(BenchConfig&)> ref) {
  Field f;
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : "|") + name;
  f.type_text = "one of " + list;
  f.description = std::move(description);
  f.apply = [key, names, list, ref](BenchConfig& c, const ConfigEntry& e) {
    if (e.value.IsScalar()) {
      for (const auto& [name, value] : names) {
        if (e.value.Scalar() == name) {
          ref(c) = value;
          return;
        }
      }
    }
    fail(
        e, key,
        "expected one of " + list + ", got '" + (e.value.IsScalar() ? e.value.Scalar() : "") + "'");
  };
  f.show = [names, ref](const BenchConfig& c) {
    const E current = ref(const_cast<BenchConfig&>(c));
    for (const auto& [name, value] : names) {
      if (value == current) return name;
    }
    return std::string("?");
  };
  f.key = std::move(key);
  return f;
}

// Body-order vectors (inertia, drag) are listed [x y z]; per-axis controller values by name.
std::vector<Field> make_fields() {
  using controller::kAxisNames;
  std::vector<Field> f;
  // --- vehicle ---------------------------------------------------------------------------
  f.push_back(number("vehicle.mass_kg", positive(1000), "vehicle mass",
                     [](BenchConfig& c) -> double& { return c.vehicle.mass_kg; }));
  f.push_back(
      vector3("vehicle.inertia_kg_m2", positive(100), "principal inertia Jxx Jyy Jzz (body x y z)",
              [](BenchConfig& c) -> Eigen::Vector3d& { return c.vehicle.inertia_diag_kg_m2; }));
  f.push_back(number("vehicle.arm_length_m", positive(10), "rotor distance from the centre",
                     [](BenchConfig& c) -> double& { return c.vehicle.arm_length_m; }));
  f.push_back(number(
      "vehicle.rotor.thrust_coefficient_n_per_rad2_s2", positive(1), "k_f in T = k_f w^2",
      [](BenchConfig& c) -> double& { return c.vehicle.rotor.thrust_coefficient_n_per_rad2_s2; }));
  f.push_back(number(
      "vehicle.rotor.drag_coefficient_nm_per_rad2_s2", positive(1), "k_m in Q = k_m w^2",
      [](BenchConfig& c) -> double& { return c.vehicle.rotor.drag_coefficient_nm_per_rad2_s2; }));
  f.push_back(number("vehicle.rotor.max_speed_rad_s", positive(1e5),
                     "rotor speed at ESC command 8191",
                     [](BenchConfig& c) -> double& { return c.vehicle.rotor.max_speed_rad_s; }));
  f.push_back(
      number("vehicle.rotor.motor_time_constant_s", positive(10), "first-order motor lag",
             [](BenchConfig& c) -> double& { return c.vehicle.rotor.motor_time_constant_s; }));
  f.push_back(number("vehicle.rotor.inertia_kg_m2", non_negative(1),
                     "rotor inertia about its axis (gyroscopic term)",
                     [](BenchConfig& c) -> double& { return c.vehicle.rotor.inertia_kg_m2; }));
  f.push_back(
      vector3("vehicle.linear_drag_n_per_m_s", non_negative(1000),
              "linear drag on air-relative velocity, body x y z",
              [](BenchConfig& c) -> Eigen::Vector3d& { return c.vehicle.linear_drag_n_per_m_s; }));
  f.push_back(number("vehicle.gravity_m_s2", positive(100), "gravitational acceleration",
                     [](BenchConfig& c) -> double& { return c.vehicle.gravity_m_s2; }));
  for (int i = 0; i < 3; ++i) {
    f.push_back(
        number("vehicle.torque_per_unit_nm." + std::string(kAxisNames[i]), positive(1000),
               "power-distribution scale a_i2: body torque per unit of the controller's u_i",
               [i](BenchConfig& c) -> double& { return c.torque_per_unit_nm[i]; }));
  }
  // --- controller ------------------------------------------------------------------------
  f.push_back(choice<controller::ControlMode>(
      "controller.mode",
      {{"lqr", controller::ControlMode::kLqr}, {"lqr_rc", controller::ControlMode::kLqrRobust}},
      "LQR only, or LQR plus the robust compensator (eq. 4-8)",
      [](BenchConfig& c) -> controller::ControlMode& { return c.attitude.mode; }));
  f.push_back(number("controller.rate_hz", closed(50, 2000), "attitude loop rate",
                     [](BenchConfig& c) -> double& { return c.attitude.rate_hz; }));
  f.push_back(choice<controller::Discretization>(
      "controller.discretization",
      {{"euler", controller::Discretization::kForwardEuler},
       {"zoh", controller::Discretization::kZeroOrderHold},
       {"tustin", controller::Discretization::kTustin}},
      "how the compensator and the error integral are discretized",
      [](BenchConfig& c) -> controller::Discretization& { return c.attitude.discretization; }));
  f.push_back(choice<FeedbackMode>(
      "controller.feedback",
      {{"estimator", FeedbackMode::kEstimator}, {"true_state", FeedbackMode::kTrueState}},
      "estimator (bench) or true_state (paper reproduction only: perfect state knowledge)",
      [](BenchConfig& c) -> FeedbackMode& { return c.feedback; }));
  for (int i = 0; i < 3; ++i) {
    const std::string axis(kAxisNames[i]);
    f.push_back(number("controller.nominal_effectiveness." + axis, positive(1e4),
                       "aN_i: nominal angular acceleration per unit u_i [rad/s^2]",
                       [i](BenchConfig& c) -> double& { return c.attitude.a_nominal[i]; }));
    f.push_back(vector3(
        "controller.lqr." + axis + ".q_diag", non_negative(1e12), "diagonal of Q_i (e1, e2, e3)",
        [i](BenchConfig& c) -> Eigen::Vector3d& { return c.attitude.lqr[i].q_diag; }));
    f.push_back(number("controller.lqr." + axis + ".pi", positive(1e12), "input weight pi_i",
                       [i](BenchConfig& c) -> double& { return c.attitude.lqr[i].pi; }));
    f.push_back(number("controller.compensator." + axis + ".f_l_rad_s", positive(1e6),
                       "robust filter fast pole f_l",
                       [i](BenchConfig& c) -> double& { return c.attitude.f_l_rad_s[i]; }));
    f.push_back(number("controller.compensator." + axis + ".f_s_rad_s", positive(1e6),
                       "robust filter slow pole f_s",
                       [i](BenchConfig& c) -> double& { return c.attitude.f_s_rad_s[i]; }));
  }
  f.push_back(number("controller.estimator.proportional_gain", non_negative(1e3),
                     "Mahony k_p [1/s]",
                     [](BenchConfig& c) -> double& { return c.estimator.proportional_gain; }));
  f.push_back(number("controller.estimator.integral_gain", non_negative(1e3),
                     "Mahony k_i (gyro bias) [1/s^2]",
                     [](BenchConfig& c) -> double& { return c.estimator.integral_gain; }));
  f.push_back(number("controller.estimator.accel_weight", non_negative(100),
                     "weight of the accelerometer correction",
                     [](BenchConfig& c) -> double& { return c.estimator.accel_weight; }));
  f.push_back(number("controller.estimator.mag_weight", non_negative(100),
                     "weight of the magnetometer (yaw) correction",
                     [](BenchConfig& c) -> double& { return c.estimator.mag_weight; }));
  f.push_back(number("controller.estimator.drag_velocity_gain_1_s", non_negative(100),
                     "drag aiding: velocity observer gain a [1/s], 0 = quasi-static accelerometer",
                     [](BenchConfig& c) -> double& { return c.estimator.drag_velocity_gain_1_s; }));
  f.push_back(number("controller.estimator.drag_tilt_weight", non_negative(100),
                     "drag aiding: weight k_d of the drag-aided tilt correction",
                     [](BenchConfig& c) -> double& { return c.estimator.drag_tilt_weight; }));
  f.push_back(boolean("controller.estimator.mean_rate_over_period",
                      "hand the controller the mean body rate over its period, not the last sample",
                      [](BenchConfig& c) -> bool& { return c.estimator.mean_rate_over_period; }));
  f.push_back(number("controller.estimator.accel_gate_fraction", non_negative(10),
                     "ignore the accelerometer when | |a| - g | exceeds this fraction of g",
                     [](BenchConfig& c) -> double& { return c.estimator.accel_gate_fraction; }));
  f.push_back(
      number("controller.altitude_hold.proportional_gain_1_s2", non_negative(1e3), "altitude k_p",
             [](BenchConfig& c) -> double& { return c.altitude_hold.proportional_gain_1_s2; }));
  f.push_back(
      number("controller.altitude_hold.derivative_gain_1_s", non_negative(1e3), "altitude k_d",
             [](BenchConfig& c) -> double& { return c.altitude_hold.derivative_gain_1_s; }));
  f.push_back(number("controller.altitude_hold.integral_gain_1_s3", non_negative(1e3),
                     "altitude k_i",
                     [](BenchConfig& c) -> double& { return c.altitude_hold.integral_gain_1_s3; }));
  // --- bench -----------------------------------------------------------------------------
  f.push_back(number("bench.physics_rate_hz", closed(100, 100000), "RK4 step rate of the plant",
                     [](BenchConfig& c) -> double& { return c.physics_rate_hz; }));
  f.push_back(number("bench.duration_s", positive(86400), "simulated time per run",
                     [](BenchConfig& c) -> double& { return c.duration_s; }));
  f.push_back(number("bench.settle_time_s", non_negative(86400), "metrics ignore t < settle_time_s",
                     [](BenchConfig& c) -> double& { return c.settle_time_s; }));
  f.push_back(integer(
      "bench.seed", 0, std::numeric_limits<long>::max(), "seed of every random process of a run",
      [](BenchConfig& c, long v) { c.seed = static_cast<std::uint64_t>(v); },
      [](const BenchConfig& c) { return static_cast<long>(c.seed); }));
  f.push_back(choice<StartMode>("bench.start",
                                {{"hover", StartMode::kHover}, {"ground", StartMode::kGround}},
                                "start in hover at start_altitude_m, or at rest on the ground",
                                [](BenchConfig& c) -> StartMode& { return c.start; }));
  f.push_back(number("bench.start_altitude_m", non_negative(1e4), "altitude of a hover start",
                     [](BenchConfig& c) -> double& { return c.start_altitude_m; }));
  f.push_back(vector3("bench.initial_euler_deg", closed(-80, 80),
                      "initial [pitch, roll, yaw] of a hover start",
                      [](BenchConfig& c) -> Eigen::Vector3d& { return c.initial_euler_deg; }));
  f.push_back(number("bench.log_rate_hz", positive(1e5), "rate of the CSV time series",
                     [](BenchConfig& c) -> double& { return c.log_rate_hz; }));
  f.push_back(integer(
      "bench.actuation_delay_samples", 0, 10, "controller periods between command and actuation",
      [](BenchConfig& c, long v) { c.actuation_delay_samples = static_cast<int>(v); },
      [](const BenchConfig& c) { return static_cast<long>(c.actuation_delay_samples); }));
  // --- sensors ---------------------------------------------------------------------------
  f.push_back(number("sensors.imu.rate_hz", positive(1e5), "IMU sample (and estimator) rate",
                     [](BenchConfig& c) -> double& { return c.imu.rate_hz; }));
  struct InertialKeys {
    const char* name;
    const char* unit;
    plant::InertialAxisParams plant::ImuParams::*member;
  };
  for (const InertialKeys& s : {InertialKeys{"gyro", "rad_s", &plant::ImuParams::gyro},
                                InertialKeys{"accel", "m_s2", &plant::ImuParams::accel}}) {
    const std::string p = std::string("sensors.imu.") + s.name + ".";
    const std::string u = s.unit;
    const auto m = s.member;
    f.push_back(
        number(p + "noise_density_" + u + "_sqrt_hz", non_negative(10), "white noise density",
               [m](BenchConfig& c) -> double& { return (c.imu.*m).noise_density_per_sqrt_hz; }));
    f.push_back(
        vector3(p + "bias_" + u, closed(-100, 100), "turn-on bias, body x y z",
                [m](BenchConfig& c) -> Eigen::Vector3d& { return (c.imu.*m).initial_bias; }));
    f.push_back(
        number(p + "bias_random_walk_" + u + "_sqrt_s", non_negative(10), "bias random walk",
               [m](BenchConfig& c) -> double& { return (c.imu.*m).bias_random_walk_per_sqrt_s; }));
    f.push_back(
        vector3(p + "scale_error", closed(-0.5, 0.5), "scale-factor error (fraction), body x y z",
                [m](BenchConfig& c) -> Eigen::Vector3d& { return (c.imu.*m).scale_error; }));
    f.push_back(number(p + "full_scale_" + u, positive(1e6), "saturation, +/-",
                       [m](BenchConfig& c) -> double& { return (c.imu.*m).full_scale; }));
    f.push_back(number(p + "lsb_" + u, non_negative(10), "quantization step (0: none)",
                       [m](BenchConfig& c) -> double& { return (c.imu.*m).lsb; }));
  }
  f.push_back(number("sensors.mag.rate_hz", positive(1e4), "magnetometer sample rate",
                     [](BenchConfig& c) -> double& { return c.mag.rate_hz; }));
  f.push_back(vector3("sensors.mag.field_ned_gauss", closed(-2, 2), "Earth field, north east down",
                      [](BenchConfig& c) -> Eigen::Vector3d& { return c.mag.field_ned_gauss; }));
  f.push_back(vector3("sensors.mag.hard_iron_gauss", closed(-2, 2), "hard-iron offset, body x y z",
                      [](BenchConfig& c) -> Eigen::Vector3d& { return c.mag.hard_iron_gauss; }));
  f.push_back(number("sensors.mag.noise_std_gauss", non_negative(1), "white noise per sample",
                     [](BenchConfig& c) -> double& { return c.mag.noise_std_gauss; }));
  // --- disturbances, perturbations, references ---------------------------------------------
  for (int i = 0; i < 3; ++i) {
    const std::string axis(kAxisNames[i]);
    f.push_back(
        number("disturbance.sine." + axis + ".amplitude_rad_s2", closed(-1e4, 1e4),
               "w_i = amplitude sin(frequency t + phase), angular acceleration",
               [i](BenchConfig& c) -> double& { return c.disturbance.sine_amplitude_rad_s2[i]; }));
    f.push_back(
        number("disturbance.sine." + axis + ".frequency_rad_s", non_negative(1e4), "",
               [i](BenchConfig& c) -> double& { return c.disturbance.sine_frequency_rad_s[i]; }));
    f.push_back(number("disturbance.sine." + axis + ".phase_rad", closed(-10, 10), "",
                       [i](BenchConfig& c) -> double& { return c.disturbance.sine_phase_rad[i]; }));
    f.push_back(
        number("disturbance.step." + axis + ".magnitude_rad_s2", closed(-1e4, 1e4),
               "step of angular acceleration from time_s on",
               [i](BenchConfig& c) -> double& { return c.disturbance.step_magnitude_rad_s2[i]; }));
    f.push_back(number("disturbance.step." + axis + ".time_s", non_negative(86400), "",
                       [i](BenchConfig& c) -> double& { return c.disturbance.step_time_s[i]; }));
  }
  f.push_back(
      vector3("disturbance.wind.mean_ned_m_s", closed(-100, 100), "mean wind, north east down",
              [](BenchConfig& c) -> Eigen::Vector3d& { return c.disturbance.wind_mean_ned_m_s; }));
  f.push_back(number("disturbance.wind.gust_std_m_s", non_negative(100),
                     "gust standard deviation per axis",
                     [](BenchConfig& c) -> double& { return c.disturbance.gust_std_m_s; }));
  f.push_back(number("disturbance.wind.gust_time_constant_s", positive(1e4),
                     "gust correlation time",
                     [](BenchConfig& c) -> double& { return c.disturbance.gust_time_constant_s; }));
  for (int i = 0; i < 3; ++i) {
    f.push_back(
        number("perturbation.effectiveness_delta." + std::string(kAxisNames[i]), open(-1, 1),
               "a_i = aN_i (1 + delta_i): rotor torque on this axis scaled by 1 + delta",
               [i](BenchConfig& c) -> double& { return c.perturbation.effectiveness_delta[i]; }));
  }
  f.push_back(number("perturbation.inertia_scale", positive(100), "true inertia / nominal",
                     [](BenchConfig& c) -> double& { return c.perturbation.inertia_scale; }));
  f.push_back(number("perturbation.mass_scale", positive(100), "true mass / nominal",
                     [](BenchConfig& c) -> double& { return c.perturbation.mass_scale; }));
  f.push_back(
      number("perturbation.thrust_coefficient_scale", positive(100), "true k_f / nominal",
             [](BenchConfig& c) -> double& { return c.perturbation.thrust_coefficient_scale; }));
  f.push_back(
      number("perturbation.drag_coefficient_scale", positive(100), "true k_m / nominal",
             [](BenchConfig& c) -> double& { return c.perturbation.drag_coefficient_scale; }));
  for (int i = 0; i < 3; ++i) {
    const std::string p = "reference." + std::string(kAxisNames[i]) + ".";
    f.push_back(number(p + "offset_deg", closed(-180, 180),
                       "r = offset + step + amplitude sin(frequency t + phase)",
                       [i](BenchConfig& c) -> double& { return c.reference[i].offset_deg; }));
    f.push_back(number(p + "amplitude_deg", closed(-90, 90), "",
                       [i](BenchConfig& c) -> double& { return c.reference[i].amplitude_deg; }));
    f.push_back(number(p + "frequency_rad_s", non_negative(1e3), "",
                       [i](BenchConfig& c) -> double& { return c.reference[i].frequency_rad_s; }));
    f.push_back(number(p + "phase_rad", closed(-10, 10), "",
                       [i](BenchConfig& c) -> double& { return c.reference[i].phase_rad; }));
    f.push_back(number(p + "step_deg", closed(-90, 90), "added from step_time_s on",
                       [i](BenchConfig& c) -> double& { return c.reference[i].step_deg; }));
    f.push_back(number(p + "step_time_s", non_negative(86400), "",
                       [i](BenchConfig& c) -> double& { return c.reference[i].step_time_s; }));
  }
  f.push_back(number("reference.altitude_m", non_negative(1e4), "altitude the thrust channel holds",
                     [](BenchConfig& c) -> double& { return c.altitude_reference_m; }));

  // --- DroneCAN (config/can.yaml) ----------------------------------------------------------
  f.push_back(choice<LockstepLink>(
      "can.link", {{"dronecan", LockstepLink::kDronecan}, {"direct", LockstepLink::kDirect}},
      "hilbench sim: plant and flight controller talk DroneCAN on the in-process bus, or "
      "directly (for comparison)",
      [](BenchConfig& c) -> LockstepLink& { return c.can.link; }));
  f.push_back(boolean("can.fd", "CAN FD frames (64 bytes, no tail array optimization)",
                      [](BenchConfig& c) -> bool& { return c.can.fd; }));
  f.push_back(boolean("can.latency_tag",
                      "hexa-fc sends hilbench.debug.LatencyTag after each RawCommand (the "
                      "bench's closed-loop latency measurement)",
                      [](BenchConfig& c) -> bool& { return c.can.latency_tag; }));
  f.push_back(boolean("can.attitude_estimate",
                      "hexa-fc sends hilbench.debug.AttitudeEstimate after each step (its "
                      "attitude estimate: the tracking error as the controller sees it)",
                      [](BenchConfig& c) -> bool& { return c.can.attitude_estimate; }));
  f.push_back(number("can.bitrate_bps", closed(10e3, 1e6),
                     "nominal bit rate of the bus the load is measured against (10 k .. 1 M)",
                     [](BenchConfig& c) -> double& { return c.can.bitrate_bps; }));
  f.push_back(number("can.data_bitrate_bps", closed(10e3, 8e6),
                     "CAN FD data-phase bit rate (bit-rate switch when above can.bitrate_bps)",
                     [](BenchConfig& c) -> double& { return c.can.data_bitrate_bps; }));
  f.push_back(choice<can::bus_model::Stuffing>(
      "can.load_stuffing",
      {{"none", can::bus_model::Stuffing::kNone},
       {"worst_case", can::bus_model::Stuffing::kWorstCase},
       {"exact", can::bus_model::Stuffing::kExact}},
      "stuff bits in the bus load: none (canbusload -i), worst_case (canbusload) or exact "
      "(canbusload -e)",
      [](BenchConfig& c) -> can::bus_model::Stuffing& { return c.can.load_stuffing; }));
  struct NodeKey {
    const char* name;
    int CanBenchConfig::*member;
    const char* description;
  };
  for (const NodeKey& n :
       {NodeKey{"flight_controller", &CanBenchConfig::fc_node_id, "flight controller node"},
        NodeKey{"esc_first", &CanBenchConfig::esc_first_node_id,
                "ESC k (k = 0..5) is node esc_first + k"},
        NodeKey{"imu", &CanBenchConfig::imu_node_id, "IMU node (ahrs.RawIMU)"},
        NodeKey{"magnetometer", &CanBenchConfig::mag_node_id,
                "magnetometer node (ahrs.MagneticFieldStrength2)"},
        NodeKey{"ahrs", &CanBenchConfig::ahrs_node_id,
                "true-state AHRS node (ahrs.Solution, controller.feedback true_state only)"},
        NodeKey{"rc_receiver", &CanBenchConfig::rc_node_id, "RC receiver node (rc.RCInput)"},
        NodeKey{"battery", &CanBenchConfig::battery_node_id,
                "battery monitor node (power.BatteryInfo)"}}) {
    const auto m = n.member;
    f.push_back(integer(
        std::string("can.node_id.") + n.name, 1, 127, n.description,
        [m](BenchConfig& c, long v) { c.can.*m = static_cast<int>(v); },
        [m](const BenchConfig& c) { return static_cast<long>(c.can.*m); }));
  }
  f.push_back(number("can.esc.status_rate_hz", positive(1000), "esc.Status rate per ESC",
                     [](BenchConfig& c) -> double& { return c.can.esc_status_rate_hz; }));
  f.push_back(number("can.esc.status_extended_rate_hz", non_negative(1000),
                     "esc.StatusExtended rate per ESC (0: not sent)",
                     [](BenchConfig& c) -> double& { return c.can.esc_status_extended_rate_hz; }));
  f.push_back(number("can.esc.command_timeout_s", non_negative(60),
                     "no RawCommand for this long stops the motor (0: never)",
                     [](BenchConfig& c) -> double& { return c.can.esc_command_timeout_s; }));
  f.push_back(choice<EscArmingGate>(
      "can.esc.arming_gate",
      {{"none", EscArmingGate::kNone},
       {"arming_status", EscArmingGate::kArmingStatus},
       {"safety_state", EscArmingGate::kSafetyState}},
      "ESCs spin only after ArmingStatus FULLY_ARMED or SafetyState SAFETY_OFF (or always)",
      [](BenchConfig& c) -> EscArmingGate& { return c.can.esc_arming_gate; }));
  f.push_back(number("can.esc.efficiency", open(0, 1.000001), "rotor power / electrical power",
                     [](BenchConfig& c) -> double& { return c.can.esc_efficiency; }));
  f.push_back(number("can.rc.rate_hz", positive(1000), "RCInput rate",
                     [](BenchConfig& c) -> double& { return c.can.rc_rate_hz; }));
  f.push_back(number("can.rc.max_tilt_deg", open(0, 90),
                     "pitch/roll reference at full stick (2000 us; 1500 us = 0)",
                     [](BenchConfig& c) -> double& { return c.can.rc_max_tilt_deg; }));
  f.push_back(number("can.rc.max_yaw_deg", closed(1, 180),
                     "yaw reference at full stick (an angle; 1500 us = 0)",
                     [](BenchConfig& c) -> double& { return c.can.rc_max_yaw_deg; }));
  f.push_back(number("can.rc.max_rate_deg_s", closed(1, 2000),
                     "reference-rate feed-forward channels 6-8 at full deflection",
                     [](BenchConfig& c) -> double& { return c.can.rc_max_rate_deg_s; }));
  f.push_back(number("can.battery.rate_hz", positive(100), "BatteryInfo rate",
                     [](BenchConfig& c) -> double& { return c.can.battery_rate_hz; }));
  f.push_back(number("can.battery.full_voltage_v", positive(1000), "open-circuit voltage, full",
                     [](BenchConfig& c) -> double& { return c.can.battery_full_voltage_v; }));
  f.push_back(number("can.battery.empty_voltage_v", positive(1000), "open-circuit voltage, empty",
                     [](BenchConfig& c) -> double& { return c.can.battery_empty_voltage_v; }));
  f.push_back(number("can.battery.capacity_wh", positive(1e6), "usable energy",
                     [](BenchConfig& c) -> double& { return c.can.battery_capacity_wh; }));
  f.push_back(
      number("can.battery.internal_resistance_ohm", non_negative(10), "voltage sag per ampere",
             [](BenchConfig& c) -> double& { return c.can.battery_internal_resistance_ohm; }));

  // --- the flight controller's failsafe (config/controller.yaml) ------------------------------
  using fc_node::FailsafeReaction;
  const std::vector<std::pair<std::string, FailsafeReaction>> reactions = {
      {"level_and_descend", FailsafeReaction::kLevelAndDescend},
      {"motors_off", FailsafeReaction::kMotorsOff}};
  f.push_back(number("failsafe.imu_timeout_s", positive(10),
                     "armed and no valid RawIMU for longer than this: IMU failsafe",
                     [](BenchConfig& c) -> double& { return c.failsafe.imu_timeout_s; }));
  f.push_back(choice<FailsafeReaction>(
      "failsafe.imu_reaction", reactions,
      "what the IMU failsafe does (without an IMU the attitude loop is blind: motors_off)",
      [](BenchConfig& c) -> FailsafeReaction& { return c.failsafe.imu_reaction; }));
  f.push_back(number("failsafe.rc_timeout_s", positive(60),
                     "armed and no RCInput for longer than this: RC failsafe",
                     [](BenchConfig& c) -> double& { return c.failsafe.rc_timeout_s; }));
  f.push_back(choice<FailsafeReaction>(
      "failsafe.rc_reaction", reactions,
      "what the RC failsafe (RC silence, or the receiver's failsafe flag) does",
      [](BenchConfig& c) -> FailsafeReaction& { return c.failsafe.rc_reaction; }));
  // Below half the hover thrust the "descent" is a fall at more than g/2; at 1 it would hover.
  f.push_back(number("failsafe.descend_thrust_fraction", {0.5, 1.0, false, true},
                     "level_and_descend: collective thrust as a fraction of the hover thrust m g",
                     [](BenchConfig& c) -> double& { return c.failsafe.descend_thrust_fraction; }));

  // --- the real-time bench (config/bench.yaml) --------------------------------------------
  f.push_back(integer(
      "realtime.fifo_priority", 0, 99, "SCHED_FIFO priority of the loop thread (0: no SCHED_FIFO)",
      [](BenchConfig& c, long v) { c.realtime.fifo_priority = static_cast<int>(v); },
      [](const BenchConfig& c) { return static_cast<long>(c.realtime.fifo_priority); }));
  f.push_back(boolean("realtime.lock_memory", "lock all pages in memory (mlockall) before the loop",
                      [](BenchConfig& c) -> bool& { return c.realtime.lock_memory; }));
  f.push_back(integer(
      "realtime.cpu", -1, 1023, "pin the loop thread to this CPU (-1: no pinning)",
      [](BenchConfig& c, long v) { c.realtime.cpu = static_cast<int>(v); },
      [](const BenchConfig& c) { return static_cast<long>(c.realtime.cpu); }));
  f.push_back(choice<RealtimeOverrunPolicy>(
      "realtime.overrun_policy",
      {{"skip", RealtimeOverrunPolicy::kSkip}, {"catch_up", RealtimeOverrunPolicy::kCatchUp}},
      "after an overrun: drop the missed ticks, or run them back to back (at most "
      "max_catch_up_ticks)",
      [](BenchConfig& c) -> RealtimeOverrunPolicy& { return c.realtime.overrun_policy; }));
  f.push_back(integer(
      "realtime.max_catch_up_ticks", 1, 1000,
      "catch_up: at most this many missed ticks run back to back, then the schedule re-bases",
      [](BenchConfig& c, long v) { c.realtime.max_catch_up_ticks = static_cast<int>(v); },
      [](const BenchConfig& c) { return static_cast<long>(c.realtime.max_catch_up_ticks); }));
  f.push_back(boolean("realtime.lockstep",
                      "bench time moves only by ADVANCE commands (serve --lockstep), as fast as "
                      "the CPU and the flight controller allow",
                      [](BenchConfig& c) -> bool& { return c.realtime.lockstep; }));
  f.push_back(number("realtime.lockstep_fc_wait_s", positive(10),
                     "lockstep: wall-clock bound on the wait for the flight controller's answer "
                     "to the IMU sample its loop runs on",
                     [](BenchConfig& c) -> double& { return c.realtime.lockstep_fc_wait_s; }));
  f.push_back(number("telemetry.vehicle_state_rate_hz", positive(1e5),
                     "vehicle state (truth) publication rate; divides bench.physics_rate_hz",
                     [](BenchConfig& c) -> double& { return c.telemetry.vehicle_state_rate_hz; }));
  f.push_back(number("telemetry.imu_rate_hz", positive(1e5),
                     "IMU sample publication rate; divides sensors.imu.rate_hz",
                     [](BenchConfig& c) -> double& { return c.telemetry.imu_rate_hz; }));
  f.push_back(number("telemetry.esc_rate_hz", positive(1e5),
                     "ESC state publication rate; divides bench.physics_rate_hz",
                     [](BenchConfig& c) -> double& { return c.telemetry.esc_rate_hz; }));
  f.push_back(number("telemetry.statistics_rate_hz", positive(1000),
                     "bus and timing statistics publication rate",
                     [](BenchConfig& c) -> double& { return c.telemetry.statistics_rate_hz; }));
  f.push_back(number("telemetry.status_rate_hz", positive(1000), "bench status publication rate",
                     [](BenchConfig& c) -> double& { return c.telemetry.status_rate_hz; }));
  f.push_back(integer(
      "dds.domain_id", 0, 232, "DDS domain of the bench's participant",
      [](BenchConfig& c, long v) { c.dds.domain_id = static_cast<int>(v); },
      [](const BenchConfig& c) { return static_cast<long>(c.dds.domain_id); }));
  f.push_back(text(
      "dds.bench_id", "string of 1-31 characters A-Z a-z 0-9 _ -",
      "names this bench on the DDS domain (several benches can share one)",
      [](BenchConfig& c) -> std::string& { return c.dds.bench_id; }, bench_id_problem));
  f.push_back(text(
      "dds.profiles_file", "non-empty string",
      "Fast DDS XML profiles (a relative path: to the config directory)",
      [](BenchConfig& c) -> std::string& { return c.dds.profiles_file; }, non_empty));
  f.push_back(text(
      "dds.participant_profile", "non-empty string",
      "participant profile of profiles_file the bench is made from",
      [](BenchConfig& c) -> std::string& { return c.dds.participant_profile; }, non_empty));
  f.push_back(boolean("dds.security.enabled",
                      "DDS Security on the participant (docs/dds-security.md): only "
                      "authenticated, permitted participants command and read the bench",
                      [](BenchConfig& c) -> bool& { return c.dds.security.enabled; }));
  for (const auto& [name, what, member] :
       std::vector<std::tuple<std::string, std::string, std::string DdsSecurityConfig::*>>{
           {"identity_ca", "identity CA certificate (PEM)", &DdsSecurityConfig::identity_ca},
           {"identity_certificate", "this participant's certificate (PEM)",
            &DdsSecurityConfig::identity_certificate},
           {"private_key", "its private key (PEM)", &DdsSecurityConfig::private_key},
           {"permissions_ca", "permissions CA certificate (PEM)",
            &DdsSecurityConfig::permissions_ca},
           {"governance", "signed governance document (S/MIME)", &DdsSecurityConfig::governance},
           {"permissions", "signed permissions of this identity (S/MIME)",
            &DdsSecurityConfig::permissions}}) {
    f.push_back(text(
        "dds.security." + name, "non-empty string",
        what + " (a relative path: to the config directory; read when security is enabled)",
        [member = member](BenchConfig& c) -> std::string& { return c.dds.security.*member; },
        non_empty));
  }
  f.push_back(boolean("recording.enabled", "record each real-time run into its own run folder",
                      [](BenchConfig& c) -> bool& { return c.recording.enabled; }));
  f.push_back(text(
      "recording.dir", "non-empty string", "where the run folders go",
      [](BenchConfig& c) -> std::string& { return c.recording.dir; }, non_empty));
  f.push_back(number("recording.flush_interval_s", positive(1),
                     "recorded files are flushed to disk at least this often",
                     [](BenchConfig& c) -> double& { return c.recording.flush_interval_s; }));
  (void)kInf;
  return f;
}

}  // namespace

const std::vector<Field>& fields() {
  static const std::vector<Field> table = make_fields();
  return table;
}

void fail(const ConfigEntry& entry, const std::string& key, const std::string& what) {
  throw ConfigError(entry.source.describe() + ": " + key + ": " + what);
}

}  // namespace hilbench::server::schema
