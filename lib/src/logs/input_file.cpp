#include "flemc/logs/input_file.hpp"

#include <fstream>
#include <system_error>

namespace flemc {

std::optional<std::string> inputFileProblem(const std::filesystem::path& path, std::size_t max_bytes,
                                            std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return "no such file";
  if (fs::is_directory(status)) return "is a folder, not a " + std::string(what);
  if (!fs::is_regular_file(status))
    return "is not a regular file (a device or a pipe?), not a " + std::string(what);
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return "cannot read its size: " + ec.message();
  if (size > max_bytes)
    return std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) + " a " +
           std::string(what) + " may have here";
  return std::nullopt;
}

void checkInputFile(const std::filesystem::path& path, std::size_t max_bytes, std::string_view what) {
  if (auto problem = inputFileProblem(path, max_bytes, what))
    throw InputError(path.string() + ": " + *problem);
}

std::string readInputFile(const std::filesystem::path& path, std::size_t max_bytes,
                          std::string_view what) {
  checkInputFile(path, max_bytes, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  std::error_code ec;
  const auto size = static_cast<std::size_t>(std::filesystem::file_size(path, ec));
  // One byte more than the size: a file that grew since the check is noticed, not read forever.
  std::string bytes(size + 1, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.bad()) throw InputError(path.string() + ": read error");
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (bytes.size() > max_bytes)
    throw InputError(path.string() + ": grew past " + std::to_string(max_bytes) +
                     " bytes while it was read");
  return bytes;
}

}  // namespace flemc
