#include "flemc/planners/trajectory_file.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace flemc {

namespace {

/// Keys of the root map and of one segment (everything trajectory_export.cpp writes).
const std::set<std::string> kRootKeys{"vehicle",     "convention",   "position_degree",
                                      "yaw_degree",  "yaw_mode",     "yaw_fit_max_error_rad",
                                      "total_time_s", "segments"};
const std::set<std::string> kSegmentKeys{"duration", "x", "y", "z", "yaw"};

/// "segments[i]." (a stream: see Reader::fail).
std::string segmentPath(std::size_t segment) {
  std::ostringstream out;
  out << "segments[" << segment << "].";
  return out.str();
}

class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    // A stream, not operator+ chains: those trip GCC 12's false -Wrestrict positive at -O2.
    std::ostringstream where;
    where << name_;
    if (node.IsDefined() && node.Mark().line >= 0) where << ":" << node.Mark().line + 1;
    where << ": " << what;
    throw TrajectoryFileError(where.str());
  }

  YAML::Node required(const YAML::Node& map, const std::string& key,
                      const std::string& path) const {
    const YAML::Node node = map[key];
    if (!node) fail(map, "missing key " + path + key);
    return node;
  }

  void rejectUnknown(const YAML::Node& map, const std::set<std::string>& known,
                     const std::string& path) const {
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (!known.count(key)) fail(entry.first, "unknown key " + path + key);
    }
  }

  double finite(const YAML::Node& node, const std::string& key) const {
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, key + ": expected a number");
    }
    if (!std::isfinite(value)) fail(node, key + ": must be finite");
    return value;
  }

  int degree(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = required(map, key, "");
    int value = 0;
    try {
      value = node.as<int>();
    } catch (const YAML::Exception&) {
      fail(node, key + ": expected an integer");
    }
    if (value < 0 || value > kMaxPolynomialDegree) {
      fail(node, key + ": " + std::to_string(value) + " outside [0, " +
                     std::to_string(kMaxPolynomialDegree) + "]");
    }
    return value;
  }

  /// degree + 1 coefficients of one axis.
  std::vector<double> coefficients(const YAML::Node& segment, const std::string& key,
                                   const std::string& path, int degree) const {
    const YAML::Node node = required(segment, key, path);
    if (!node.IsSequence()) fail(node, path + key + ": expected a list of coefficients");
    if (static_cast<int>(node.size()) != degree + 1) {
      fail(node, path + key + ": expected " + std::to_string(degree + 1) +
                     " coefficients (degree " + std::to_string(degree) + "), got " +
                     std::to_string(node.size()));
    }
    std::vector<double> c;
    for (std::size_t m = 0; m < node.size(); ++m) {
      c.push_back(finite(node[m], path + key + "[" + std::to_string(m) + "]"));
    }
    return c;
  }

  PlannedTrajectory read(const YAML::Node& root) const {
    if (!root.IsMap()) fail(root, "expected a map (a trajectory.yaml from `flemc plan`)");
    rejectUnknown(root, kRootKeys, "");
    const int position_degree = degree(root, "position_degree");
    const int yaw_degree = degree(root, "yaw_degree");
    const YAML::Node mode_node = required(root, "yaw_mode", "");
    const std::string mode = mode_node.as<std::string>();
    if (mode != "constant" && mode != "waypoints" && mode != "follow_velocity") {
      fail(mode_node, "yaw_mode: expected constant, waypoints or follow_velocity, got " + mode);
    }
    const YAML::Node segments = required(root, "segments", "");
    if (!segments.IsSequence() || segments.size() == 0) {
      fail(segments, "segments: expected a non-empty list");
    }
    std::vector<double> durations;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      const std::string path = segmentPath(s);
      if (!segments[s].IsMap()) fail(segments[s], path + ": expected a map");
      rejectUnknown(segments[s], kSegmentKeys, path);
      const YAML::Node d = required(segments[s], "duration", path);
      const double duration = finite(d, path + "duration");
      if (!(duration > 0.0)) fail(d, path + "duration: must be positive");
      durations.push_back(duration);
    }
    PiecewisePolynomial<3> position(position_degree, durations);
    PiecewisePolynomial<1> yaw(yaw_degree, durations);
    for (std::size_t s = 0; s < segments.size(); ++s) {
      const std::string path = segmentPath(s);
      const int seg = static_cast<int>(s);
      const char* axes[3] = {"x", "y", "z"};
      for (int row = 0; row < 3; ++row) {
        const std::vector<double> c = coefficients(segments[s], axes[row], path, position_degree);
        for (int m = 0; m <= position_degree; ++m) position.coefficients(seg)(row, m) = c[m];
      }
      const std::vector<double> c = coefficients(segments[s], "yaw", path, yaw_degree);
      for (int m = 0; m <= yaw_degree; ++m) yaw.coefficients(seg)(0, m) = c[m];
    }
    if (const YAML::Node total = root["total_time_s"]) {
      const double t = finite(total, "total_time_s");
      if (std::abs(t - position.totalDuration()) >
          kTrajectoryTotalTimeTolerance * position.totalDuration()) {
        std::ostringstream what;
        what.precision(17);
        what << "total_time_s: " << t << " differs from the sum of the segment durations "
             << position.totalDuration();
        fail(total, what.str());
      }
    }
    // follow_velocity: the file's yaw is a fit of psi itself, flown as psi (header comment).
    const YawMode yaw_mode = mode == "constant" ? YawMode::kConstant : YawMode::kWaypoints;
    return PlannedTrajectory(std::move(position), yaw_mode, std::move(yaw));
  }

 private:
  std::string name_;
};

}  // namespace

PlannedTrajectory parseTrajectoryYaml(std::string_view text, const std::string& name) {
  const Reader reader(name);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw TrajectoryFileError(name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  try {
    return reader.read(root);
  } catch (const YAML::Exception& e) {
    throw TrajectoryFileError(name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

PlannedTrajectory readTrajectoryYaml(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TrajectoryFileError(file.string() + ": cannot open the trajectory file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw TrajectoryFileError(file.string() + ": cannot read the trajectory file");
  return parseTrajectoryYaml(text.str(), file.string());
}

}  // namespace flemc
