#pragma once
// One axis's attitude reference during a campaign step, as a function of the time t since the
// step started (degrees, and degrees per second for the rate):
//
//   hold    r = offset
//   step    r = offset + amplitude [t >= at]
//   ramp    r = offset + amplitude clamp((t - at) / ramp_time, 0, 1)       r' = amplitude /
//   ramp_time sine    r = offset + amplitude sin(2 pi f t + phase)                   r' = 2 pi f
//   amplitude cos(.) square  r = offset + amplitude sgn(sin(2 pi f t + phase)), sgn(0) = +1  r' = 0
//   chirp   r = offset + amplitude sin(phi(t)), linear sweep from f to f_end over sweep_time:
//           phi(t) = 2 pi (f t + (f_end - f) t^2 / (2 sweep_time)) for t <= sweep_time, then the
//           phase keeps growing at f_end;  r' = amplitude phi'(t) cos(phi(t))
//   script  an RC stick script: r = value_k for t_k <= t < t_{k+1} (a pilot's stick moves in
//           steps), value_0 before t_0, the last value after the last point; r' = 0
//
// A plain value type with fixed storage, evaluated on the real-time thread: no allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hilbench::server {

enum class ShapeKind : std::uint8_t { kHold, kStep, kRamp, kSine, kSquare, kChirp, kScript };

inline constexpr std::size_t kMaxScriptPoints = 16;

struct ReferenceShape {
  ShapeKind kind = ShapeKind::kHold;
  double offset_deg = 0.0;
  double amplitude_deg = 0.0;
  double at_s = 0.0;              ///< step, ramp: when it starts
  double ramp_time_s = 1.0;       ///< ramp: time to reach offset + amplitude (> 0)
  double frequency_hz = 0.0;      ///< sine, square; chirp: start frequency
  double frequency_end_hz = 0.0;  ///< chirp
  double sweep_time_s = 1.0;      ///< chirp (> 0)
  double phase_rad = 0.0;         ///< sine, square
  std::array<double, kMaxScriptPoints> script_time_s{};
  std::array<double, kMaxScriptPoints> script_deg{};
  std::size_t script_points = 0;
};

struct ShapeValue {
  double value_deg = 0.0;
  double rate_deg_s = 0.0;
};

ShapeValue evaluate(const ReferenceShape& shape, double t_s);

const char* shape_kind_name(ShapeKind kind);

/// The attitude references and altitude of one campaign step, paper order [pitch, roll, yaw].
struct StepReference {
  std::array<ReferenceShape, 3> axes{};
  double altitude_m = -1.0;  ///< < 0: keep the altitude the pilot had
};

/// A compact one-line text form, for the DDS command that loads a step's references (its text
/// field holds 255 characters, so scripts of more than a few points do not fit: encode returns
/// "" when the text would be longer than max_chars). Grammar, axes in order pitch, roll, yaw:
///   <axis>;<axis>;<axis>;alt=<m>     axis = kind:v1,v2,...  (the fields kind takes, in the
///   order of ReferenceShape, numbers in %.9g)
std::string encode_step_reference(const StepReference& reference, std::size_t max_chars = 255);
/// Parses encode_step_reference's text; throws std::invalid_argument naming the bad part.
StepReference decode_step_reference(std::string_view text);

}  // namespace hilbench::server
