// Seeded mutation fuzzing of the logs `flemc identify` reads, through the whole loading path
// (reader -> identification arrays -> sanitize -> airborne selection): bit flips, truncation,
// bursts of random bytes and shifted framing, on the PX4 ULog data/logs/cubeorange-mc-hop.ulg
// and on a canonical flight-log CSV. Every outcome must be a clean error (CsvError, ULogError
// or std::invalid_argument naming the file) or data the fits can use (finite, increasing time,
// unit quaternions, consistent sizes); under the sanitizers in CI this also catches
// out-of-bounds reads and UB. Iteration counts keep it to about a second in Release and a few
// seconds under ASan/UBSan.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flemc/identify/identification.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "flemc/logs/ulog_reader.hpp"
#include "identify/synthetic_6dof.hpp"
#include "identify/synthetic_flight_log.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;

using Bytes = std::vector<char>;

Bytes readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const fs::path& file, const Bytes& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

enum class Mutation { kBitFlips, kTruncate, kRandomBurst, kShiftFraming, kCount };

/// Applies one mutation of the given kind; every random choice comes from rng.
void mutate(Bytes& bytes, Mutation kind, std::mt19937& rng) {
  if (bytes.empty()) return;
  auto at = [&] { return static_cast<std::size_t>(rng() % bytes.size()); };
  switch (kind) {
    case Mutation::kBitFlips: {
      constexpr unsigned kMaxFlips = 8;
      for (unsigned f = 0, n = 1 + rng() % kMaxFlips; f < n; ++f)
        bytes[at()] = static_cast<char>(bytes[at()] ^ static_cast<char>(1u << (rng() % 8)));
      break;
    }
    case Mutation::kTruncate:
      bytes.resize(at());
      break;
    case Mutation::kRandomBurst: {
      constexpr unsigned kMaxBurst = 64;
      const std::size_t begin = at();
      const std::size_t end = std::min(bytes.size(), begin + 1 + rng() % kMaxBurst);
      for (std::size_t i = begin; i < end; ++i) bytes[i] = static_cast<char>(rng());
      break;
    }
    default: {  // insert or delete one byte: every later message or field moves
      const auto pos = bytes.begin() + static_cast<std::ptrdiff_t>(at());
      if (rng() % 2 == 0) {
        bytes.insert(pos, static_cast<char>(rng()));
      } else {
        bytes.erase(pos);
      }
      break;
    }
  }
}

bool finite(const Vec3& v) { return v.allFinite(); }

/// What the fits rely on after loading.
void expectUsable(const LoadedLog& log) {
  const IdentificationData& d = log.data;
  const std::size_t n = d.size();
  ASSERT_GE(n, 2u);
  ASSERT_EQ(log.quality.rows_out, n);
  for (std::size_t size : {d.p_W.size(), d.v_W.size(), d.q_WB.size(), d.w_B.size(), d.f_B.size(),
                           d.f_W.size(), d.dw_B.size(), d.rotor_input.size(),
                           d.rotor_command.size(), d.battery_V.size(), d.airborne.size()}) {
    ASSERT_EQ(size, n);
  }
  EXPECT_GT(d.airborneCount(), 0u);
  constexpr double kUnitQuaternionTolerance = 1e-9;  // sanitize() re-normalises
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(std::isfinite(d.t_s[i])) << i;
    if (i > 0) {
      ASSERT_GT(d.t_s[i], d.t_s[i - 1]) << i;
    }
    ASSERT_TRUE(finite(d.p_W[i]) && finite(d.v_W[i]) && finite(d.w_B[i]) && finite(d.f_B[i]) &&
                finite(d.f_W[i]) && finite(d.dw_B[i]))
        << i;
    ASSERT_TRUE(d.rotor_input[i].allFinite() && d.rotor_command[i].allFinite()) << i;
    ASSERT_TRUE(std::isfinite(d.battery_V[i])) << i;
    if (d.has.attitude) {
      ASSERT_NEAR(d.q_WB[i].norm(), 1.0, kUnitQuaternionTolerance) << i;
    }
  }
}

struct FuzzOutcome {
  int loaded = 0;
  int refused = 0;
};

/// Loads `iterations` mutations of `original` as `file` with `config`; each either loads usable
/// data or throws one of the documented errors naming the file.
FuzzOutcome fuzzLoad(const Bytes& original, const fs::path& file, const IdentifyConfig& config,
                     int iterations, unsigned seed) {
  constexpr int kMaxMutations = 3;
  std::mt19937 rng(seed);
  FuzzOutcome out;
  for (int it = 0; it < iterations; ++it) {
    Bytes bytes = original;
    // Cycle through the kinds so each is exercised, then stack a few random ones.
    mutate(bytes, static_cast<Mutation>(it % static_cast<int>(Mutation::kCount)), rng);
    for (int m = 0, extra = static_cast<int>(rng() % kMaxMutations); m < extra; ++m) {
      const auto kind = static_cast<Mutation>(rng() % static_cast<unsigned>(Mutation::kCount));
      if (kind != Mutation::kTruncate) mutate(bytes, kind, rng);  // one truncation is enough
    }
    writeBytes(file, bytes);
    SCOPED_TRACE("iteration " + std::to_string(it));
    std::string error;
    try {
      const LoadedLog log = loadIdentificationLog(config, file);
      expectUsable(log);
      ++out.loaded;
      continue;
    } catch (const CsvError& e) {
      error = e.what();
    } catch (const ULogError& e) {
      error = e.what();
    } catch (const std::invalid_argument& e) {
      error = e.what();
    }
    ++out.refused;
    EXPECT_NE(error.find(file.filename().string()), std::string::npos) << error;
  }
  return out;
}

class IdentificationLogFuzz : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flemc_log_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_F(IdentificationLogFuzz, CubeOrangeULog) {
  const Bytes original =
      readBytes(std::string(FLEMC_SOURCE_DIR) + "/data/logs/cubeorange-mc-hop.ulg");
  ASSERT_GT(original.size(), 100000u);
  IdentifyConfig config;  // defaults: land detector, format from the .ulg extension
  // The unmutated log loads: the fuzzer starts from a valid input.
  writeBytes(dir_ / "fuzz.ulg", original);
  expectUsable(loadIdentificationLog(config, dir_ / "fuzz.ulg"));
  constexpr int kIterations = 40;  // each parses the whole 0.9 MB file
  const FuzzOutcome o = fuzzLoad(original, dir_ / "fuzz.ulg", config, kIterations, 20261217u);
  EXPECT_EQ(o.loaded + o.refused, kIterations);
  EXPECT_GT(o.loaded, 0);   // damage inside the data mostly leaves a usable log
  EXPECT_GT(o.refused, 0);  // and damage to the header or an early truncation is refused
}

TEST_F(IdentificationLogFuzz, CanonicalCsv) {
  test::Synthetic6Dof flight;
  flight.duration_s = 1.0;  // 200 rows: small, so many mutations stay fast
  writeFlightLogCsv(dir_ / "clean.csv", test::toFlightLog(test::generate6Dof(flight)));
  const Bytes original = readBytes(dir_ / "clean.csv");
  IdentifyConfig config;
  config.airborne.min_altitude_m = -1.0;  // the synthetic flight starts in the air
  expectUsable(loadIdentificationLog(config, dir_ / "clean.csv"));
  constexpr int kIterations = 200;
  const FuzzOutcome o = fuzzLoad(original, dir_ / "fuzz.csv", config, kIterations, 4711u);
  EXPECT_EQ(o.loaded + o.refused, kIterations);
  EXPECT_GT(o.loaded, 0);
  EXPECT_GT(o.refused, 0);
}

}  // namespace
}  // namespace flemc
