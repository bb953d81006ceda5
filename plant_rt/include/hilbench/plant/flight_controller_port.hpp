#pragma once
// The plant's only window to a flight controller: it pushes sensor samples out and reads ESC
// commands back. A lockstep simulation implements it in-process; the CAN bench implements it
// with emulated DroneCAN nodes. Implementations called from a stepping loop must not allocate,
// lock or block.
#include <Eigen/Core>

#include "hilbench/plant/hexarotor_plant.hpp"
#include "hilbench/plant/imu_model.hpp"

namespace hilbench::plant {

class FlightControllerPort {
 public:
  virtual ~FlightControllerPort() = default;
  /// An IMU sample is ready (at the IMU rate).
  virtual void on_imu_sample(const ImuSample& sample) = 0;
  /// A magnetometer sample is ready (at the magnetometer rate).
  virtual void on_mag_sample(double time_s, const Eigen::Vector3d& field_body_gauss) = 0;
  /// Start of a physics step at time_s, after that instant's sensor samples: the port may
  /// update the commands the plant integrates over the coming step. `truth` is offered for
  /// logging and for the paper-reproduction "true state" feedback mode only.
  virtual void on_physics_tick(double time_s, const PlantState& truth,
                               ActuatorInput& actuators) = 0;
};

}  // namespace hilbench::plant
