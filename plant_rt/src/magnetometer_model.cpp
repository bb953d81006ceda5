// Magnetometer: y = R(q)^T m_ned + hard_iron + n, n ~ N(0, noise_std^2) per axis and sample.
#include <cmath>
#include <stdexcept>

#include "hilbench/plant/imu_model.hpp"

namespace hilbench::plant {

MagnetometerModel::MagnetometerModel(const MagParams& params) : params_(params) {
  if (!(std::isfinite(params.rate_hz) && params.rate_hz > 0.0)) {
    throw std::invalid_argument("MagnetometerModel: rate_hz must be > 0");
  }
  if (!(std::isfinite(params.noise_std_gauss) && params.noise_std_gauss >= 0.0)) {
    throw std::invalid_argument("MagnetometerModel: noise_std_gauss must be >= 0");
  }
  if (!params.field_ned_gauss.allFinite() || !params.hard_iron_gauss.allFinite()) {
    throw std::invalid_argument(
        "MagnetometerModel: field_ned_gauss/hard_iron_gauss must be finite");
  }
}

MagState MagnetometerModel::initial_state(std::uint64_t seed) const {
  MagState state;
  state.random = seed_random(seed);
  return state;
}

Eigen::Vector3d MagnetometerModel::sample_gauss(MagState& state,
                                                const Eigen::Quaterniond& q_world_from_body) const {
  const double nx = standard_normal(state.random);
  const double ny = standard_normal(state.random);
  const double nz = standard_normal(state.random);
  return q_world_from_body.conjugate() * params_.field_ned_gauss + params_.hard_iron_gauss +
         params_.noise_std_gauss * Eigen::Vector3d(nx, ny, nz);
}

}  // namespace hilbench::plant
