#include "flemc/sim/wind.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "flemc/schema/validator.hpp"

namespace flemc {
void WindOptions::validate() const { validateConfigStruct(*this, "wind"); }

WindModel::WindModel(const WindOptions& options, double step_s, std::uint64_t seed)
    : options_(options), step_s_(step_s) {
  options_.validate();
  if (!(std::isfinite(step_s) && step_s > 0.0))
    throw std::invalid_argument("wind: physics step must be positive");
  const double airspeed_m_s =
      std::max(options_.mean_W_m_s.norm(), options_.turbulence.min_airspeed_m_s);
  const double correlation_time_s = options_.turbulence.length_scale_m / airspeed_m_s;
  correlation_ = std::exp(-step_s_ / correlation_time_s);
  innovation_sigma_m_s_ =
      options_.turbulence.intensity_m_s * std::sqrt(1.0 - correlation_ * correlation_);
  turbulent_ = (options_.turbulence.intensity_m_s.array() > 0.0).any();
  reset(seed);
}

void WindModel::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  step_index_ = 0;
  turbulence_W_m_s_ = turbulent_
      ? Vec3(options_.turbulence.intensity_m_s.cwiseProduct(rng_.normal3()))
      : Vec3::Zero();
}

Vec3 WindModel::deterministicWindW(double t_s) const {
  Vec3 wind = options_.mean_W_m_s;
  for (const GustOptions& g : options_.gusts) {
    const double local = t_s - g.start_s;
    if (local < 0.0 || local > g.duration_s) continue;
    wind += 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * local / g.duration_s)) *
            g.amplitude_W_m_s;
  }
  return wind;
}

Vec3 WindModel::windW() const { return deterministicWindW(time_s()) + turbulence_W_m_s_; }

void WindModel::advance() {
  ++step_index_;
  if (turbulent_) {
    turbulence_W_m_s_ = correlation_ * turbulence_W_m_s_ +
                        innovation_sigma_m_s_.cwiseProduct(rng_.normal3());
  }
}

}  // namespace flemc
