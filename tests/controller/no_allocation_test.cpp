// AttitudeController::step and record_applied must not allocate. This file replaces the global
// operator new for the whole controller_tests binary (the only file allowed to), counting calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hilbench/controller/attitude_controller.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_aligned_alloc(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded == 0 ? a : rounded)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_alloc(size); }
void* operator new[](std::size_t size) { return counted_alloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t align) {
  return counted_aligned_alloc(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return counted_aligned_alloc(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace hilbench::controller {
namespace {

TEST(NoAllocation, CounterWorks) {
  const long before = g_allocations.load();
  auto* p = new int(3);
  delete p;
  EXPECT_EQ(g_allocations.load() - before, 1);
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
      const long before = g_allocations.load();
      for (int k = 0; k < 1000; ++k) {
        m.angle_rad = Eigen::Vector3d(0.01, -0.02, 3.1) * (1.0 + 1e-3 * k);
        m.rate_rad_s = Eigen::Vector3d(0.1, 0.2, -0.3);
        const AttitudeCommand cmd = controller.step(state, ref, m);
        controller.record_applied(state, cmd.u.cwiseMax(-1.0).cwiseMin(1.0));
        sum += cmd.u;
      }
      const long allocations = g_allocations.load() - before;
      EXPECT_EQ(allocations, 0);
      EXPECT_TRUE(sum.allFinite());
    }
  }
}

}  // namespace
}  // namespace hilbench::controller
