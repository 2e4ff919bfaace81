#pragma once
// Validates a config struct held in memory (built in code, or changed after loading) with the
// same rules the reader applies: finiteness, every field's rules, every struct's check().
// Throws ConfigError naming the key path (without a file: the values did not come from one).

#include <string>

#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

template <class T>
void validateConfigStruct(const T& obj, const std::string& path = "");

namespace detail {

template <class T>
void validateConfigValue(const T& value, const std::string& path) {
  if constexpr (HasConfigCodec<T>) {
    validateConfigStruct(ConfigCodec<T>::toSchema(value), path);
  } else if constexpr (ConfigStruct<T>) {
    validateConfigStruct(value, path);
  } else if constexpr (kIsStdOptional<T>) {
    if (value) validateConfigValue(*value, path);
  } else if constexpr (kIsStdVector<T>) {
    for (std::size_t i = 0; i < value.size(); ++i)
      validateConfigValue(value[i], elementKeyPath(path, i));
  }
}

class ConfigFieldValidator {
 public:
  explicit ConfigFieldValidator(const std::string& path) : path_(path) {}
  template <class F, class... Rules>
  void field(std::string_view key, F& value, std::string_view, const Rules&... rules) {
    const std::string path = joinKeyPath(path_, key);
    checkRules(value, path, nullptr, rules...);
    validateConfigValue(value, path);
  }

 private:
  const std::string& path_;
};

}  // namespace detail

template <class T>
void validateConfigStruct(const T& obj, const std::string& path) {
  if constexpr (HasConfigCodec<T>) {
    validateConfigStruct(ConfigCodec<T>::toSchema(obj), path);
  } else {
    static_assert(ConfigStruct<T>);
    detail::ConfigFieldValidator fields(path);
    const_cast<T&>(obj).visit(fields);  // the validator only reads the fields
    if constexpr (HasConfigCheck<T>) {
      CheckContext context(path, nullptr);
      obj.check(context);
    }
  }
}

}  // namespace flemc
