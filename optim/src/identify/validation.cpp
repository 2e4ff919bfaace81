#include "flemc/identify/validation.hpp"

#include <cmath>
#include <stdexcept>

namespace flemc {

void SplitOptions::validate() const {
  if (mode == SplitMode::kFraction && !(fit_fraction > 0.0 && fit_fraction < 1.0)) {
    throw std::invalid_argument("identify.validation.fit_fraction must be in (0, 1)");
  }
  if (mode == SplitMode::kBlocks && !(block_s > 0.0 && validate_every >= 2)) {
    throw std::invalid_argument(
        "identify.validation: block_s must be > 0 and validate_every >= 2");
  }
  if (mode == SplitMode::kTimeRanges) {
    if (validation_ranges_s.empty()) {
      throw std::invalid_argument("identify.validation.ranges_s: at least one [start, end] range");
    }
    for (const auto& r : validation_ranges_s) {
      if (!(r[1] > r[0])) throw std::invalid_argument("identify.validation.ranges_s: end must be > start");
    }
  }
}

SplitData splitForValidation(const IdentificationData& data, const SplitOptions& o) {
  o.validate();
  SplitData out{data, data};
  const std::size_t n = data.size();
  // Airborne time elapsed before each sample (so a fraction refers to flown time).
  std::vector<double> flown(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    flown[i] = flown[i - 1] + (data.airborne[i - 1] ? data.t_s[i] - data.t_s[i - 1] : 0.0);
  }
  const double total = n > 0 ? flown.back() : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    bool validate = false;
    switch (o.mode) {
      case SplitMode::kFraction:
        validate = flown[i] >= o.fit_fraction * total;
        break;
      case SplitMode::kBlocks:
        validate = static_cast<long>(std::floor(flown[i] / o.block_s)) % o.validate_every ==
                   o.validate_every - 1;
        break;
      case SplitMode::kTimeRanges:
        for (const auto& r : o.validation_ranges_s) validate = validate || (data.t_s[i] >= r[0] && data.t_s[i] <= r[1]);
        break;
    }
    out.fit.airborne[i] = data.airborne[i] && !validate;
    out.validation.airborne[i] = data.airborne[i] && validate;
  }
  return out;
}

ChannelMetrics channelMetrics(const std::vector<Vec3>& predicted, const std::vector<Vec3>& measured,
                              const std::vector<char>& mask, int axis) {
  ChannelMetrics m;
  double mean = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (!mask[i]) continue;
    mean += measured[i][axis];
    ++m.samples;
  }
  if (m.samples == 0) return m;
  mean /= static_cast<double>(m.samples);
  double sse = 0.0, sst = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (!mask[i]) continue;
    const double e = predicted[i][axis] - measured[i][axis];
    sse += e * e;
    sst += (measured[i][axis] - mean) * (measured[i][axis] - mean);
  }
  m.rmse = std::sqrt(sse / static_cast<double>(m.samples));
  m.r2 = sst > 0.0 ? 1.0 - sse / sst : 0.0;
  return m;
}

}  // namespace flemc
