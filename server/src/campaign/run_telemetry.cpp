#include "hilbench/server/campaign/run_telemetry.hpp"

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
