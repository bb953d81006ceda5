// AttitudeController::step and record_applied must not allocate. This file replaces the global
// operator new for the whole controller_tests binary (the only file allowed to), counting calls.
#include <gtest/gtest.h>

#include "common/counting_allocator.hpp"
#include "hilbench/controller/attitude_controller.hpp"

namespace hilbench::controller {
namespace {

TEST(NoAllocation, CounterWorks) {
  const long before = hilbench::testing::allocation_count();
  auto* p = new int(3);
  delete p;
  EXPECT_EQ(hilbench::testing::allocation_count() - before, 1);
}

TEST(NoAllocation, StepDoesNotAllocate) {
  for (const Discretization method :
       {Discretization::kForwardEuler, Discretization::kZeroOrderHold, Discretization::kTustin}) {
    for (const ControlMode mode : {ControlMode::kLqr, ControlMode::kLqrRobust}) {
      AttitudeControllerConfig c;
      c.discretization = method;
      c.mode = mode;
      const AttitudeController controller(c);  // construction may allocate
      AttitudeControllerState state;
      AttitudeReference ref;
      AttitudeMeasurement m;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      const long before = hilbench::testing::allocation_count();
      for (int k = 0; k < 1000; ++k) {
        m.angle_rad = Eigen::Vector3d(0.01, -0.02, 3.1) * (1.0 + 1e-3 * k);
        m.rate_rad_s = Eigen::Vector3d(0.1, 0.2, -0.3);
        const AttitudeCommand cmd = controller.step(state, ref, m);
        controller.record_applied(state, cmd.u.cwiseMax(-1.0).cwiseMin(1.0));
        sum += cmd.u;
      }
      const long allocations = hilbench::testing::allocation_count() - before;
      EXPECT_EQ(allocations, 0);
      EXPECT_TRUE(sum.allFinite());
    }
  }
}

}  // namespace
}  // namespace hilbench::controller
