// Results of `sting study`: results.csv (one row per case: case, each factor
// by its JSON pointer, each response by its name, feasible, status),
// results.json (the summary: best feasible case per response, sensitivities,
// the Pareto front, the failed cases), the readable summary and the plots.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/io/plot.h"
#include "sting/model/study.h"
#include "sting/study/records.h"

namespace sting {

std::string StudyCsv(const Study& study, const std::vector<CaseRecord>& records);

nlohmann::json StudyJson(const Study& study, const std::vector<CaseRecord>& records,
                         long expected_cases);
// The readable summary of a StudyJson document.
std::string StudyTable(const Study& study, const nlohmann::json& summary);

// Each numeric response against each factor, and the Pareto front.
std::vector<PlotOutcome> PlotStudy(const std::string& directory, const Study& study,
                                   const std::vector<CaseRecord>& records);

}  // namespace sting
