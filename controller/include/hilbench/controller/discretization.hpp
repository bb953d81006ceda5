#pragma once
#include <optional>
#include <string_view>

namespace hilbench::controller {

/// How the controller's continuous-time internal dynamics (robust compensator states z1, z2 and
/// the error integral e3) are advanced over one controller period T.
enum class Discretization {
  kForwardEuler,   ///< x[k] = x[k-1] + T f(x[k-1], in[k-1]); needs f_l T < 2 to be stable
  kZeroOrderHold,  ///< exact for inputs held over the period: x[k] = Phi x[k-1] + Gamma in[k-1]
  kTustin,         ///< trapezoidal (bilinear): inputs averaged over the period ends
};

std::string_view to_string(Discretization d);
std::optional<Discretization> discretization_from_string(
    std::string_view name);  // euler|zoh|tustin

}  // namespace hilbench::controller
