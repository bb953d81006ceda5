#include "hilbench/controller/sampled_data_analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace hilbench::controller {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// Index of each entry of the stacked per-axis state x[k] (see the header). The compensator
/// entries exist only in mode kLqrRobust: in kLqr they never influence the loop, and keeping
/// them would only add spurious eigenvalues at 1.
struct Layout {
  int plant = 2;  ///< angle, rate (+ actuator output with a lag)
  int e3 = -1, previous_e1 = -1, z1 = -1, z2 = -1, previous_u = -1, pending = -1;
  int size = 0;
};

Layout make_layout(bool lag, bool robust, bool delay) {
  Layout l;
  l.plant = lag ? 3 : 2;
  int next = l.plant;
  l.e3 = next++;
  l.previous_e1 = next++;
  if (robust) {
    l.z1 = next++;
    l.z2 = next++;
    l.previous_u = next++;
  }
  if (delay) l.pending = next++;
  l.size = next;
  return l;
}

struct PlantZoh {
  MatrixXd Ad;
  VectorXd Bd;
};

/// Exact ZOH of angle'' = a u_act with u_act' = (u - u_act)/tau (tau > 0) or u_act = u (tau = 0):
/// exp([[Ap, Bp], [0, 0]] T) = [[Ad, Bd], [0, 1]].
PlantZoh plant_zoh(double a, double tau_s, double T) {
  const bool lag = tau_s > 0.0;
  const int n = lag ? 3 : 2;
  MatrixXd aug = MatrixXd::Zero(n + 1, n + 1);
  aug(0, 1) = 1.0;
  if (lag) {
    aug(1, 2) = a;
    aug(2, 2) = -1.0 / tau_s;
    aug(2, 3) = 1.0 / tau_s;
  } else {
    aug(1, 2) = a;
  }
  const MatrixXd e = (aug * T).exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, 1)};
}

MatrixXd transition(const AttitudeController& controller, int axis, double delta,
                    bool one_sample_delay, double tau_s) {
  const AttitudeControllerConfig& c = controller.config();
  const bool robust = c.mode == ControlMode::kLqrRobust;
  const Layout l = make_layout(tau_s > 0.0, robust, one_sample_delay);
  const PlantZoh plant = plant_zoh(c.a_nominal[axis] * (1.0 + delta), tau_s, controller.period_s());

  MatrixXd M(l.size, l.size);
  for (int j = 0; j < l.size; ++j) {
    const VectorXd x = VectorXd::Unit(l.size, j);
    // Controller state after the previous sample, in its steady (primed) form.
    AttitudeControllerState s;
    s.primed = true;
    for (auto& cs : s.compensator) cs.primed = true;
    s.e3[axis] = x[l.e3];
    s.previous_e1[axis] = x[l.previous_e1];
    if (robust) {
      CompensatorState& cs = s.compensator[axis];
      cs.z1 = x[l.z1];
      cs.z2 = x[l.z2];
      cs.previous_e1 = x[l.previous_e1];
      cs.previous_u_applied = x[l.previous_u];
    }
    AttitudeMeasurement m;  // reference 0; the measured rate is the true rate
    m.angle_rad[axis] = x[0];
    m.rate_rad_s[axis] = x[1];
    const AttitudeCommand cmd = controller.step(s, AttitudeReference{}, m);
    const double applied = one_sample_delay ? x[l.pending] : cmd.u[axis];
    Eigen::Vector3d u_applied = Eigen::Vector3d::Zero();
    u_applied[axis] = applied;
    controller.record_applied(s, u_applied);

    VectorXd next(l.size);
    next.head(l.plant) = plant.Ad * x.head(l.plant) + plant.Bd * applied;
    next[l.e3] = s.e3[axis];
    next[l.previous_e1] = s.previous_e1[axis];
    if (robust) {
      next[l.z1] = s.compensator[axis].z1;
      next[l.z2] = s.compensator[axis].z2;
      next[l.previous_u] = s.compensator[axis].previous_u_applied;
    }
    if (one_sample_delay) next[l.pending] = cmd.u[axis];
    M.col(j) = next;
  }
  return M;
}

StabilityPoint evaluate(const AttitudeController& controller, int axis, double delta, bool delay,
                        double tau_s) {
  StabilityPoint p;
  p.delta = delta;
  const Eigen::VectorXcd eig =
      Eigen::EigenSolver<MatrixXd>(transition(controller, axis, delta, delay, tau_s), false)
          .eigenvalues();
  p.eigenvalues.assign(eig.data(), eig.data() + eig.size());
  p.spectral_radius = eig.cwiseAbs().maxCoeff();
  p.stable = p.spectral_radius < 1.0;
  return p;
}

std::vector<double> delta_grid(const SampledDataOptions& o) {
  std::vector<double> deltas;
  if (o.delta_steps == 1) return {o.delta_min};
  for (int i = 0; i < o.delta_steps; ++i) {
    deltas.push_back(o.delta_min + (o.delta_max - o.delta_min) * i / (o.delta_steps - 1));
  }
  return deltas;
}

std::vector<double> rate_grid(const SampledDataOptions& o) {
  std::vector<double> rates;
  for (int j = 0;; ++j) {
    const double r = o.rate_search_min_hz + j * o.rate_search_step_hz;
    if (r > o.rate_search_max_hz + 1e-9 * o.rate_search_step_hz) break;
    rates.push_back(std::min(r, o.rate_search_max_hz));
  }
  return rates;
}

void validate(const SampledDataOptions& o) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("analyze_sampled_data: " + what);
  };
  if (!std::isfinite(o.delta_min) || !std::isfinite(o.delta_max) || o.delta_min > o.delta_max) {
    bad("need finite delta_min <= delta_max");
  }
  if (o.delta_min <= -1.0) bad("delta_min must be > -1 (a = aN (1 + delta) must stay positive)");
  if (o.delta_steps < 1) bad("delta_steps must be >= 1");
  if (!std::isfinite(o.actuator_time_constant_s) || o.actuator_time_constant_s < 0.0) {
    bad("actuator_time_constant_s must be finite and >= 0");
  }
  if (!(o.rate_search_min_hz >= 50.0) || !(o.rate_search_max_hz <= 2000.0) ||
      !(o.rate_search_min_hz <= o.rate_search_max_hz)) {
    bad("rate search range must lie within 50..2000 Hz with min <= max");
  }
  if (!std::isfinite(o.rate_search_step_hz) || !(o.rate_search_step_hz > 0.0)) {
    bad("rate_search_step_hz must be > 0");
  }
}

bool stable_over(const AttitudeController& controller, int axis, bool delay, double tau_s,
                 const std::vector<double>& deltas) {
  return std::all_of(deltas.begin(), deltas.end(),
                     [&](double d) { return evaluate(controller, axis, d, delay, tau_s).stable; });
}

}  // namespace

bool SampledDataReport::stable_everywhere() const {
  return std::all_of(axes.begin(), axes.end(), [](const AxisStability& a) {
    return a.no_delay.stable_over_range && a.one_sample_delay.stable_over_range;
  });
}

Eigen::MatrixXd closed_loop_matrix(const AttitudeControllerConfig& config, int axis, double delta,
                                   bool one_sample_delay, double actuator_time_constant_s) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("closed_loop_matrix: axis must be 0..2");
  if (!std::isfinite(actuator_time_constant_s) || actuator_time_constant_s < 0.0) {
    throw std::invalid_argument("closed_loop_matrix: actuator time constant must be >= 0");
  }
  const AttitudeController controller(config);
  return transition(controller, axis, delta, one_sample_delay, actuator_time_constant_s);
}

SampledDataReport analyze_sampled_data(const AttitudeControllerConfig& config,
                                       const SampledDataOptions& options) {
  validate(options);
  const double tau = options.actuator_time_constant_s;
  const std::vector<double> deltas = delta_grid(options);
  const AttitudeController controller(config);

  SampledDataReport report;
  report.config = config;
  report.options = options;
  for (int axis = 0; axis < 3; ++axis) {
    AxisStability& a = report.axes[axis];
    a.axis = axis;
    a.design = controller.design(axis);
    for (const bool delay : {false, true}) {
      DelayCaseStability& d = delay ? a.one_sample_delay : a.no_delay;
      d.one_sample_delay = delay;
      d.stable_over_range = true;
      for (const double delta : deltas) {
        d.points.push_back(evaluate(controller, axis, delta, delay, tau));
        const StabilityPoint& p = d.points.back();
        d.stable_over_range = d.stable_over_range && p.stable;
        if (d.points.size() == 1 || p.spectral_radius > d.worst_spectral_radius) {
          d.worst_spectral_radius = p.spectral_radius;
          d.worst_delta = p.delta;
        }
      }
    }
  }

  // Rate search: one controller per grid rate, shared by the axes and delay cases.
  const std::vector<double> rates = rate_grid(options);
  std::array<std::array<std::vector<bool>, 2>, 3> stable{};
  for (const double rate : rates) {
    AttitudeControllerConfig at_rate = config;
    at_rate.rate_hz = rate;
    const AttitudeController c(at_rate);
    for (int axis = 0; axis < 3; ++axis) {
      for (const int delay : {0, 1}) {
        stable[axis][delay].push_back(stable_over(c, axis, delay == 1, tau, deltas));
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (const int delay : {0, 1}) {
      DelayCaseStability& d =
          delay == 1 ? report.axes[axis].one_sample_delay : report.axes[axis].no_delay;
      const std::vector<bool>& ok = stable[axis][delay];
      for (std::size_t j = 0; j < rates.size(); ++j) {
        if (!ok[j]) {
          d.unstable_rates_hz.push_back(rates[j]);
        } else if (d.lowest_stable_rate_hz < 0.0) {
          d.lowest_stable_rate_hz = rates[j];
        }
      }
      for (std::size_t j = rates.size(); j > 0 && ok[j - 1]; --j) {
        d.stable_at_and_above_hz = rates[j - 1];
      }
    }
  }
  return report;
}

SampledDataReport analyze_at_configured_rate(const AttitudeControllerConfig& config,
                                             SampledDataOptions options) {
  options.rate_search_min_hz = config.rate_hz;
  options.rate_search_max_hz = config.rate_hz;
  return analyze_sampled_data(config, options);
}

}  // namespace hilbench::controller
