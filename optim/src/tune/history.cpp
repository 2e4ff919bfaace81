#include "flemc/tune/history.hpp"

#include <stdexcept>

#include "flemc/schema/rules.hpp"
#include "flemc/tune/text_io.hpp"

namespace flemc {

std::string_view toString(TuneStage stage) {
  switch (stage) {
    case TuneStage::kInitial:
      return "initial";
    case TuneStage::kGlobal:
      return "global";
    case TuneStage::kLocal:
      return "local";
    case TuneStage::kStrictGlobal:
      return "strict_global";
    case TuneStage::kStrictLocal:
      return "strict_local";
  }
  return "?";
}

bool isGlobalStage(TuneStage stage) {
  return stage == TuneStage::kGlobal || stage == TuneStage::kStrictGlobal;
}

TuneStage parseTuneStage(std::string_view word) {
  for (const auto s : {TuneStage::kInitial, TuneStage::kGlobal, TuneStage::kLocal,
                       TuneStage::kStrictGlobal, TuneStage::kStrictLocal}) {
    if (toString(s) == word) return s;
  }
  throw std::invalid_argument("unknown stage '" + std::string(word) + "'");
}

std::string historyCsvHeader(const ParameterSpace& space,
                             const std::vector<std::string>& scenario_names) {
  std::string h = "evaluation,stage";
  for (const auto& s : space.specs()) {
    h += ',';
    h += s.name;
  }
  for (const auto& n : scenario_names) {
    h += ",cost_";
    h += n;
  }
  h += ",cost,rejected,best_cost";
  return h;
}

std::string historyCsvRow(const EvaluationRecord& r) {
  std::string line = std::to_string(r.evaluation);
  line += ",";
  line += toString(r.stage);
  const auto field = [&line](double value) {
    line += ',';
    line += formatConfigNumber(value);
  };
  for (const double p : r.parameters) field(p);
  for (const double c : r.cost.scenario_costs) field(c);
  field(r.cost.cost);
  line += r.cost.rejected ? ",1" : ",0";
  field(r.best_cost);
  line += '\n';
  return line;
}

std::string formatHistoryCsv(const ParameterSpace& space,
                             const std::vector<std::string>& scenario_names,
                             const std::vector<EvaluationRecord>& records) {
  std::string out = historyCsvHeader(space, scenario_names) + "\n";
  for (const auto& r : records) out += historyCsvRow(r);
  return out;
}

namespace {

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

std::vector<EvaluationRecord> parseHistoryCsv(std::string_view text, const ParameterSpace& space,
                                              const std::vector<std::string>& scenario_names,
                                              std::string_view source) {
  const std::string header = historyCsvHeader(space, scenario_names);
  const std::size_t n_params = space.size();
  const std::size_t n_scenarios = scenario_names.size();
  const std::size_t n_fields = 2 + n_params + n_scenarios + 3;
  std::vector<EvaluationRecord> records;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    auto end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = std::string(source) + ":" + std::to_string(line_number);
    if (line_number == 1) {
      if (line != header) {
        throw std::invalid_argument(where +
                                    ": the history's columns do not match this config "
                                    "(expected '" +
                                    header + "', found '" + std::string(line) + "')");
      }
      continue;
    }
    if (line.empty()) continue;
    const auto fields = splitFields(line);
    if (fields.size() != n_fields) {
      throw std::invalid_argument(where + ": expected " + std::to_string(n_fields) +
                                  " fields, found " + std::to_string(fields.size()));
    }
    EvaluationRecord r;
    const double index = parseExact(fields[0], where + " evaluation");
    if (index != static_cast<double>(records.size())) {
      throw std::invalid_argument(where + ": evaluation " + std::string(fields[0]) +
                                  " out of sequence (expected " + std::to_string(records.size()) +
                                  ")");
    }
    r.evaluation = records.size();
    try {
      r.stage = parseTuneStage(fields[1]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    std::size_t f = 2;
    for (std::size_t i = 0; i < n_params; ++i, ++f) {
      r.parameters.push_back(parseExact(fields[f], where + " " + space.spec(i).name));
    }
    for (std::size_t i = 0; i < n_scenarios; ++i, ++f) {
      r.cost.scenario_costs.push_back(parseExact(fields[f], where + " cost_" + scenario_names[i]));
    }
    r.cost.cost = parseExact(fields[f++], where + " cost");
    if (fields[f] != "0" && fields[f] != "1") {
      throw std::invalid_argument(where + ": rejected must be 0 or 1");
    }
    r.cost.rejected = fields[f++] == "1";
    r.best_cost = parseExact(fields[f], where + " best_cost");
    records.push_back(std::move(r));
  }
  if (line_number == 0) throw std::invalid_argument(std::string(source) + ": empty history");
  return records;
}

}  // namespace flemc
