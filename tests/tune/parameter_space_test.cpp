#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "flemc/tune/parameter_space.hpp"

namespace flemc {
namespace {

// Mapping unit -> log value -> unit goes through log/pow; a few ulps of error are expected.
constexpr double kRoundTripTol = 1e-14;

ParameterSpace mixedSpace() {
  return ParameterSpace({{"f_control_hz", 0.5, 50.0, ParameterScale::kLog},
                         {"ratio", -1.0, 3.0, ParameterScale::kLinear}});
}

TEST(TuneParameterSpace, LogScaleMapsMidpointToGeometricMean) {
  const auto space = mixedSpace();
  const auto v = space.fromUnit({0.5, 0.5});
  EXPECT_NEAR(v[0], std::sqrt(0.5 * 50.0), 1e-12);
  EXPECT_NEAR(v[1], 1.0, 1e-15);
}

TEST(TuneParameterSpace, EndPointsMapExactlyToBounds) {
  const auto space = mixedSpace();
  EXPECT_EQ(space.fromUnit({0.0, 0.0}), (ParameterValues{0.5, -1.0}));
  EXPECT_EQ(space.fromUnit({1.0, 1.0}), (ParameterValues{50.0, 3.0}));
  // Outside the box is clamped (optimisers may step a rounding error out).
  EXPECT_EQ(space.fromUnit({-1e-12, 1.0 + 1e-12}), (ParameterValues{0.5, 3.0}));
}

TEST(TuneParameterSpace, UnitRoundTrip) {
  const auto space = mixedSpace();
  for (double u = 0.0; u <= 1.0; u += 0.125) {
    const auto unit = space.toUnit(space.fromUnit({u, 1.0 - u}));
    EXPECT_NEAR(unit[0], u, kRoundTripTol);
    EXPECT_NEAR(unit[1], 1.0 - u, kRoundTripTol);
  }
}

TEST(TuneParameterSpace, RejectsReversedBounds) {
  try {
    ParameterSpace({{"kx", 5.0, 1.0, ParameterScale::kLinear}});
    FAIL() << "reversed bounds accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'kx'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("below"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParameterSpace({{"kx", 1.0, 1.0, ParameterScale::kLinear}}), std::invalid_argument);
}

TEST(TuneParameterSpace, RejectsNonPositiveLogBounds) {
  for (const double lower : {0.0, -1.0}) {
    try {
      ParameterSpace({{"kv", lower, 2.0, ParameterScale::kLog}});
      FAIL() << "non-positive log bound accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("log-scale"), std::string::npos) << e.what();
    }
  }
  // The same bounds are fine on a linear scale.
  EXPECT_NO_THROW(ParameterSpace({{"kv", -1.0, 2.0, ParameterScale::kLinear}}));
}

TEST(TuneParameterSpace, RejectsNonFiniteEmptyAndDuplicate) {
  EXPECT_THROW(ParameterSpace({{"a", 1.0, INFINITY, ParameterScale::kLog}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace({{"", 1.0, 2.0, ParameterScale::kLog}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace(
                   {{"a", 1.0, 2.0, ParameterScale::kLog}, {"a", 1.0, 3.0, ParameterScale::kLog}}),
               std::invalid_argument);
}

TEST(TuneParameterSpace, UnknownNameListsKnownOnes) {
  const auto space = mixedSpace();
  EXPECT_EQ(space.index("ratio"), 1u);
  try {
    space.index("f_predictor_hz");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'f_predictor_hz'"), std::string::npos) << m;
    EXPECT_NE(m.find("f_control_hz, ratio"), std::string::npos) << m;
  }
}

TEST(TuneParameterSpace, ValuesOutsideBoundsAreNamed) {
  const auto space = mixedSpace();
  try {
    space.toUnit({100.0, 0.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'f_control_hz'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(space.toUnit({1.0}), std::invalid_argument);
}

TEST(TuneParameterSpace, ScaleWords) {
  EXPECT_EQ(parseParameterScale("log"), ParameterScale::kLog);
  EXPECT_EQ(parseParameterScale("linear"), ParameterScale::kLinear);
  EXPECT_THROW(parseParameterScale("Log10"), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
