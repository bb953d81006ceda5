#include "hilbench/server/campaign/run_telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace hilbench::server::campaign {

double tracking_error_deg(const AttitudeSample& s, int axis) {
  const auto a = static_cast<std::size_t>(axis);
  double e = s.reference_deg[a] - s.angle_deg[a];
  if (axis == 2) e = std::remainder(e, 360.0);
  return e;
}

std::optional<ReferencePoint> reference_at(const std::vector<ReferencePoint>& samples, double t_s,
                                           std::size_t& cursor,
                                           const std::vector<double>& breaks_s) {
  while (cursor < samples.size() && samples[cursor].t_s <= t_s) ++cursor;
  if (cursor == 0) return std::nullopt;  // none heard yet
  const ReferencePoint& a = samples[cursor - 1];
  if (cursor == samples.size() || a.t_s == t_s) return a;
  const ReferencePoint& b = samples[cursor];
  // A program change between the two samples: no line across it.
  const auto brk = std::upper_bound(breaks_s.begin(), breaks_s.end(), a.t_s);
  if (brk != breaks_s.end() && *brk <= b.t_s) return t_s < *brk ? a : b;
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  ReferencePoint r;
  r.t_s = t_s;
  for (std::size_t i = 0; i < 3; ++i) {
    double d = b.reference_deg[i] - a.reference_deg[i];
    if (i == 2) d = std::remainder(d, 360.0);
    r.reference_deg[i] = a.reference_deg[i] + w * d;
  }
  r.reference_deg[2] = std::remainder(r.reference_deg[2], 360.0);
  if (r.reference_deg[2] == -180.0) r.reference_deg[2] = 180.0;
  r.altitude_m = a.altitude_m + w * (b.altitude_m - a.altitude_m);
  return r;
}

void write_telemetry_csv(const std::string& path, const RunTelemetry& t) {
  const std::string partial = path + ".partial";
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(partial.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot write the run's telemetry");
  std::fprintf(f.get(),
               "t_s,pitch_deg,roll_deg,yaw_deg,ref_pitch_deg,ref_roll_deg,ref_yaw_deg,altitude_m,"
               "ref_altitude_m,failsafe,cmd_1,cmd_2,cmd_3,cmd_4,cmd_5,cmd_6,ctrl_err_pitch_deg,"
               "ctrl_err_roll_deg,ctrl_err_yaw_deg\n");
  std::size_t esc = 0;
  for (const AttitudeSample& s : t.attitude) {
    while (esc + 1 < t.esc.size() && t.esc[esc + 1].t_s <= s.t_s) ++esc;
    std::fprintf(f.get(), "%.6f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%d", s.t_s, s.angle_deg[0],
                 s.angle_deg[1], s.angle_deg[2], s.reference_deg[0], s.reference_deg[1],
                 s.reference_deg[2], s.altitude_m, s.altitude_reference_m, s.failsafe);
    for (std::size_t k = 0; k < 6; ++k) {
      const bool have = !t.esc.empty() && t.esc[esc].t_s <= s.t_s;
      std::fprintf(f.get(), ",%d", have ? t.esc[esc].command_raw[k] : 0);
    }
    for (std::size_t a = 0; a < 3; ++a) {
      if (s.has_controller_error) {
        std::fprintf(f.get(), ",%.5f", s.controller_error_deg[a]);
      } else {
        std::fputs(",nan", f.get());
      }
    }
    std::fputc('\n', f.get());
  }
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) {
    throw std::runtime_error(path + ": writing the run's telemetry failed");
  }
  f.reset();
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot rename " + partial + " into place");
  }
}

}  // namespace hilbench::server::campaign
