#include "hilbench/controller/discretization.hpp"

namespace hilbench::controller {

std::string_view to_string(Discretization d) {
  switch (d) {
    case Discretization::kForwardEuler:
      return "euler";
    case Discretization::kZeroOrderHold:
      return "zoh";
    case Discretization::kTustin:
      return "tustin";
  }
  return "unknown";
}

std::optional<Discretization> discretization_from_string(std::string_view name) {
  for (const auto d :
       {Discretization::kForwardEuler, Discretization::kZeroOrderHold, Discretization::kTustin}) {
    if (name == to_string(d)) {
      return d;
    }
  }
  return std::nullopt;
}

}  // namespace hilbench::controller
