#include "hilbench/server/bench_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "config_schema.hpp"
#include "hilbench/controller/axes.hpp"
#include "hilbench/controller/lqr.hpp"

namespace hilbench::server {
namespace {

// The source to blame for a cross-field rule: where the key was set, or "default".
std::string where(const ConfigTree& tree, const std::string& key) {
  const ConfigEntry* entry = tree.find(key);
  return entry != nullptr ? entry->source.describe() : std::string("(default)");
}

[[noreturn]] void cross_fail(const ConfigTree& tree, const std::string& key,
                             const std::string& what) {
  throw ConfigError(where(tree, key) + ": " + key + ": " + what);
}

bool divides(double rate_hz, double physics_rate_hz) {
  const double ratio = physics_rate_hz / rate_hz;
  return ratio >= 1.0 - 1e-12 && std::abs(ratio - std::round(ratio)) < 1e-9;
}

std::string closest_key(const std::string& key) {
  // Suggest a known key sharing the longest dotted prefix, the usual typo being in the last part.
  std::string best;
  std::size_t best_prefix = 0;
  for (const auto& field : schema::fields()) {
    std::size_t n = 0;
    while (n < key.size() && n < field.key.size() && key[n] == field.key[n]) ++n;
    if (n > best_prefix) {
      best_prefix = n;
      best = field.key;
    }
  }
  return best_prefix > 0 ? best : std::string();
}

void check_can_rules(const ConfigTree& tree, const BenchConfig& c) {
  const CanBenchConfig& can = c.can;
  // Every node of the bench needs its own ID (1..127): list them and look for a clash.
  std::vector<std::pair<std::string, int>> ids = {{"can.node_id.flight_controller", can.fc_node_id},
                                                  {"can.node_id.imu", can.imu_node_id},
                                                  {"can.node_id.magnetometer", can.mag_node_id},
                                                  {"can.node_id.ahrs", can.ahrs_node_id},
                                                  {"can.node_id.rc_receiver", can.rc_node_id},
                                                  {"can.node_id.battery", can.battery_node_id}};
  if (can.esc_first_node_id + 5 > 127) {
    cross_fail(tree, "can.node_id.esc_first",
               "the six ESCs take IDs esc_first .. esc_first + 5, which must stay <= 127");
  }
  for (int k = 0; k < 6; ++k) ids.emplace_back("can.node_id.esc_first", can.esc_first_node_id + k);
  for (std::size_t a = 0; a < ids.size(); ++a) {
    for (std::size_t b = a + 1; b < ids.size(); ++b) {
      if (ids[a].second == ids[b].second) {
        // Blame the single ID rather than the ESCs' block (more likely the one just changed).
        const std::string& blamed =
            ids[b].first == "can.node_id.esc_first" ? ids[a].first : ids[b].first;
        const std::string& other = blamed == ids[b].first ? ids[a].first : ids[b].first;
        cross_fail(
            tree, blamed,
            "node ID " + std::to_string(ids[b].second) + " is already taken by " + other +
                (other == "can.node_id.esc_first" ? " (ESCs esc_first .. esc_first + 5)" : ""));
      }
    }
  }
  // In lockstep every periodic transmission falls on a physics tick.
  const std::pair<const char*, double> rates[] = {
      {"can.esc.status_rate_hz", can.esc_status_rate_hz},
      {"can.esc.status_extended_rate_hz", can.esc_status_extended_rate_hz},
      {"can.rc.rate_hz", can.rc_rate_hz},
      {"can.battery.rate_hz", can.battery_rate_hz}};
  for (const auto& [key, rate_hz] : rates) {
    if (rate_hz > 0.0 && !divides(rate_hz, c.physics_rate_hz)) {
      cross_fail(tree, key, "must divide bench.physics_rate_hz so that lockstep ticks line up");
    }
  }
  // The references travel as RC sticks: they must fit the stick range, or they are clipped.
  for (int i = 0; i < 3; ++i) {
    const AxisReference& r = c.reference[static_cast<std::size_t>(i)];
    const std::string axis(controller::kAxisNames[i]);
    const bool yaw = i == controller::kYaw;
    const double reach_deg =
        std::abs(r.offset_deg) + std::abs(r.amplitude_deg) + std::abs(r.step_deg);
    const double full_deg = yaw ? can.rc_max_yaw_deg : can.rc_max_tilt_deg;
    if (reach_deg > full_deg) {
      cross_fail(tree, "reference." + axis + ".amplitude_deg",
                 "the reference reaches " + std::to_string(reach_deg) +
                     " deg, beyond the RC stick's " + std::to_string(full_deg) + " deg (" +
                     (yaw ? "can.rc.max_yaw_deg" : "can.rc.max_tilt_deg") +
                     "); raise that or lower the reference");
    }
    const double rate_deg_s = std::abs(r.amplitude_deg * r.frequency_rad_s);
    if (rate_deg_s > can.rc_max_rate_deg_s) {
      cross_fail(tree, "reference." + axis + ".frequency_rad_s",
                 "the reference moves at up to " + std::to_string(rate_deg_s) +
                     " deg/s, beyond the rate channel's " + std::to_string(can.rc_max_rate_deg_s) +
                     " deg/s (can.rc.max_rate_deg_s)");
    }
  }
  // The flight controller runs on IMU samples: one step every imu/controller samples.
  if (!divides(c.attitude.rate_hz, c.imu.rate_hz)) {
    cross_fail(tree, "sensors.imu.rate_hz",
               "must be a multiple of controller.rate_hz (" + std::to_string(c.attitude.rate_hz) +
                   " Hz): the flight controller steps on IMU samples");
  }
  if (can.esc_command_timeout_s > 0.0 && can.esc_command_timeout_s < 2.0 / c.attitude.rate_hz) {
    cross_fail(tree, "can.esc.command_timeout_s",
               "must be 0 (off) or at least two controller periods (" +
                   std::to_string(2.0 / c.attitude.rate_hz) +
                   " s), or every command times out before the next one");
  }
  if (!(can.battery_empty_voltage_v < can.battery_full_voltage_v)) {
    cross_fail(tree, "can.battery.empty_voltage_v", "must be below can.battery.full_voltage_v");
  }
}

void check_failsafe_rules(const ConfigTree& tree, const BenchConfig& c) {
  // A silence shorter than two sample periods is no silence: one late or lost sample would
  // trigger it.
  if (c.failsafe.imu_timeout_s < 2.0 / c.imu.rate_hz) {
    cross_fail(tree, "failsafe.imu_timeout_s",
               "must be at least two IMU periods (" + std::to_string(2.0 / c.imu.rate_hz) +
                   " s at sensors.imu.rate_hz), or one late sample is a failsafe");
  }
  if (c.failsafe.rc_timeout_s < 2.0 / c.can.rc_rate_hz) {
    cross_fail(tree, "failsafe.rc_timeout_s",
               "must be at least two RC periods (" + std::to_string(2.0 / c.can.rc_rate_hz) +
                   " s at can.rc.rate_hz), or one late RC frame is a failsafe");
  }
}

void check_telemetry_rules(const ConfigTree& tree, const BenchConfig& c) {
  // Every publication falls on a physics tick (so at most one per tick).
  const std::pair<const char*, double> rates[] = {
      {"telemetry.vehicle_state_rate_hz", c.telemetry.vehicle_state_rate_hz},
      {"telemetry.esc_rate_hz", c.telemetry.esc_rate_hz},
      {"telemetry.statistics_rate_hz", c.telemetry.statistics_rate_hz},
      {"telemetry.status_rate_hz", c.telemetry.status_rate_hz}};
  for (const auto& [key, rate_hz] : rates) {
    if (!divides(rate_hz, c.physics_rate_hz)) {
      cross_fail(tree, key,
                 "must divide bench.physics_rate_hz (" + std::to_string(c.physics_rate_hz) +
                     " Hz) and not exceed it: every publication falls on a physics tick");
    }
  }
  // IMU telemetry is every k-th sample of the IMU model (which itself divides the physics rate).
  if (!divides(c.telemetry.imu_rate_hz, c.imu.rate_hz)) {
    cross_fail(tree, "telemetry.imu_rate_hz",
               "must divide sensors.imu.rate_hz (" + std::to_string(c.imu.rate_hz) +
                   " Hz) and not exceed it: every k-th IMU sample is published");
  }
}

void check_cross_field_rules(const ConfigTree& tree, const BenchConfig& c) {
  if (c.settle_time_s >= c.duration_s) {
    cross_fail(tree, "bench.settle_time_s",
               "must be shorter than bench.duration_s (" + std::to_string(c.duration_s) + " s)");
  }
  if (!divides(c.attitude.rate_hz, c.physics_rate_hz)) {
    cross_fail(tree, "controller.rate_hz",
               "must divide bench.physics_rate_hz (" + std::to_string(c.physics_rate_hz) +
                   " Hz) so that lockstep ticks line up");
  }
  if (!divides(c.imu.rate_hz, c.physics_rate_hz)) {
    cross_fail(tree, "sensors.imu.rate_hz", "must divide bench.physics_rate_hz");
  }
  if (!divides(c.mag.rate_hz, c.physics_rate_hz)) {
    cross_fail(tree, "sensors.mag.rate_hz", "must divide bench.physics_rate_hz");
  }
  if (c.log_rate_hz > c.physics_rate_hz) {
    cross_fail(tree, "bench.log_rate_hz", "must not exceed bench.physics_rate_hz");
  }
  // The time series is kept in memory until the run ends (the loop never touches the disk).
  constexpr double kMaxLogRows = 2e6;  // ~0.5 GB of rows
  const double log_rows = c.duration_s * std::min(c.log_rate_hz, c.attitude.rate_hz);
  if (log_rows > kMaxLogRows) {
    cross_fail(tree, "bench.log_rate_hz",
               "bench.duration_s times the log rate gives " +
                   std::to_string(static_cast<long>(log_rows)) +
                   " time-series rows, more than the 2000000 kept in memory; lower the log "
                   "rate or split the run");
  }
  // RK4 on w' = -w / tau is stable for dt / tau < 2.78; keep a margin so the lag is resolved.
  if (c.vehicle.rotor.motor_time_constant_s * c.physics_rate_hz < 2.0) {
    cross_fail(tree, "vehicle.rotor.motor_time_constant_s",
               "must be at least 2 physics steps (" + std::to_string(2.0 / c.physics_rate_hz) +
                   " s at bench.physics_rate_hz) for the RK4 integration to resolve it");
  }
  check_can_rules(tree, c);
  check_failsafe_rules(tree, c);
  check_telemetry_rules(tree, c);
  for (int i = 0; i < 3; ++i) {
    // The LQR must have a stabilizing solution for the weights given: say which key to change.
    try {
      (void)controller::design_axis_lqr(c.attitude.a_nominal[i], c.attitude.lqr[i]);
    } catch (const std::invalid_argument& e) {
      const std::string axis(controller::kAxisNames[i]);
      cross_fail(tree, "controller.lqr." + axis + ".q_diag",
                 std::string(e.what()) + " (with controller.lqr." + axis + ".pi and " +
                     "controller.nominal_effectiveness." + axis + ")");
    }
    if (c.attitude.mode == controller::ControlMode::kLqrRobust &&
        !(c.attitude.f_l_rad_s[i] > c.attitude.f_s_rad_s[i])) {
      const std::string axis(controller::kAxisNames[i]);
      cross_fail(tree, "controller.compensator." + axis + ".f_l_rad_s",
                 "must exceed f_s_rad_s (the paper's filter needs f_l >> f_s)");
    }
  }
}

}  // namespace

BenchConfig build_bench_config(const ConfigTree& tree) {
  std::set<std::string> known;
  for (const auto& field : schema::fields()) known.insert(field.key);
  for (const auto& [key, entry] : tree.entries()) {
    if (known.count(key) == 0) {
      const std::string suggestion = closest_key(key);
      schema::fail(entry, key,
                   "unknown key" + (suggestion.empty() ? std::string()
                                                       : " (did you mean " + suggestion + "?)"));
    }
  }
  BenchConfig config;
  for (const auto& field : schema::fields()) {
    if (const ConfigEntry* entry = tree.find(field.key)) field.apply(config, *entry);
  }
  check_cross_field_rules(tree, config);
  // The thrust channel believes the nominal vehicle.
  config.altitude_hold.mass_kg = config.vehicle.mass_kg;
  config.altitude_hold.gravity_m_s2 = config.vehicle.gravity_m_s2;
  config.altitude_hold.max_thrust_n = 6.0 * config.vehicle.rotor.thrust_coefficient_n_per_rad2_s2 *
                                      config.vehicle.rotor.max_speed_rad_s *
                                      config.vehicle.rotor.max_speed_rad_s;
  config.estimator.gravity_m_s2 = config.vehicle.gravity_m_s2;
  config.estimator.linear_drag_per_mass_1_s =
      config.vehicle.linear_drag_n_per_m_s.head<2>() / config.vehicle.mass_kg;
  return config;
}

std::vector<std::string> describe_config_keys() {
  std::vector<std::string> lines;
  for (const auto& field : schema::fields()) {
    lines.push_back(field.key + "  (" + field.type_text + ")" +
                    (field.description.empty() ? "" : "  " + field.description));
  }
  return lines;
}

std::vector<std::string> config_keys() {
  std::vector<std::string> keys;
  for (const auto& field : schema::fields()) keys.push_back(field.key);
  return keys;
}

std::string config_value_text(const BenchConfig& config, const std::string& key) {
  for (const auto& field : schema::fields()) {
    if (field.key == key) return field.show(config);
  }
  throw ConfigError(key + ": unknown key");
}

std::string resolve_in_config_dir(const std::string& config_dir, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? path : (std::filesystem::path(config_dir) / p).string();
}

ConfigTree load_config_dir(const std::string& config_dir) {
  // Each file owns its sections, so that no file silently overrides another.
  const std::pair<const char*, std::set<std::string>> files[] = {
      {"vehicle.yaml", {"vehicle"}},
      {"controller.yaml", {"controller", "failsafe"}},
      {"bench.yaml",
       {"bench", "sensors", "disturbance", "perturbation", "reference", "realtime", "telemetry",
        "dds", "recording"}},
      {"can.yaml", {"can"}},
  };
  ConfigTree tree;
  for (const auto& [name, sections] : files) {
    const std::filesystem::path path = std::filesystem::path(config_dir) / name;
    if (!std::filesystem::is_regular_file(path)) {
      throw ConfigError(path.string() +
                        ": missing (the config directory must hold vehicle.yaml, "
                        "controller.yaml, bench.yaml and can.yaml)");
    }
    ConfigTree file_tree;
    file_tree.merge_file(path.string());
    for (const auto& [key, entry] : file_tree.entries()) {
      const std::string section = key.substr(0, key.find('.'));
      if (sections.count(section) == 0) {
        schema::fail(entry, key,
                     "section '" + section + "' does not belong in " + name +
                         " (each file of the config directory holds its own sections)");
      }
    }
    tree.merge_tree(file_tree);
  }
  return tree;
}

ConfigTree load_config(const std::string& config_dir, const std::vector<std::string>& overlays,
                       const std::vector<std::string>& assignments) {
  ConfigTree tree = load_config_dir(config_dir);
  for (const std::string& overlay : overlays) {
    if (!std::filesystem::is_regular_file(overlay)) {
      throw ConfigError(overlay + ": overlay file not found");
    }
    tree.merge_file(overlay);
  }
  for (const std::string& assignment : assignments) tree.apply_assignment(assignment);
  return tree;
}

}  // namespace hilbench::server
