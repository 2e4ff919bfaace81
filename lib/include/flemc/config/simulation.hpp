#pragma once
// The `simulation:` configuration section (what `flemc simulate` runs):
//   simulation:
//     controllers: [fl_emc, se3, indi]      # one run per controller and scenario
//     trajectory: out/plan/trajectory.yaml  # the reference: trajectory.yaml from `flemc plan`
//     hover: {position: [0, 0, 1], yaw: 0, duration: 10}  # or hold a point
//     figure_eight: {amplitude: [2, 1, 0], period: 5}     # or an analytic figure-eight
//                                           # (neither: the config's plan: section)
//     write_logs: true                      # DIR/<scenario>/<controller>/log.csv
//     ulog: {write: false, rates: {vehicle_attitude: 20, ...}}  # and log.ulg (PX4 ULog)
//     scenarios:
//       - name: nominal                     # keys of Scenario (scenario.hpp)
//         duration: 10
//         ...

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flemc/logs/ulog_writer.hpp"
#include "flemc/model/types.hpp"
#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc {

/// The controllers `flemc simulate` can run.
enum class ControllerKind { kFlEmc, kSe3, kIndi };

template <>
struct EnumNames<ControllerKind> {
  static constexpr std::array<std::pair<ControllerKind, std::string_view>, 3> kNames{
      {{ControllerKind::kFlEmc, "fl_emc"},
       {ControllerKind::kSe3, "se3"},
       {ControllerKind::kIndi, "indi"}}};
};

struct HoverReferenceSpec {
  Vec3 position_W_m = Vec3(0.0, 0.0, 1.0);
  double psi_rad = 0.0;
  double duration_s = 10.0;

  template <class V>
  void visit(V& v) {
    v.field("position", position_W_m, "point to hold in the world frame [m]");
    v.field("yaw", psi_rad, "heading to hold (the report's XYZ psi) [rad]");
    v.field("duration", duration_s, "reference duration [s]", Positive{});
  }
};

/// The analytic figure-eight of figure_eight_reference.hpp.
struct FigureEightSpec {
  Vec3 center_W_m = Vec3(0.0, 0.0, 1.0);
  Vec3 amplitude_m = Vec3(2.0, 1.0, 0.0);  ///< [a_x, a_y, unused]: x = a_x sin(w t), y = a_y sin(2 w t)
  double period_s = 5.0;
  double psi_rad = 0.0;
  double duration_s = 10.0;

  template <class V>
  void visit(V& v) {
    v.field("center", center_W_m, "centre of the figure-eight in the world frame [m]");
    v.field("amplitude", amplitude_m,
            "[a_x, a_y, 0]: x = a_x sin(w t), y = a_y sin(2 w t) about the centre [m]");
    v.field("period", period_s, "time of one figure-eight, 2 pi / w [s]", Positive{});
    v.field("yaw", psi_rad, "constant heading (the report's XYZ psi) [rad]");
    v.field("duration", duration_s, "reference duration [s]", Positive{});
  }
  void check(const CheckContext& c) const;
};

/// Logging rate of each PX4 topic in log.ulg [Hz], one key per topic of ulogWriterTopics().
struct ULogRatesSpec {
  /// rates_hz[k] belongs to ulogWriterTopics()[k]; defaults PX4-like (ulogDefaultRatesHz()).
  std::vector<double> rates_hz = [] {
    std::vector<double> r;
    for (const std::string& topic : ulogWriterTopics()) r.push_back(ulogDefaultRatesHz().at(topic));
    return r;
  }();

  template <class V>
  void visit(V& v) {
    const std::vector<std::string>& topics = ulogWriterTopics();
    for (std::size_t k = 0; k < topics.size(); ++k)
      v.field(topics[k], rates_hz[k], "rate at which this topic is logged [Hz]", Positive{});
  }
  /// The rates by topic name, as ULogWriteOptions takes them.
  std::map<std::string, double> byTopic() const;
};

/// The PX4 ULog copy of each run's log (log.ulg beside log.csv), read by `flemc log` and
/// `flemc identify` like a PX4 flight log.
struct SimulationULogSpec {
  bool write = false;
  ULogRatesSpec rates;

  template <class V>
  void visit(V& v) {
    v.field("write", write,
            "also write <out>/<scenario>/<controller>/log.ulg (PX4 ULog; needs write_logs)");
    v.field("rates", rates,
            "logging rate per PX4 topic [Hz], each at most the scenario's controller_rate");
  }
};

struct SimulationConfig {
  std::vector<ControllerKind> controllers{ControllerKind::kFlEmc, ControllerKind::kSe3};
  /// The reference: the trajectory.yaml written by `flemc plan` (relative to the
  /// config's folder), or a hover point; neither: the config's plan: section.
  std::optional<std::string> trajectory;
  std::optional<HoverReferenceSpec> hover;
  std::optional<FigureEightSpec> figure_eight;
  bool write_logs = true;
  SimulationULogSpec ulog;
  /// Control steps of one run (rows of its log.csv); more is refused with the estimate.
  int max_log_rows = 1000000;
  std::vector<Scenario> scenarios{Scenario{}};

  template <class V>
  void visit(V& v) {
    v.field("controllers", controllers, "controllers to run side by side: fl_emc, se3, indi",
            NonEmpty{});
    v.field("trajectory", trajectory,
            "reference: trajectory.yaml from `flemc plan`, relative to this "
            "config; neither trajectory nor hover: the config's plan: section",
            NonEmpty{});
    v.field("hover", hover, "reference: hold a point instead of following a trajectory");
    v.field("figure_eight", figure_eight, "reference: an analytic figure-eight");
    v.field("write_logs", write_logs, "write <out>/<scenario>/<controller>/log.csv");
    v.field("ulog", ulog, "PX4 ULog copy of each flight log");
    v.field("max_log_rows", max_log_rows,
            "most control steps of one run, the rows of its log.csv (1e6 rows: 33 min at "
            "500 Hz, about 0.6 GB of CSV); a longer run is refused before it starts",
            AtLeast{1.0});
    v.field("scenarios", scenarios, "named scenarios, each run with every controller",
            NonEmpty{});
  }
  /// At most one reference; no controller twice; scenario names unique folder names; ULog
  /// rates at most every scenario's log (controller) rate.
  void check(const CheckContext& c) const;
};

}  // namespace flemc
