#pragma once
// Small helpers shared by the plant tests.
#include <array>
#include <cmath>

#include "hilbench/plant/hexarotor_plant.hpp"

namespace hilbench::plant::test {

inline ActuatorInput uniform_command(int command) {
  ActuatorInput input;
  input.esc_command.fill(command);
  return input;
}

/// Steady rotor speed of an ESC command: w_ss = w_max cmd / 8191.
inline double speed_of_command(const HexarotorPlant& plant, int command) {
  return plant.vehicle().rotor.max_speed_rad_s * command / static_cast<double>(kEscCommandMax);
}

/// Sets the rotor speeds to the steady speeds of the commands, so that w' = 0 exactly and the
/// rotor spin-up reaction torque vanishes.
inline void match_rotor_speeds(const HexarotorPlant& plant, const ActuatorInput& input,
                               PlantState& state) {
  for (int k = 0; k < kRotorCount; ++k) {
    state.rotor_speed_rad_s[k] = speed_of_command(plant, input.esc_command[k]);
  }
}

inline int rounded_hover_command(const HexarotorPlant& plant) {
  return static_cast<int>(std::lround(plant.hover_command()));
}

}  // namespace hilbench::plant::test
