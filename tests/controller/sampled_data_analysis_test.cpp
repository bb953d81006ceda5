// Sampled-data analysis: the transition matrix against a direct simulation, and the stability
// facts of reference-gains.md for f_l = 1000, f_s = 200 with the simulation weights.
#include "hilbench/controller/sampled_data_analysis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>

#include "hilbench/controller/axes.hpp"

namespace hilbench::controller {
namespace {

AttitudeControllerConfig config_at(double rate_hz, Discretization method) {
  AttitudeControllerConfig c;  // simulation weights, f_l = 1000, f_s = 200
  c.rate_hz = rate_hz;
  c.discretization = method;
  return c;
}

double spectral_radius(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

double worst_radius(const AttitudeControllerConfig& c, bool delay, double tau_s) {
  double worst = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int j = 0; j <= 16; ++j) {
      const double delta = -0.8 + 0.1 * j;
      worst = std::max(worst, spectral_radius(closed_loop_matrix(c, axis, delta, delay, tau_s)));
    }
  }
  return worst;
}

/// Simulates the loop with the real controller and a hand-written exact double integrator
/// (angle'' = a u over each held interval) and compares with M^N x1, x1 being the stacked state
/// [angle, rate, e3, previous_e1, z1, z2, previous_u_applied, (pending command)] after the first
/// (priming) sample.
void expect_matrix_predicts_simulation(Discretization method, bool delay, ControlMode mode) {
  AttitudeControllerConfig c = config_at(1000.0, method);
  c.mode = mode;
  const AttitudeController controller(c);
  const int axis = kRoll;
  const double delta = 0.35;
  const double a = c.a_nominal[axis] * (1 + delta);
  const double T = controller.period_s();
  const bool robust = mode == ControlMode::kLqrRobust;

  AttitudeControllerState s;
  double angle = 0.2, rate = -0.5, pending = 0.0;
  auto stacked = [&] {
    Eigen::VectorXd x(4 + (robust ? 3 : 0) + (delay ? 1 : 0));
    int i = 0;
    x[i++] = angle;
    x[i++] = rate;
    x[i++] = s.e3[axis];
    x[i++] = s.previous_e1[axis];
    if (robust) {
      x[i++] = s.compensator[axis].z1;
      x[i++] = s.compensator[axis].z2;
      x[i++] = s.compensator[axis].previous_u_applied;
    }
    if (delay) x[i++] = pending;
    return x;
  };
  auto sample = [&] {
    AttitudeMeasurement m;
    m.angle_rad[axis] = angle;
    m.rate_rad_s[axis] = rate;
    const double u = controller.step(s, {}, m).u[axis];
    const double applied = delay ? pending : u;
    pending = u;
    Eigen::Vector3d u_applied = Eigen::Vector3d::Zero();
    u_applied[axis] = applied;
    controller.record_applied(s, u_applied);
    angle += T * rate + 0.5 * a * T * T * applied;
    rate += a * T * applied;
  };

  sample();  // priming sample
  const Eigen::VectorXd x1 = stacked();
  const int N = 300;
  for (int k = 0; k < N; ++k) sample();
  const Eigen::MatrixXd M = closed_loop_matrix(c, axis, delta, delay, 0.0);
  ASSERT_EQ(M.rows(), x1.size());
  Eigen::VectorXd predicted = x1;
  for (int k = 0; k < N; ++k) predicted = M * predicted;
  const Eigen::VectorXd simulated = stacked();
  EXPECT_LE((predicted - simulated).norm(), 1e-9 * std::max(1.0, simulated.norm()))
      << "predicted " << predicted.transpose() << "\nsimulated " << simulated.transpose();
  EXPECT_GT(simulated.norm(), 1e-3);  // a non-trivial comparison
}

TEST(SampledDataAnalysis, MatrixPredictsSimulation) {
  for (const Discretization method :
       {Discretization::kForwardEuler, Discretization::kZeroOrderHold, Discretization::kTustin}) {
    for (const bool delay : {false, true}) {
      for (const ControlMode mode : {ControlMode::kLqrRobust, ControlMode::kLqr}) {
        SCOPED_TRACE(std::string(to_string(method)) + (delay ? " delay" : " no delay") +
                     (mode == ControlMode::kLqr ? " lqr" : " robust"));
        expect_matrix_predicts_simulation(method, delay, mode);
      }
    }
  }
}

TEST(SampledDataAnalysis, MatrixSizes) {
  const AttitudeControllerConfig c = config_at(1000.0, Discretization::kTustin);
  EXPECT_EQ(closed_loop_matrix(c, kPitch, 0.0, false, 0.0).rows(), 7);
  EXPECT_EQ(closed_loop_matrix(c, kPitch, 0.0, true, 0.0).rows(), 8);
  EXPECT_EQ(closed_loop_matrix(c, kPitch, 0.0, false, 0.025).rows(), 8);
  EXPECT_EQ(closed_loop_matrix(c, kPitch, 0.0, true, 0.025).rows(), 9);
  EXPECT_THROW(closed_loop_matrix(c, 3, 0.0, false, 0.0), std::invalid_argument);
  EXPECT_THROW(closed_loop_matrix(c, 0, 0.0, false, -1.0), std::invalid_argument);
}

TEST(SampledDataAnalysis, ForwardEulerNeedsFlTBelowTwo) {
  // f_l T = 1 at 1 kHz: stable; f_l T = 2.5 at 400 Hz: unstable.
  EXPECT_LT(worst_radius(config_at(1000.0, Discretization::kForwardEuler), false, 0.0), 1.0);
  EXPECT_GT(spectral_radius(closed_loop_matrix(config_at(400.0, Discretization::kForwardEuler),
                                               kPitch, 0.0, false, 0.0)),
            1.0);
}

TEST(SampledDataAnalysis, ExactDiscretizationUnstableAt50And250Hz) {
  for (const double rate : {50.0, 250.0}) {
    SCOPED_TRACE(rate);
    EXPECT_GT(spectral_radius(closed_loop_matrix(config_at(rate, Discretization::kZeroOrderHold),
                                                 kPitch, 0.0, false, 0.0)),
              1.0);
  }
}

TEST(SampledDataAnalysis, OneKilohertzStableOverPerturbationRange) {
  for (const Discretization method : {Discretization::kZeroOrderHold, Discretization::kTustin}) {
    for (const bool delay : {false, true}) {
      SCOPED_TRACE(std::string(to_string(method)) + (delay ? " delay" : ""));
      EXPECT_LT(worst_radius(config_at(1000.0, method), delay, 0.0), 1.0);
    }
  }
}

TEST(SampledDataAnalysis, MotorLagAtOneKilohertz) {
  // With the 25 ms motor lag the continuous loop keeps a lightly damped pair near 110 rad/s;
  // Tustin stays stable at 1 kHz, the ZOH rule (e1 held over the period, i.e. about half a
  // sample of extra lag) does not.
  EXPECT_LT(worst_radius(config_at(1000.0, Discretization::kTustin), false, 0.025), 1.0);
  EXPECT_LT(worst_radius(config_at(1000.0, Discretization::kTustin), true, 0.025), 1.0);
  EXPECT_GT(worst_radius(config_at(1000.0, Discretization::kZeroOrderHold), false, 0.025), 1.0);
}

TEST(SampledDataAnalysis, LqrOnlyIsStableAtFiftyHertz) {
  AttitudeControllerConfig c = config_at(50.0, Discretization::kTustin);
  c.mode = ControlMode::kLqr;
  EXPECT_LT(worst_radius(c, false, 0.0), 1.0);
  EXPECT_LT(worst_radius(c, true, 0.025), 1.0);
}

TEST(SampledDataAnalysis, ReportAndRateSearch) {
  SampledDataOptions o;
  o.rate_search_step_hz = 25.0;
  const SampledDataReport euler =
      analyze_sampled_data(config_at(1000.0, Discretization::kForwardEuler), o);
  EXPECT_TRUE(euler.stable_everywhere());
  for (const AxisStability& a : euler.axes) {
    for (const DelayCaseStability* d : {&a.no_delay, &a.one_sample_delay}) {
      EXPECT_EQ(d->points.size(), 33u);
      EXPECT_TRUE(d->stable_over_range);
      EXPECT_LT(d->worst_spectral_radius, 1.0);
      // Without delay every grid rate with f_l T >= 2 (rate <= 500 Hz) is unstable; with the
      // one-sample delay the loop dynamics move the bound (measured: unstable up to 435 Hz).
      const double bound_hz = d->one_sample_delay ? 400.0 : 500.0;
      for (double r = 50.0; r <= bound_hz; r += 25.0) {
        EXPECT_NE(std::find(d->unstable_rates_hz.begin(), d->unstable_rates_hz.end(), r),
                  d->unstable_rates_hz.end())
            << r;
      }
      EXPECT_GT(d->lowest_stable_rate_hz, bound_hz);
      EXPECT_GE(d->stable_at_and_above_hz, d->lowest_stable_rate_hz);
      EXPECT_LE(d->stable_at_and_above_hz, 1000.0);
    }
  }
  const SampledDataReport zoh =
      analyze_sampled_data(config_at(250.0, Discretization::kZeroOrderHold), o);
  EXPECT_FALSE(zoh.stable_everywhere());
  EXPECT_FALSE(zoh.axes[kPitch].no_delay.stable_over_range);
  EXPECT_GT(zoh.axes[kPitch].no_delay.worst_spectral_radius, 1.0);
  EXPECT_EQ(zoh.axes[kYaw].design.K, AttitudeController(zoh.config).design(kYaw).K);
}

TEST(SampledDataAnalysis, RejectsBadOptions) {
  const AttitudeControllerConfig c;
  SampledDataOptions o;
  o.rate_search_min_hz = 10.0;
  EXPECT_THROW(analyze_sampled_data(c, o), std::invalid_argument);
  o = {};
  o.rate_search_step_hz = 0.0;
  EXPECT_THROW(analyze_sampled_data(c, o), std::invalid_argument);
  o = {};
  o.delta_steps = 0;
  EXPECT_THROW(analyze_sampled_data(c, o), std::invalid_argument);
  o = {};
  o.delta_min = 1.0;
  o.delta_max = 0.0;
  EXPECT_THROW(analyze_sampled_data(c, o), std::invalid_argument);
  o = {};
  o.actuator_time_constant_s = -0.1;
  EXPECT_THROW(analyze_sampled_data(c, o), std::invalid_argument);
}

}  // namespace
}  // namespace hilbench::controller
