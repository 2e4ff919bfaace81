#pragma once
// Validation rules attached to configuration fields, and the machinery that checks them.
//
//   v.field("mass", mass_kg, "vehicle mass [kg]", Positive{}, Required{});
//
// Scalar rules (Positive, NonNegative, AtLeast, Above, Below, InRange) apply to a number, and
// element-wise to every number inside a Vec3, Mat3, std::vector or std::optional. Whole-value
// rules (SymmetricPositiveDefinite, DissipativeMatrix, ExactSize, MinSize, NonEmpty) look at the
// value as a whole. Every number is also checked to be finite, whatever its rules. Required is
// not a value rule: it makes the reader reject a mapping that lacks the key.
// Cross-field rules live in a struct's `check(CheckContext&) const` (see CheckContext).

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "flemc/model/types.hpp"
#include "flemc/schema/error.hpp"

namespace flemc {

/// Shortest text that reads back to exactly the same double ("0.68", "1.4e-05", "2.0").
std::string formatConfigNumber(double value);

/// Source locations recorded while reading, by key path ("vehicle.inertia[1][1]").
using LocationMap = std::map<std::string, SourceLocation>;

/// Location of `path` or of its nearest recorded ancestor; unknown when `where` is null.
SourceLocation locateKey(const LocationMap* where, const std::string& path);

/// "a" -> "a[i]".
std::string elementKeyPath(std::string_view path, std::size_t i);
/// "a" -> "a[i][j]".
std::string elementKeyPath(std::string_view path, std::size_t i, std::size_t j);

/// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c"; "a" + "[2]" -> "a[2]"; "a" + "" -> "a".
std::string joinKeyPath(std::string_view parent, std::string_view key);

// ---- the rules --------------------------------------------------------------------------------

/// The key must be present (unless the struct comes from a preset that supplies it).
struct Required {
  std::string describe() const { return "required"; }
};

struct Positive {
  bool holds(double x) const { return x > 0.0; }
  std::string describe() const { return "> 0"; }
};

struct NonNegative {
  bool holds(double x) const { return x >= 0.0; }
  std::string describe() const { return ">= 0"; }
};

struct AtLeast {
  double min;
  bool holds(double x) const { return x >= min; }
  std::string describe() const { return ">= " + formatConfigNumber(min); }
};

struct Above {
  double min;
  bool holds(double x) const { return x > min; }
  std::string describe() const { return "> " + formatConfigNumber(min); }
};

struct Below {
  double max;
  bool holds(double x) const { return x < max; }
  std::string describe() const { return "< " + formatConfigNumber(max); }
};

/// Closed interval [min, max].
struct InRange {
  double min;
  double max;
  bool holds(double x) const { return x >= min && x <= max; }
  std::string describe() const {
    return "in [" + formatConfigNumber(min) + ", " + formatConfigNumber(max) + "]";
  }
};

/// What a whole-value rule reports: a sub-path below the field ("[1][0]", may be empty) and why.
struct RuleViolation {
  std::string sub_path;
  std::string message;
};

/// Mat3: symmetric (to a relative 1e-9) and positive definite, as an inertia matrix must be.
struct SymmetricPositiveDefinite {
  std::string describe() const { return "symmetric positive definite"; }
  std::optional<RuleViolation> violation(const Mat3& m) const;
};

/// Mat3 whose symmetric part is positive semidefinite: a linear drag -D v never adds energy.
struct DissipativeMatrix {
  std::string describe() const { return "symmetric part positive semidefinite"; }
  std::optional<RuleViolation> violation(const Mat3& m) const;
};

struct ExactSize {
  std::size_t size;
  std::string describe() const { return "exactly " + std::to_string(size) + " entries"; }
  template <class C>
  std::optional<RuleViolation> violation(const C& c) const {
    if (c.size() == size) return std::nullopt;
    return RuleViolation{"", "must have exactly " + std::to_string(size) + " entries, got " +
                                 std::to_string(c.size())};
  }
};

struct MinSize {
  std::size_t size;
  std::string describe() const { return "at least " + std::to_string(size) + " entries"; }
  template <class C>
  std::optional<RuleViolation> violation(const C& c) const {
    if (c.size() >= size) return std::nullopt;
    return RuleViolation{"", "must have at least " + std::to_string(size) + " entries, got " +
                                 std::to_string(c.size())};
  }
};

/// Strings and lists: not empty.
struct NonEmpty {
  std::string describe() const { return "not empty"; }
  template <class C>
  std::optional<RuleViolation> violation(const C& c) const {
    if (!c.empty()) return std::nullopt;
    return RuleViolation{"", "must not be empty"};
  }
};

template <class R>
concept ScalarRule = requires(const R r, double x) {
  { r.holds(x) } -> std::same_as<bool>;
};

template <class R, class T>
concept WholeValueRule = requires(const R r, const T& v) {
  { r.violation(v) } -> std::same_as<std::optional<RuleViolation>>;
};

template <class R>
concept DescribedRule = requires(const R r) {
  { r.describe() } -> std::convertible_to<std::string>;
};

// ---- cross-field checks -------------------------------------------------------------------------

/// Handed to a config struct's `template <class C> void check(C& c) const` after all its fields
/// are read (or when an in-memory struct is validated). `key` is relative to the struct
/// ("rotor_speed_max", "rotors[2]", or "" for the struct itself); the error carries the file and
/// line where that key was written when the struct came from YAML.
class CheckContext {
 public:
  CheckContext(std::string path, const LocationMap* where) : path_(std::move(path)), where_(where) {}

  /// Throws ConfigError naming the key when `ok` is false.
  void require(bool ok, std::string_view key, const std::string& message) const {
    if (!ok) fail(key, message);
  }
  /// For a rule between several keys: names the first key written in the same file as the
  /// struct itself (on a preset with overrides: the override that broke the rule), else keys[0].
  void require(bool ok, std::initializer_list<std::string_view> keys,
               const std::string& message) const {
    if (!ok) fail(blame(keys), message);
  }
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

  const std::string& path() const { return path_; }
  const LocationMap* locations() const { return where_; }

 private:
  std::string_view blame(std::initializer_list<std::string_view> keys) const;

  std::string path_;
  const LocationMap* where_;
};

// ---- applying rules to a value ------------------------------------------------------------------

namespace detail {
template <class T> struct IsStdVector : std::false_type {};
template <class T, class A> struct IsStdVector<std::vector<T, A>> : std::true_type {};
template <class T> struct IsStdOptional : std::false_type {};
template <class T> struct IsStdOptional<std::optional<T>> : std::true_type {};
template <class> inline constexpr bool kAlwaysFalse = false;
}  // namespace detail

template <class T> inline constexpr bool kIsStdVector = detail::IsStdVector<T>::value;
template <class T> inline constexpr bool kIsStdOptional = detail::IsStdOptional<T>::value;

/// Calls fn(path, x) for every number inside value (numbers, Vec3, Mat3, vectors, optionals).
template <class T, class Fn>
void forEachNumber(const T& value, const std::string& path, Fn&& fn) {
  if constexpr (std::is_same_v<T, bool> || std::is_enum_v<T>) {
    // not numbers
  } else if constexpr (std::is_arithmetic_v<T>) {
    fn(path, static_cast<double>(value));
  } else if constexpr (std::is_same_v<T, Vec3>) {
    for (int i = 0; i < 3; ++i) fn(elementKeyPath(path, i), value[i]);
  } else if constexpr (std::is_same_v<T, Mat3>) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        fn(elementKeyPath(path, i, j), value(i, j));
  } else if constexpr (kIsStdVector<T>) {
    for (std::size_t i = 0; i < value.size(); ++i)
      forEachNumber(value[i], elementKeyPath(path, i), fn);
  } else if constexpr (kIsStdOptional<T>) {
    if (value) forEachNumber(*value, path, fn);
  }
}

/// Throws ConfigError for the first non-finite number in value or the first broken rule.
template <class T, class... Rules>
void checkRules(const T& value, const std::string& path, const LocationMap* where,
                const Rules&... rules) {
  forEachNumber(value, path, [&](const std::string& p, double x) {
    if (!std::isfinite(x))
      throw ConfigError(locateKey(where, p), p, "must be finite, got " + formatConfigNumber(x));
  });
  auto apply = [&](const auto& rule) {
    using R = std::decay_t<decltype(rule)>;
    if constexpr (std::is_same_v<R, Required>) {
      // handled by the reader
    } else if constexpr (kIsStdOptional<T>) {
      if (value) checkRules(*value, path, where, rule);
    } else if constexpr (ScalarRule<R>) {
      forEachNumber(value, path, [&](const std::string& p, double x) {
        if (!rule.holds(x))
          throw ConfigError(locateKey(where, p), p,
                            "must be " + rule.describe() + ", got " + formatConfigNumber(x));
      });
    } else if constexpr (WholeValueRule<R, T>) {
      if (auto v = rule.violation(value)) {
        const std::string p = path + v->sub_path;
        throw ConfigError(locateKey(where, p), p, v->message);
      }
    } else {
      static_assert(detail::kAlwaysFalse<R>, "this rule does not apply to this field type");
    }
  };
  (apply(rules), ...);
  (void)apply;  // unused when a field has no rules
}

}  // namespace flemc
