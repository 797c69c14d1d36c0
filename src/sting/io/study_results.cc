#include "sting/io/study_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>

#include "sting/io/results.h"
#include "sting/study/pareto.h"
#include "sting/study/sensitivity.h"

namespace sting {
namespace {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string CsvValue(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<unsigned long long>());
  // The shortest text that reads back to the same double.
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  if (v.is_string()) return CsvField(v.get<std::string>());
  return CsvField(v.dump());
}

std::string LevelText(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string FileStem(const std::string& text) {
  std::string out;
  for (char c : text) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  while (!out.empty() && out.front() == '_') out.erase(out.begin());
  return out;
}

}  // namespace

std::string StudyCsv(const Study& study, const std::vector<CaseRecord>& records) {
  // A factor with a unit whose every level is a quantity: numbers in that
  // unit, the unit in the header (pointer_unit, results.h CsvName).
  std::vector<bool> in_unit(study.factors.size(), false);
  for (std::size_t k = 0; k < study.factors.size(); ++k) {
    const StudyFactor& f = study.factors[k];
    in_unit[k] = !f.unit.empty() && std::all_of(records.begin(), records.end(), [&](const CaseRecord& r) {
      return FactorNumber(f, r.factors[k], study.units).has_value();
    });
  }
  std::string out = "case";
  for (std::size_t k = 0; k < study.factors.size(); ++k)
    out += "," + CsvField(in_unit[k] ? CsvName(study.factors[k].pointer, study.factors[k].unit)
                                     : study.factors[k].pointer);
  for (const auto& r : study.responses) out += "," + CsvField(r.name);
  out += ",feasible,status\n";
  for (const auto& rec : records) {
    out += fmt::format("{}", rec.index);
    for (std::size_t k = 0; k < rec.factors.size(); ++k)
      out += "," + (in_unit[k] ? fmt::format("{:.17g}", *FactorNumber(study.factors[k], rec.factors[k], study.units))
                               : CsvValue(rec.factors[k]));
    for (const auto& v : rec.responses) out += "," + CsvValue(v);
    out += fmt::format(",{},{}\n", rec.feasible ? "true" : "false", CsvField(rec.status));
  }
  return out;
}

nlohmann::json StudyJson(const Study& study, const std::vector<CaseRecord>& records,
                         long expected_cases) {
  nlohmann::json j;
  j["study"] = study.file;
  j["design"] = study.design;
  j["cases"] = expected_cases;
  j["completed"] = records.size();
  j["missing"] = expected_cases - static_cast<long>(records.size());
  j["failed"] = std::count_if(records.begin(), records.end(), [](const CaseRecord& r) { return !r.ok; });
  j["feasible"] = std::count_if(records.begin(), records.end(), [](const CaseRecord& r) { return r.feasible; });
  j["factors"] = nlohmann::json::array();
  for (const auto& f : study.factors) j["factors"].push_back(f.pointer);
  j["responses"] = nlohmann::json::array();
  for (const auto& r : study.responses) j["responses"].push_back(r.name);
  j["constraints"] = nlohmann::json::array();
  for (const auto& c : study.constraints) j["constraints"].push_back(c.Describe(study.responses[c.response].name));
  nlohmann::json best = nlohmann::json::object();
  for (std::size_t i = 0; i < study.responses.size(); ++i) {
    const CaseRecord* lo = nullptr;
    const CaseRecord* hi = nullptr;
    double vlo = 0, vhi = 0;
    for (const auto& rec : records) {
      if (!rec.feasible) continue;
      const auto v = ResponseNumber(rec.responses[i]);
      if (!v || !std::isfinite(*v)) continue;
      if (!lo || *v < vlo) lo = &rec, vlo = *v;
      if (!hi || *v > vhi) hi = &rec, vhi = *v;
    }
    best[study.responses[i].name] =
        lo ? nlohmann::json{{"min", {{"case", lo->index}, {"value", vlo}}},
                            {"max", {{"case", hi->index}, {"value", vhi}}}}
           : nlohmann::json(nullptr);
  }
  j["best"] = best;
  j["sensitivity"] = StudySensitivity(study, records);
  if (!study.pareto.empty()) {
    nlohmann::json p;
    for (const auto& t : study.pareto) {
      p["responses"].push_back(study.responses[t.response].name);
      p["goals"].push_back(t.maximize ? "max" : "min");
    }
    p["cases"] = ParetoFront(study, records);
    j["pareto"] = p;
  }
  j["failed_cases"] = nlohmann::json::array();
  for (const auto& rec : records)
    if (!rec.ok) j["failed_cases"].push_back({{"case", rec.index}, {"status", rec.status}});
  j["case_status"] = nlohmann::json::array();
  for (const auto& rec : records)
    j["case_status"].push_back({{"case", rec.index}, {"feasible", rec.feasible},
                                   {"binding", rec.binding}, {"status", rec.status}});
  return j;
}

std::string StudyTable(const Study& study, const nlohmann::json& j) {
  std::string out = fmt::format("Study {} ({} design): {} of {} cases, {} failed, {} feasible\n",
                                study.file, study.design, j["completed"].get<long>(), j["cases"].get<long>(),
                                j["failed"].get<long>(), j["feasible"].get<long>());
  std::size_t width = 8;
  for (const auto& r : study.responses) width = std::max(width, r.name.size());
  out += fmt::format("\n{:<{}}  {:>14} {:>6}  {:>14} {:>6}\n", "response", width, "min", "case", "max", "case");
  for (const auto& r : study.responses) {
    const nlohmann::json& b = j["best"][r.name];
    if (b.is_null()) {
      out += fmt::format("{:<{}}  {:>14} {:>6}  {:>14} {:>6}\n", r.name, width, "-", "", "-", "");
      continue;
    }
    out += fmt::format("{:<{}}  {:>14.6g} {:>6}  {:>14.6g} {:>6}\n", r.name, width,
                       b["min"]["value"].get<double>(), b["min"]["case"].get<long>(),
                       b["max"]["value"].get<double>(), b["max"]["case"].get<long>());
  }
  out += "(over the feasible cases; values in the problem's units)\n";
  if (j.contains("pareto")) {
    std::vector<std::string> cases;
    for (const auto& c : j["pareto"]["cases"]) cases.push_back(std::to_string(c.get<long>()));
    out += fmt::format("\nPareto front: {} case(s): {}\n", cases.size(),
                       cases.size() <= 40 ? fmt::format("{}", fmt::join(cases, " ")) : "see results.json");
  }
  const auto& failed = j["failed_cases"];
  if (!failed.empty()) {
    out += fmt::format("\nFailed cases ({}):\n", failed.size());
    for (std::size_t i = 0; i < std::min<std::size_t>(failed.size(), 10); ++i)
      out += fmt::format("  case {}: {}\n", failed[i]["case"].get<long>(), failed[i]["status"].get<std::string>());
    if (failed.size() > 10) out += "  ... (results.json lists them all)\n";
  }
  return out;
}

std::vector<PlotOutcome> PlotStudy(const std::string& directory, const Study& study,
                                   const std::vector<CaseRecord>& records) {
  std::vector<PlotOutcome> outcomes;
  auto numeric_factor = [&](std::size_t k) {
    bool any = false;
    for (const auto& rec : records) {
      if (!FactorNumber(study.factors[k], rec.factors[k], study.units)) return false;
      any = true;
    }
    return any;
  };
  auto distinct = [&](std::size_t k) {
    std::map<std::string, int> levels;
    for (const auto& rec : records) levels[rec.factors[k].dump()] = 0;
    return levels.size();
  };
  for (std::size_t k = 0; k < study.factors.size(); ++k) {
    if (!numeric_factor(k)) continue;
    // One line per combination of the other factors' levels (materials
    // against model weight, the report's Fig. 4), so that a line is a slice
    // in this factor alone; a Latin hypercube's cases share no levels and
    // are points.
    const bool scattered = study.design == "lhs";
    std::vector<std::size_t> others;
    for (std::size_t g = 0; g < study.factors.size(); ++g)
      if (g != k && distinct(g) >= 2) others.push_back(g);
    auto group_name = [&](const CaseRecord& rec) {
      if (scattered || others.empty()) return std::string("cases");
      std::string name;
      for (std::size_t g : others)
        name += fmt::format("{}{} = {}", name.empty() ? "" : ", ", study.factors[g].pointer, LevelText(rec.factors[g]));
      return name;
    };
    for (std::size_t i = 0; i < study.responses.size(); ++i) {
      std::map<std::string, std::vector<std::pair<double, double>>> series;
      for (const auto& rec : records) {
        if (!rec.ok) continue;
        const auto y = ResponseNumber(rec.responses[i]);
        if (!y || !std::isfinite(*y)) continue;
        series[group_name(rec)].emplace_back(*FactorNumber(study.factors[k], rec.factors[k], study.units), *y);
      }
      if (series.empty()) continue;
      PlotSpec spec;
      spec.name = FileStem(study.responses[i].name + "_vs_" + study.factors[k].pointer);
      spec.title = fmt::format("{} against {}", study.responses[i].name, study.factors[k].pointer);
      spec.x_label = study.factors[k].pointer + (study.factors[k].unit.empty() ? "" : " [" + study.factors[k].unit + "]");
      spec.y_label = study.responses[i].name;
      // More lines than a legend can name: the lines alone, said in the title.
      if (series.size() > 12) {
        spec.key = "off";
        spec.title += fmt::format(" ({} lines, one per combination of the other factors)", series.size());
      }
      for (auto& [name, pts] : series) {
        std::sort(pts.begin(), pts.end());
        PlotSeries s;
        s.title = name;
        s.points = scattered || pts.size() == 1;
        for (const auto& [x, y] : pts) s.x.push_back(x), s.y.push_back(y);
        spec.series.push_back(std::move(s));
      }
      outcomes.push_back(WritePlot(directory, spec));
    }
  }
  if (study.pareto.size() >= 2) {
    const std::size_t a = study.pareto[0].response, b = study.pareto[1].response;
    PlotSpec spec;
    spec.name = "pareto";
    spec.title = "Pareto front";
    spec.x_label = study.responses[a].name;
    spec.y_label = study.responses[b].name;
    PlotSeries all{"feasible cases", {}, {}, true}, front{"Pareto front", {}, {}, false};
    const std::vector<long> ids = ParetoFront(study, records);
    std::vector<std::pair<double, double>> fp;
    for (const auto& rec : records) {
      if (!rec.feasible) continue;
      const auto x = ResponseNumber(rec.responses[a]);
      const auto y = ResponseNumber(rec.responses[b]);
      if (!x || !y) continue;
      all.x.push_back(*x), all.y.push_back(*y);
      if (std::find(ids.begin(), ids.end(), rec.index) != ids.end()) fp.emplace_back(*x, *y);
    }
    std::sort(fp.begin(), fp.end());
    for (const auto& [x, y] : fp) front.x.push_back(x), front.y.push_back(y);
    spec.series = {all, front};
    outcomes.push_back(WritePlot(directory, spec));
  }
  return outcomes;
}

}  // namespace sting
