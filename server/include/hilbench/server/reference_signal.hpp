#pragma once
// Attitude references of a run, per axis in degrees (paper order [pitch, roll, yaw]):
//   r(t)  = offset + step [t >= step_time] + amplitude sin(frequency t + phase)
//   r'(t) = amplitude frequency cos(frequency t + phase)   (the step contributes no rate)
#include <array>

#include "hilbench/controller/attitude_controller.hpp"
#include "hilbench/server/bench_config.hpp"

namespace hilbench::server {

controller::AttitudeReference attitude_reference(const std::array<AxisReference, 3>& reference,
                                                 double time_s);

}  // namespace hilbench::server
