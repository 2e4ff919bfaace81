#include "flemc/planners/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "flemc/model/flat_map.hpp"

namespace flemc {

namespace {

std::string format(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

}  // namespace

DynamicLimits DynamicLimits::forVehicle(const Vehicle& vehicle, double max_velocity_m_s,
                                        double max_acceleration_m_s2, double max_tilt_rad,
                                        double max_body_rate_xy_rad_s, double max_body_rate_z_rad_s) {
  DynamicLimits limits;
  limits.max_velocity_m_s = max_velocity_m_s;
  limits.max_acceleration_m_s2 = max_acceleration_m_s2;
  limits.max_tilt_rad = max_tilt_rad;
  limits.max_body_rate_xy_rad_s = max_body_rate_xy_rad_s;
  limits.max_body_rate_z_rad_s = max_body_rate_z_rad_s;
  limits.min_zeta_m_s2 = std::max(vehicle.zetaMin(), kPlanZetaFloor);
  limits.max_zeta_m_s2 = vehicle.zetaMax();
  limits.max_torque_Nm = vehicle.torqueLimits();
  return limits;
}

void DynamicLimits::validate() const {
  const auto positive = [](double x, const char* name) {
    if (!(std::isfinite(x) && x > 0.0)) {
      throw std::invalid_argument(std::string("limit ") + name + " must be finite and positive, got " +
                                  format(x));
    }
  };
  positive(max_velocity_m_s, "max_velocity");
  positive(max_acceleration_m_s2, "max_acceleration");
  positive(max_tilt_rad, "max_tilt");
  positive(max_body_rate_xy_rad_s, "max_body_rate_xy");
  positive(max_body_rate_z_rad_s, "max_body_rate_z");
  positive(max_zeta_m_s2, "zeta_max (vehicle thrust range)");
  for (int i = 0; i < 3; ++i) positive(max_torque_Nm[i], "torque limit (vehicle)");
  if (max_tilt_rad >= std::numbers::pi / 2) {
    throw std::invalid_argument("limit max_tilt = " + format(max_tilt_rad) +
                                " rad must be below pi/2 (the FL domain D ends at tilt pi/2)");
  }
  if (!(min_zeta_m_s2 < kGravity && kGravity < max_zeta_m_s2)) {
    throw std::invalid_argument("no trajectory can meet the thrust range: hovering needs zeta = g = " +
                                format(kGravity) + " m/s^2 inside [" + format(min_zeta_m_s2) + ", " +
                                format(max_zeta_m_s2) + "] (vehicle rotor speed limits)");
  }
}

LimitBounds LimitBounds::fromLimits(const DynamicLimits& l) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LimitBounds b;
  const auto set = [&](LimitId id, double lo, double hi, double scale, double hover = 0.0) {
    const int i = static_cast<int>(id);
    b.lower[i] = lo / scale;
    b.upper[i] = hi / scale;
    b.scale[i] = scale;
    b.hover[i] = hover / scale;
  };
  const double wxy2 = l.max_body_rate_xy_rad_s * l.max_body_rate_xy_rad_s;
  set(LimitId::kZeta, l.min_zeta_m_s2, l.max_zeta_m_s2, l.max_zeta_m_s2, kGravity);
  set(LimitId::kBodyRateXy, -kInf, wxy2, wxy2);
  set(LimitId::kBodyRateZ, -l.max_body_rate_z_rad_s, l.max_body_rate_z_rad_s, l.max_body_rate_z_rad_s);
  set(LimitId::kTilt, std::cos(l.max_tilt_rad), kInf, 1.0, 1.0);
  set(LimitId::kVelocity, -kInf, l.max_velocity_m_s * l.max_velocity_m_s,
      l.max_velocity_m_s * l.max_velocity_m_s);
  set(LimitId::kAcceleration, -kInf, l.max_acceleration_m_s2 * l.max_acceleration_m_s2,
      l.max_acceleration_m_s2 * l.max_acceleration_m_s2);
  for (int i = 0; i < 3; ++i) {
    set(static_cast<LimitId>(static_cast<int>(LimitId::kTorqueX) + i), -l.max_torque_Nm[i],
        l.max_torque_Nm[i], l.max_torque_Nm[i]);
  }
  return b;
}

double LimitBounds::closeness(int limit, double v) const {
  const double h = hover[limit];
  double c = -std::numeric_limits<double>::infinity();
  if (std::isfinite(upper[limit]) && upper[limit] > h) c = std::max(c, (v - h) / (upper[limit] - h));
  if (std::isfinite(lower[limit]) && lower[limit] < h) c = std::max(c, (h - v) / (h - lower[limit]));
  return c;
}

std::string FeasibilityReport::violations() const {
  std::string out;
  const auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
  if (!inside_domain) add(domain_message);
  for (const LimitCheck& c : checks) {
    if (c.satisfied) continue;
    const bool lower = c.name.rfind("min_", 0) == 0;
    add(c.name + " " + format(c.value) + (lower ? " < " : " > ") + format(c.limit) + " " + c.unit +
        " at t = " + format(c.t_s) + " s (by " + format(std::abs(c.margin) * 100.0) + "%)");
  }
  return out;
}

FeasibilityReport checkFeasibility(const PlannedTrajectory& trajectory, const Vehicle& vehicle,
                                   const DynamicLimits& limits, int samples_per_segment,
                                   double rel_tol) {
  if (samples_per_segment < 1) throw std::invalid_argument("samples_per_segment must be >= 1");
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  FeasibilityReport report;
  struct Row {
    const char* name;
    const char* unit;
    double limit;
    bool lower;
    double at_hover;  ///< the value at rest, level, zeta = g
    int time_power;   ///< stretching time by k scales (value - at_hover) by 1/k^time_power
  };
  const Row rows[] = {
      {"max_speed", "m/s", limits.max_velocity_m_s, false, 0.0, 1},
      {"max_acceleration", "m/s^2", limits.max_acceleration_m_s2, false, 0.0, 2},
      {"min_zeta", "m/s^2", limits.min_zeta_m_s2, true, kGravity, 2},
      {"max_zeta", "m/s^2", limits.max_zeta_m_s2, false, kGravity, 2},
      {"max_body_rate_xy", "rad/s", limits.max_body_rate_xy_rad_s, false, 0.0, 1},
      {"max_body_rate_z", "rad/s", limits.max_body_rate_z_rad_s, false, 0.0, 1},
      {"max_tilt", "rad", limits.max_tilt_rad, false, 0.0, 2},  // tan(tilt) ~ |a_xy| / g
      {"max_torque_x", "N m", limits.max_torque_Nm[0], false, 0.0, 2},
      {"max_torque_y", "N m", limits.max_torque_Nm[1], false, 0.0, 2},
      {"max_torque_z", "N m", limits.max_torque_Nm[2], false, 0.0, 2},
  };
  constexpr int kRows = sizeof(rows) / sizeof(rows[0]);
  for (const Row& r : rows) {
    LimitCheck c;
    c.name = r.name;
    c.unit = r.unit;
    c.limit = r.limit;
    c.value = r.lower ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    report.checks.push_back(c);
  }
  // Relative distance of a value to row i's limit: positive inside, negative beyond it.
  const auto margin_of = [&](int i, double value) {
    return (rows[i].lower ? value - rows[i].limit : rows[i].limit - value) / std::abs(rows[i].limit);
  };
  // The time stretch that brings a value beyond row i's limit back to it, were the plan slowed
  // uniformly near rest (an estimate elsewhere: a repair iterates on it).
  const auto stretch_for = [&](int i, double value) {
    const double ratio = (value - rows[i].at_hover) / (rows[i].limit - rows[i].at_hover);
    return std::pow(std::max(ratio, 1.0), 1.0 / rows[i].time_power);
  };
  const PiecewisePolynomial<3>& p = trajectory.position();
  report.segment_stretch.assign(static_cast<std::size_t>(p.numSegments()), 1.0);
  report.segment_inside_domain.assign(static_cast<std::size_t>(p.numSegments()), true);
  const auto visit = [&](int segment, double t) {
    ++report.samples;
    const FlatOutputs y = trajectory.sample(t);
    const FlatMapResult r = flat_map.evaluate(y);
    if (r.status != DomainStatus::kInside) {
      if (report.inside_domain) {
        report.domain_message = std::string("outside the FL domain at t = ") + format(t) + " s: " +
                                describe(r.status);
      }
      report.inside_domain = false;
      report.segment_inside_domain[static_cast<std::size_t>(segment)] = false;
      return;
    }
    const double values[kRows] = {
        y.v_W.norm(),
        y.a_W.norm(),
        r.x.zeta,
        r.x.zeta,
        r.x.w_B.head<2>().norm(),
        std::abs(r.x.w_B[2]),
        std::acos(std::clamp(r.cos_tilt, -1.0, 1.0)),
        std::abs(r.torque_B_Nm[0]),
        std::abs(r.torque_B_Nm[1]),
        std::abs(r.torque_B_Nm[2]),
    };
    for (int i = 0; i < kRows; ++i) {
      LimitCheck& c = report.checks[i];
      const bool extreme = rows[i].lower ? values[i] < c.value : values[i] > c.value;
      if (extreme) {
        c.value = values[i];
        c.t_s = t;
      }
      if (margin_of(i, values[i]) < -rel_tol) {
        double& stretch = report.segment_stretch[static_cast<std::size_t>(segment)];
        stretch = std::max(stretch, stretch_for(i, values[i]));
      }
    }
  };
  for (int s = 0; s < p.numSegments(); ++s) {
    for (int i = 0; i < samples_per_segment; ++i) {
      visit(s, p.startTime(s) + p.duration(s) * i / samples_per_segment);
    }
  }
  visit(p.numSegments() - 1, p.totalDuration());
  for (int i = 0; i < kRows; ++i) {
    LimitCheck& c = report.checks[i];
    if (!std::isfinite(c.value)) {  // no sample inside D
      c.value = c.limit;
      c.margin = 0.0;
      c.satisfied = false;
      continue;
    }
    c.margin = margin_of(i, c.value);
    c.satisfied = c.margin >= -rel_tol;
  }
  report.feasible = report.inside_domain;
  for (const LimitCheck& c : report.checks) report.feasible = report.feasible && c.satisfied;
  return report;
}

}  // namespace flemc
