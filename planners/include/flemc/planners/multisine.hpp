#pragma once
// A multisine m(t) = sum_j A_j sin(2 pi f_j t + phi_j) and Schroeder's phase choice, which keeps
// its peak (crest factor) low for a given power spectrum, so that the most excitation fits
// under an amplitude limit.

#include <vector>

namespace flemc {

struct Multisine {
  std::vector<double> frequencies_hz;
  std::vector<double> amplitudes;  ///< in the signal's unit
  std::vector<double> phases_rad;

  /// d^q m / dt^q at t [s].
  double evaluate(double t_s, int derivative = 0) const;
  /// Largest |m(t)| on a grid of `samples` points over [0, duration_s].
  double peak(double duration_s, int samples) const;
};

/// Schroeder's phases for components of these amplitudes (in ascending frequency):
/// phi_j = -2 pi sum_{l<j} (j - l) p_l with p_l = A_l^2 / sum A^2 (M. R. Schroeder, "Synthesis of
/// low-peak-factor signals and binary sequences with low autocorrelation", 1970). For equal
/// amplitudes this is phi_j = -pi j (j - 1) / K.
std::vector<double> schroederPhases(const std::vector<double>& amplitudes);

/// Peak over RMS of m on the grid of Multisine::peak (RMS from the amplitudes: sqrt(sum A^2 / 2),
/// exact for harmonics of 1 / duration_s).
double crestFactor(const Multisine& m, double duration_s, int samples);

}  // namespace flemc
