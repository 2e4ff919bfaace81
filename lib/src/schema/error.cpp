#include "flemc/schema/error.hpp"

#include <utility>

namespace flemc {

std::string SourceLocation::str() const {
  if (!known()) return {};
  std::string out = file.empty() ? std::string("<unknown>") : file;
  if (line > 0) {
    out.append(":").append(std::to_string(line));
    if (column > 0) out.append(":").append(std::to_string(column));
  }
  return out;
}

namespace {
std::string formatMessage(const SourceLocation& where, const std::string& key_path,
                          const std::string& reason) {
  std::string out;
  if (where.known()) out += where.str() + ": ";
  if (!key_path.empty()) out += key_path + ": ";
  return out + reason;
}
}  // namespace

ConfigError::ConfigError(SourceLocation where, std::string key_path, std::string reason)
    : std::runtime_error(formatMessage(where, key_path, reason)),
      where_(std::move(where)),
      key_path_(std::move(key_path)),
      reason_(std::move(reason)) {}

}  // namespace flemc
