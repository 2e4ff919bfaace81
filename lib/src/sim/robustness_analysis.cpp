#include "flemc/sim/robustness_analysis.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "flemc/sim/loop_conditions.hpp"

namespace flemc {
namespace {

/// A perturbation p >= start grows until the loop's radius reaches 1: coarse steps, then
/// bisection. Returns the crossing, or +infinity when none lies within [start, limit].
/// kBisections: 40 halvings of one coarse step leave ~1e-12 of it.
constexpr int kBisections = 40;

double firstCrossing(const std::function<double(double)>& radius_at, double start, double step,
                     double limit, bool geometric) {
  double stable = start;
  while (true) {
    const double next = geometric ? stable * step : stable + step;
    if (next > limit) return std::numeric_limits<double>::infinity();
    if (radius_at(next) >= 1.0) {
      double lo = stable, hi = next;
      for (int k = 0; k < kBisections; ++k) {
        const double mid = geometric ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
        if (radius_at(mid) >= 1.0) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      return lo;
    }
    stable = next;
  }
}

/// Coarse steps of the margin searches: 5 % in gain, 2 degrees in phase, a quarter of a control
/// step in delay (fine enough not to step over a stable gap of a few per cent).
constexpr double kGainStep = 1.05;
constexpr double kPhaseStep_rad = 2.0 * std::numbers::pi / 180.0;
constexpr double kDelayStepFraction = 0.25;

ChannelMargins groupMargins(const FlEmcDesign& design, const FlEmcLoopConditions& conditions,
                            ChannelGroup group) {
  ChannelMargins m;
  m.spectral_radius = checkFlEmcGroupStability(design, conditions, group);
  if (!m.stable()) return m;  // no margins of an unstable loop: all zero
  const int g = static_cast<int>(group);
  const double nominal_gain = conditions.plant_gain[g];
  const auto withGain = [&](double factor) {
    FlEmcLoopConditions c = conditions;
    c.plant_gain[g] = nominal_gain * factor;
    return checkFlEmcGroupStability(design, c, group);
  };
  m.gain_margin_upper = firstCrossing(withGain, 1.0, kGainStep, kMaxGainMarginSearched, true);
  m.gain_margin_lower =
      1.0 / firstCrossing([&](double inverse) { return withGain(1.0 / inverse); }, 1.0,
                          kGainStep, kMaxGainMarginSearched, true);
  m.phase_margin_rad = firstCrossing(
      [&](double phase) {
        FlEmcLoopConditions c = conditions;
        c.plant_phase_rad = phase;
        return checkFlEmcGroupStability(design, c, group);
      },
      0.0, kPhaseStep_rad, std::numbers::pi, false);
  m.delay_margin_s = firstCrossing(
      [&](double delay_s) {
        FlEmcLoopConditions c = conditions;
        c.extra_latency_s = conditions.extra_latency_s + delay_s;
        return checkFlEmcGroupStability(design, c, group);
      },
      0.0, kDelayStepFraction * design.step_s(), kMaxDelayMarginSearched_s, false);
  return m;
}

/// Visits every point of an n-axis grid (values[axis][k]).
void forEachGridPoint(const std::array<std::vector<double>, kNumUncertaintyAxes>& values,
                      const std::function<void(const UncertaintyPoint&)>& visit) {
  std::array<size_t, kNumUncertaintyAxes> index{};
  while (true) {
    UncertaintyPoint u;
    for (int a = 0; a < kNumUncertaintyAxes; ++a) u[a] = values[a][index[a]];
    visit(u);
    int a = 0;
    while (a < kNumUncertaintyAxes && ++index[a] == values[a].size()) index[a++] = 0;
    if (a == kNumUncertaintyAxes) return;
  }
}

}  // namespace

bool FlEmcMargins::stable() const {
  for (const ChannelMargins& m : group) {
    if (!m.stable()) return false;
  }
  return true;
}

FlEmcMargins flEmcMargins(const FlEmcDesign& design, const FlEmcLoopConditions& conditions) {
  FlEmcMargins result;
  result.delay_margin_s = std::numeric_limits<double>::infinity();
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const auto group = static_cast<ChannelGroup>(g);
    result.group[g] = groupMargins(design, conditions, group);
    if (result.group[g].delay_margin_s < result.delay_margin_s) {
      result.delay_margin_s = result.group[g].delay_margin_s;
      result.delay_margin_group = group;
    }
  }
  return result;
}

UncertaintyPoint nominalUncertaintyPoint() { return {1.0, 1.0, 1.0, 0.0, 1.0}; }

FlEmcLoopConditions conditionsAt(const FlEmcLoopConditions& nominal, const UncertaintyPoint& u) {
  const auto at = [&](UncertaintyAxis axis) { return u[static_cast<int>(axis)]; };
  FlEmcLoopConditions c = nominal;
  const double mass = at(UncertaintyAxis::kMassScale);
  const double inertia = at(UncertaintyAxis::kInertiaScale);
  const double k_f = at(UncertaintyAxis::kThrustCoefficientScale);
  // As loopConditionsFromScenario.
  c.plant_gain[static_cast<int>(ChannelGroup::kHorizontal)] *=
      horizontalPlantGain(k_f, inertia, mass, nominal.accelerometer_rate_hz > 0.0);
  c.plant_gain[static_cast<int>(ChannelGroup::kVertical)] *= k_f / mass;
  c.plant_gain[static_cast<int>(ChannelGroup::kYaw)] *= 1.0 / inertia;
  c.rotor_time_constant_s *= at(UncertaintyAxis::kRotorLagScale);
  // The pose samples (position and attitude: a motion-capture or vision link) arrive late;
  // the IMU's own latency is what the vehicle's firmware states.
  c.position_latency_s += at(UncertaintyAxis::kUnstatedLatency);
  c.attitude_latency_s += at(UncertaintyAxis::kUnstatedLatency);
  return c;
}

UncertaintyResult checkUncertaintySet(const FlEmcDesign& design,
                                      const FlEmcLoopConditions& nominal,
                                      const UncertaintySet& set) {
  std::array<std::vector<double>, kNumUncertaintyAxes> values;
  for (int a = 0; a < kNumUncertaintyAxes; ++a) {
    const UncertainRange& range = set.range(static_cast<UncertaintyAxis>(a));
    const int points = range.lower == range.upper ? 1 : set.points;
    for (int k = 0; k < points; ++k) values[a].push_back(range.at(k, points));
  }
  UncertaintyResult result;
  result.worst_spectral_radius = -1.0;
  forEachGridPoint(values, [&](const UncertaintyPoint& u) {
    const FlEmcStability s = checkFlEmcStability(design, conditionsAt(nominal, u));
    ++result.points;
    if (!s.stable()) ++result.unstable_points;
    for (int g = 0; g < kNumChannelGroups; ++g) {
      if (s.spectral_radius[g] >= 1.0) ++result.unstable_points_per_group[g];
    }
    if (s.worst_spectral_radius > result.worst_spectral_radius) {
      result.worst_spectral_radius = s.worst_spectral_radius;
      result.worst_group = s.worst_group;
      result.worst_point = u;
    }
  });
  return result;
}

std::vector<StabilityMapCell> stabilityMap(const FlEmcDesign& design,
                                           const FlEmcLoopConditions& nominal,
                                           const UncertaintySet& set,
                                           const StabilityMapOptions& map) {
  std::vector<StabilityMapCell> cells;
  cells.reserve(static_cast<size_t>(map.points) * map.points);
  const UncertainRange& x_range = set.range(map.x);
  const UncertainRange& y_range = set.range(map.y);
  for (int iy = 0; iy < map.points; ++iy) {
    for (int ix = 0; ix < map.points; ++ix) {
      UncertaintyPoint u = nominalUncertaintyPoint();
      u[static_cast<int>(map.x)] = x_range.at(ix, map.points);
      u[static_cast<int>(map.y)] = y_range.at(iy, map.points);
      const FlEmcStability s = checkFlEmcStability(design, conditionsAt(nominal, u));
      cells.push_back({u[static_cast<int>(map.x)], u[static_cast<int>(map.y)],
                       s.worst_spectral_radius, s.worst_group});
    }
  }
  return cells;
}

FlEmcLoopConditions nominalAnalysisConditions(const Scenario& scenario, const Vehicle& vehicle) {
  Scenario sensors_only = scenario;
  sensors_only.mismatch = ModelMismatch{};
  return loopConditionsFromScenario(sensors_only, vehicle);
}

}  // namespace flemc
