// The Pareto front of a study's feasible cases.
#pragma once

#include <vector>

#include "sting/model/study.h"
#include "sting/study/records.h"

namespace sting {

// The non-dominated feasible cases under the study's Pareto goals.
std::vector<long> ParetoFront(const Study& study, const std::vector<CaseRecord>& records);

}  // namespace sting
