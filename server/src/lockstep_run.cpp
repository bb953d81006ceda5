#include "hilbench/server/lockstep_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hilbench/controller/axes.hpp"
#include "hilbench/controller/euler.hpp"
#include "hilbench/plant/lockstep_loop.hpp"
#include "hilbench/server/reference_signal.hpp"

namespace hilbench::server {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kTakeoffClimbRate_m_s = 1.0;
constexpr double kDivergedAngle_deg = 80.0;
constexpr double kDivergedRate_rad_s = 30.0;  // ~1700 deg/s: no controlled flight spins this fast

double wrap_pi(double angle_rad) { return std::remainder(angle_rad, 2.0 * M_PI); }

std::uint64_t divider(double physics_rate_hz, double rate_hz) {
  return static_cast<std::uint64_t>(std::llround(physics_rate_hz / rate_hz));
}

// Implements the plant's FlightControllerPort with the in-process controller stack; everything
// it touches per tick is preallocated.
class InProcessFlightController final : public plant::FlightControllerPort {
 public:
  InProcessFlightController(const BenchConfig& config, const controller::FlightControlStack& stack,
                            RunResult& result, bool keep_log)
      : config_(config),
        stack_(stack),
        result_(result),
        keep_log_(keep_log),
        controller_divider_(divider(config.physics_rate_hz, config.attitude.rate_hz)),
        log_divider_(std::max<std::uint64_t>(controller_divider_,
                                             divider(config.physics_rate_hz, config.log_rate_hz))),
        imu_period_s_(1.0 / config.imu.rate_hz),
        controller_period_s_(1.0 / config.attitude.rate_hz) {}

  void on_imu_sample(const plant::ImuSample& sample) override {
    stack_.on_imu_sample(state_, sample.gyro_rad_s, sample.accel_m_s2, imu_period_s_);
  }
  void on_mag_sample(double, const Eigen::Vector3d& field_body_gauss) override {
    stack_.on_mag_sample(state_, field_body_gauss);
  }

  void on_physics_tick(double time_s, const plant::PlantState& truth,
                       plant::ActuatorInput& actuators) override {
    const std::uint64_t tick = tick_++;
    if (tick % controller_divider_ != 0) return;

    const controller::AttitudeReference reference = attitude_reference(config_.reference, time_s);
    const bool true_feedback = config_.feedback == FeedbackMode::kTrueState;
    controller::AttitudeMeasurement true_attitude;
    true_attitude.angle_rad = plant::euler_paper_rad(truth.q_world_from_body);
    if (true_feedback) {  // the rates are only needed when the controller is fed the truth
      true_attitude.rate_rad_s =
          plant::euler_rates_paper_rad_s(truth.q_world_from_body, truth.omega_body_rad_s);
    }

    controller::ThrustDemand thrust;
    thrust.altitude_ref_m = config_.altitude_reference_m;
    if (config_.start == StartMode::kGround) {
      // Take off along a ramp instead of a step the thrust channel would saturate on.
      const double ramp_m = kTakeoffClimbRate_m_s * time_s;
      if (ramp_m < thrust.altitude_ref_m) {
        thrust.altitude_ref_m = ramp_m;
        thrust.climb_rate_ref_m_s = kTakeoffClimbRate_m_s;
      }
    }
    // The thrust channel reads the true altitude; the attitude loop never reads true angles in
    // estimator feedback.
    thrust.altitude_m = -truth.position_ned_m.z();
    thrust.climb_rate_m_s = -truth.velocity_ned_m_s.z();

    const controller::FlightControlOutput out =
        stack_.control(state_, reference, thrust, true_feedback ? &true_attitude : nullptr);
    actuators.esc_command = out.applied.esc_command;

    std::array<double, 3> error_deg{};
    std::array<double, 3> estimated_error_deg{};
    for (int i = 0; i < 3; ++i) {
      double e = true_attitude.angle_rad[i] - reference.angle_rad[i];
      if (i == controller::kYaw) e = wrap_pi(e);
      error_deg[i] = kDegPerRad * e;
      estimated_error_deg[i] = kDegPerRad * out.command.e1[i];
    }
    const std::uint32_t sat = out.applied.saturation;
    if (time_s >= config_.settle_time_s) {
      const bool rp = (sat & controller::kMixerRollPitchReduced) != 0;
      const bool yaw = (sat & controller::kMixerYawReduced) != 0;
      metrics_.add(error_deg, estimated_error_deg, as_array(out.command.u),
                   as_array(out.command.u_no), as_array(out.command.u_rc), {rp, rp, rp || yaw},
                   sat != 0, (sat & controller::kMixerCollectiveTrimmed) != 0,
                   thrust.altitude_ref_m - thrust.altitude_m, controller_period_s_);
    }
    // Diverged: tipped over, spinning up (the yaw error wraps, so a runaway yaw shows only in
    // the body rate), or a non-finite state.
    if (!std::isfinite(error_deg[0] + error_deg[1] + error_deg[2]) ||
        std::abs(kDegPerRad * true_attitude.angle_rad[0]) > kDivergedAngle_deg ||
        std::abs(kDegPerRad * true_attitude.angle_rad[1]) > kDivergedAngle_deg ||
        !(truth.omega_body_rad_s.norm() < kDivergedRate_rad_s)) {
      diverged_ = true;
      diverged_at_s_ = time_s;
    }
    if (keep_log_ && tick % log_divider_ == 0 && result_.log.size() < result_.log.capacity()) {
      LogRow row;
      row.time_s = time_s;
      for (int i = 0; i < 3; ++i) {
        row.reference_deg[i] = kDegPerRad * reference.angle_rad[i];
        row.angle_deg[i] = kDegPerRad * true_attitude.angle_rad[i];
        row.estimated_angle_deg[i] = kDegPerRad * out.measurement.angle_rad[i];
        row.error_deg[i] = error_deg[i];
        row.u[i] = out.command.u[i];
        row.u_no[i] = out.command.u_no[i];
        row.u_rc[i] = out.command.u_rc[i];
        row.u_applied[i] = out.applied.u_applied[i];
      }
      row.esc_command = out.applied.esc_command;
      row.altitude_m = thrust.altitude_m;
      row.thrust_n = out.applied.thrust_applied_n;
      row.saturation = sat;
      result_.log.push_back(row);  // capacity reserved up front: no allocation
    }
  }

  bool diverged() const { return diverged_; }
  double diverged_at_s() const { return diverged_at_s_; }
  const MetricsAccumulator& metrics() const { return metrics_; }
  std::uint64_t controller_steps() const { return state_.controller_steps; }

 private:
  static std::array<double, 3> as_array(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

  const BenchConfig& config_;
  const controller::FlightControlStack& stack_;
  RunResult& result_;
  bool keep_log_;
  std::uint64_t controller_divider_;
  std::uint64_t log_divider_;
  double imu_period_s_;
  double controller_period_s_;
  controller::FlightControlState state_{};
  MetricsAccumulator metrics_{};
  std::uint64_t tick_ = 0;
  bool diverged_ = false;
  double diverged_at_s_ = 0.0;
};

plant::PlantState initial_plant_state(const BenchConfig& config, const plant::HexarotorPlant& p) {
  if (config.start == StartMode::kGround) return p.ground_state();
  plant::PlantState s = p.hover_state(config.start_altitude_m);
  s.q_world_from_body =
      controller::quaternion_from_euler_paper(config.initial_euler_deg * (M_PI / 180.0));
  return s;
}

}  // namespace

controller::FlightControlConfig flight_control_config(const BenchConfig& config) {
  controller::FlightControlConfig fc;
  fc.attitude = config.attitude;
  fc.estimator = config.estimator;
  fc.mag_field_ned_gauss = config.mag.field_ned_gauss;
  fc.altitude = config.altitude_hold;
  fc.mixer = controller::hex_x_geometry(config.vehicle.arm_length_m);
  fc.mixer.thrust_coefficient_n_per_rad2_s2 = config.vehicle.rotor.thrust_coefficient_n_per_rad2_s2;
  fc.mixer.drag_coefficient_nm_per_rad2_s2 = config.vehicle.rotor.drag_coefficient_nm_per_rad2_s2;
  fc.mixer.max_speed_rad_s = config.vehicle.rotor.max_speed_rad_s;
  fc.mixer.torque_per_unit_nm = config.torque_per_unit_nm;
  fc.actuation_delay_samples = config.actuation_delay_samples;
  return fc;
}

RunResult run_lockstep(const BenchConfig& config, bool keep_log) {
  const plant::HexarotorPlant plant(config.vehicle, config.perturbation);
  const plant::ImuModel imu(config.imu);
  const plant::MagnetometerModel mag(config.mag);
  const plant::DisturbanceModel disturbances(config.disturbance);
  const plant::LockstepLoop loop(plant, imu, mag, disturbances,
                                 {config.physics_rate_hz, config.imu.rate_hz, config.mag.rate_hz});
  const controller::FlightControlStack stack(flight_control_config(config));

  RunResult result;
  const auto ticks =
      static_cast<std::uint64_t>(std::llround(config.duration_s * config.physics_rate_hz));
  if (keep_log) {
    // Rows are written on controller ticks, so the controller rate bounds the log rate.
    const double rows_per_s = std::min(config.log_rate_hz, config.attitude.rate_hz);
    result.log.reserve(static_cast<std::size_t>(config.duration_s * rows_per_s) + 2);
  }
  InProcessFlightController port(config, stack, result, keep_log);
  plant::LockstepState state = loop.initial_state(initial_plant_state(config, plant), config.seed);
  // Rotors of a hover start spin at hover speed; hold the matching command until the first tick.
  const int hover_command = static_cast<int>(std::lround(plant.hover_command()));
  if (config.start == StartMode::kHover) state.actuators.esc_command.fill(hover_command);

  const auto started = std::chrono::steady_clock::now();
  const std::uint64_t ran = loop.run_ticks(
      state, port, ticks, [&port](const plant::LockstepState&) { return port.diverged(); });
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  RunMetrics base;
  base.simulated_time_s = static_cast<double>(ran) / config.physics_rate_hz;
  base.physics_steps = ran;
  base.controller_steps = port.controller_steps();
  base.diverged = port.diverged();
  base.diverged_at_s = port.diverged_at_s();
  result.metrics = port.metrics().finish(base);
  return result;
}

}  // namespace hilbench::server
