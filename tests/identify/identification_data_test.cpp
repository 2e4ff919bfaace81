#include "flemc/identify/identification_data.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flemc {
namespace {

IdentificationData ramp(std::size_t n, double step_s) {
  IdentificationData d;
  d.has.position = d.has.rotor_input = true;
  d.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    d.t_s[i] = static_cast<double>(i) * step_s;
    d.rotor_input[i] = Vec4::Constant(0.6);
  }
  return d;
}

TEST(IdentificationData, SanitizeCountsEveryDroppedRowAndGap) {
  IdentificationData d = ramp(100, 0.01);
  d.p_W[10].x() = NAN;                  // non-finite
  d.t_s[20] = d.t_s[19];                // duplicate
  d.t_s[30] = d.t_s[28] - 0.001;        // backwards
  for (std::size_t i = 60; i < 100; ++i) d.t_s[i] += 0.5;  // one gap of 0.51 s
  const DataQualityReport r = sanitize(d);
  EXPECT_EQ(r.rows_in, 100u);
  EXPECT_EQ(r.dropped_non_finite, 1u);
  EXPECT_EQ(r.dropped_duplicate_time, 1u);
  EXPECT_EQ(r.dropped_non_monotonic, 1u);
  EXPECT_EQ(r.rows_out, 97u);
  EXPECT_EQ(r.gaps, 1u);
  EXPECT_NEAR(r.largest_gap_s, 0.51, 1e-12);
  EXPECT_EQ(r.warnings.size(), 4u);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_GT(d.t_s[i], d.t_s[i - 1]);
}

TEST(IdentificationData, TooFewRowsIsAClearError) {
  IdentificationData d = ramp(3, 0.01);
  d.p_W[0].x() = d.p_W[1].x() = NAN;
  EXPECT_THROW(sanitize(d), std::invalid_argument);
}

TEST(IdentificationData, AirborneByAltitudeAndThrustWithMargin) {
  IdentificationData d = ramp(400, 0.01);  // 4 s
  for (std::size_t i = 0; i < d.size(); ++i) {
    const bool up = d.t_s[i] >= 1.0 && d.t_s[i] < 3.0;
    d.p_W[i].z() = up ? 1.0 : 0.0;
    d.rotor_input[i] = Vec4::Constant(up ? 0.6 : 0.05);
  }
  AirborneOptions o;
  o.margin_s = 0.1;
  const std::size_t n = detectAirborne(d, o);
  // 2 s airborne less 0.1 s margin at each end (both sides of each switch) -> ~1.8 s.
  EXPECT_NEAR(static_cast<double>(n), 180.0, 2.0);
  EXPECT_FALSE(d.airborne[105]);
  EXPECT_TRUE(d.airborne[200]);
  EXPECT_EQ(airborneSegments(d, 10).size(), 1u);
  // A land detector wins when enabled.
  d.has.airborne_flag = true;
  d.airborne.assign(d.size(), 1);
  EXPECT_EQ(detectAirborne(d, o), d.size());
}

}  // namespace
}  // namespace flemc
