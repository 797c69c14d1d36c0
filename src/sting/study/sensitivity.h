// The sensitivity of a study's responses to its factors, from its records.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "sting/model/study.h"
#include "sting/study/records.h"

namespace sting {

// The sensitivity of each response to each factor over the cases that
// completed: for a numeric factor the least-squares slope and its
// standardised form (slope * sd(factor) / sd(response)); for every factor
// with repeated levels the main effect (the spread of the response's mean
// over the factor's levels). One-at-a-time designs use, for each factor, the
// nominal case and that factor's own cases only.
nlohmann::json StudySensitivity(const Study& study, const std::vector<CaseRecord>& records);

}  // namespace sting
