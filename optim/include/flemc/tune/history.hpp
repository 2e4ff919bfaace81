#pragma once
// The record of every evaluation a tuning run made, and its CSV form (history.csv):
//   evaluation,stage,<parameter...>,cost_<scenario...>,cost,rejected,best_cost
// Numbers are written in their shortest exact form, so reading a history back gives the very
// same doubles — which is what lets `--resume` replay a run bit for bit.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/tune/cost_evaluator.hpp"
#include "flemc/tune/parameter_space.hpp"

namespace flemc {

/// Which part of the run made an evaluation. The strict stages are the global and local search
/// of the strict phase (TunerOptions::strict_share), scored by the largest ratio itself.
enum class TuneStage { kInitial, kGlobal, kLocal, kStrictGlobal, kStrictLocal };
std::string_view toString(TuneStage stage);
/// True for the global stages (strict or not).
bool isGlobalStage(TuneStage stage);
/// "initial", "global", "local", "strict_global" or "strict_local"; throws
/// std::invalid_argument otherwise.
TuneStage parseTuneStage(std::string_view word);

struct EvaluationRecord {
  std::size_t evaluation = 0;  ///< 0-based, in the order the optimiser asked
  TuneStage stage = TuneStage::kInitial;
  ParameterValues parameters;  ///< physical values
  CandidateCost cost;  ///< cost.cost: the aggregate of the stage that asked for it
  /// Lowest aggregate cost up to and including this evaluation; after a strict phase, every
  /// earlier evaluation counts at the score of the phase after it.
  double best_cost = 0.0;
};

/// The CSV header for a space and scenario list.
std::string historyCsvHeader(const ParameterSpace& space,
                             const std::vector<std::string>& scenario_names);
/// One CSV line (with the trailing newline).
std::string historyCsvRow(const EvaluationRecord& record);
/// Header plus every row.
std::string formatHistoryCsv(const ParameterSpace& space,
                             const std::vector<std::string>& scenario_names,
                             const std::vector<EvaluationRecord>& records);
/// Parses a history written for the same space and scenarios. Throws std::invalid_argument
/// naming `source` and the line when the header differs (the config changed), a field is not a
/// number, or evaluation numbers are not 0, 1, 2, ...
std::vector<EvaluationRecord> parseHistoryCsv(std::string_view text, const ParameterSpace& space,
                                              const std::vector<std::string>& scenario_names,
                                              std::string_view source);

}  // namespace flemc
