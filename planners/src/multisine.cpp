#include "flemc/planners/multisine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace flemc {

double Multisine::evaluate(double t_s, int derivative) const {
  double sum = 0.0;
  for (std::size_t j = 0; j < frequencies_hz.size(); ++j) {
    const double w = 2.0 * std::numbers::pi * frequencies_hz[j];
    // d^q/dt^q sin(w t + phi) = w^q sin(w t + phi + q pi / 2)
    sum += amplitudes[j] * std::pow(w, derivative) *
           std::sin(w * t_s + phases_rad[j] + derivative * std::numbers::pi / 2.0);
  }
  return sum;
}

double Multisine::peak(double duration_s, int samples) const {
  double largest = 0.0;
  for (int i = 0; i <= samples; ++i) {
    largest = std::max(largest, std::abs(evaluate(duration_s * i / samples)));
  }
  return largest;
}

std::vector<double> schroederPhases(const std::vector<double>& amplitudes) {
  const double power = std::accumulate(amplitudes.begin(), amplitudes.end(), 0.0,
                                       [](double s, double a) { return s + a * a; });
  std::vector<double> phases(amplitudes.size(), 0.0);
  if (!(power > 0.0)) return phases;
  for (std::size_t j = 0; j < amplitudes.size(); ++j) {
    double sum = 0.0;
    for (std::size_t l = 0; l < j; ++l) sum += static_cast<double>(j - l) * amplitudes[l] * amplitudes[l] / power;
    phases[j] = std::remainder(-2.0 * std::numbers::pi * sum, 2.0 * std::numbers::pi);
  }
  return phases;
}

double crestFactor(const Multisine& m, double duration_s, int samples) {
  double power = 0.0;
  for (double a : m.amplitudes) power += a * a;
  return m.peak(duration_s, samples) / std::sqrt(power / 2.0);
}

}  // namespace flemc
