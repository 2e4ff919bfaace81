#pragma once
// What a type must provide to appear in a flemc configuration. The YAML reader, the YAML writer
// and the validator (schema/reader.hpp, schema/writer.hpp, schema/validator.hpp) dispatch on it.
//
// Supported field types: double, integers, bool, std::string, Vec3 ([x, y, z]), Mat3 ([a, b, c]
// = diagonal, or a 3x3 list of lists), named enums (EnumNames), std::vector<T>, std::optional<T>
// (absent or null = unset), config structs, and types stored through a schema (ConfigCodec).
//
// A config struct lists its fields once, with defaults in the member initialisers:
//
//   struct PlanLimits {
//     double max_velocity_m_s = 5.0;
//     double max_tilt_rad = 0.6;
//     template <class V> void visit(V& v) {
//       v.field("max_velocity", max_velocity_m_s, "speed limit [m/s]", Positive{});
//       v.field("max_tilt", max_tilt_rad, "tilt limit [rad]", InRange{0.0, 1.5});
//     }
//     // optional: rules across fields, run after reading and by validateConfig()
//     template <class C> void check(C& c) const { c.require(..., "max_tilt", "why"); }
//   };
//
// Optional members a struct may also declare:
//   static constexpr std::string_view kPresetFolder = "vehicles";
//       the section may be a string naming a preset file, or a mapping with `preset:` plus
//       overrides (preset files are looked up beside the config, then in <data dir>/<folder>/);
//   void afterOverride(const ConfigKeySet& given);
//       called after overrides were read on top of a preset, with the keys the user gave (to
//       drop alternatives the override replaces).

#include <array>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "flemc/schema/rules.hpp"

namespace flemc {

using ConfigKeySet = std::set<std::string, std::less<>>;

/// Specialise for an enum to make it a config field type, e.g.
///   template <> struct EnumNames<RotorLayout> {
///     static constexpr std::array<std::pair<RotorLayout, std::string_view>, 2> kNames{{
///         {RotorLayout::kX, "x"}, {RotorLayout::kPlus, "plus"}}};
///   };
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::kNames; };

template <NamedEnum E>
std::string_view enumName(E value) {
  for (const auto& [e, name] : EnumNames<E>::kNames)
    if (e == value) return name;
  return "?";
}

template <NamedEnum E>
std::optional<E> enumFromName(std::string_view name) {
  for (const auto& [e, n] : EnumNames<E>::kNames)
    if (n == name) return e;
  return std::nullopt;
}

/// "x | plus"
template <NamedEnum E>
std::string enumChoices() {
  std::string out;
  for (const auto& [e, name] : EnumNames<E>::kNames) {
    if (!out.empty()) out += " | ";
    out += name;
  }
  return out;
}

/// Specialise for a type that is read and written through a schema struct (e.g. Vehicle via
/// VehicleSpec): `using Schema = ...; static Schema toSchema(const T&); static T fromSchema(const
/// Schema&);` with `static constexpr bool kDefined = true`. fromSchema runs after the schema's
/// rules and check() passed.
template <class T>
struct ConfigCodec {
  static constexpr bool kDefined = false;
};

template <class T>
concept HasConfigCodec = ConfigCodec<T>::kDefined;

namespace detail {
struct ProbeVisitor {
  template <class F, class... Rules>
  void field(std::string_view, F&, std::string_view, const Rules&...) {}
};
}  // namespace detail

/// A struct with visit(). Eigen matrices have a visit() of their own: they are leaf values.
template <class T>
concept ConfigStruct = std::is_class_v<T> && !std::is_base_of_v<Eigen::EigenBase<T>, T> &&
                       requires(T& t, detail::ProbeVisitor& v) { t.visit(v); };

template <class T>
concept PresetConfigStruct = ConfigStruct<T> && requires {
  { T::kPresetFolder } -> std::convertible_to<std::string_view>;
};

template <class T>
concept HasConfigCheck = requires(const T& t, CheckContext& c) { t.check(c); };

template <class T>
concept HasAfterOverride = requires(T& t, const ConfigKeySet& keys) { t.afterOverride(keys); };

/// The key through which a preset is named inside a mapping.
inline constexpr std::string_view kPresetKey = "preset";

}  // namespace flemc
