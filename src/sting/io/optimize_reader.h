// Reading the `optimize` block of a problem (docs/commands/optimize.md)
// into OptimizeSettings (model/optimize.h), in SI. Every failure throws
// InputError naming the file and the JSON pointer of the offending value.
//
// Format (lengths, masses, forces, frequencies and times are numbers in the
// file's units or strings with a unit of their own, "3 in"):
//
//   "optimize": {
//     "variables": [{"section": 0, "field": "r_start", "min": 1.5, "max": "3 in"}],
//     "links": [{"section": 1, "field": "r_start",
//                "equals": {"section": 0, "field": "r_end"}}],
//     "objective": "tip_deflection",
//     "constraints": {
//       "stress": true,            // or {"load_cases": ["c7"]}
//       "brittle_safety_factor": 1.5,
//       "divergence_margin": 0.2,  // q_D / q_max - 1 >= 0.2
//       "min_frequency": 15,       // Hz
//       "frequency_model": "lumped",
//       "max_mass": "2000 kg",     // or "max_weight" (a force), not both
//       "envelope": [{"x": 0, "r_max": 2.5}, {"x": 127.5, "r_max": 4}],
//       "min_wall": 0.5,
//       "total_length": 127.5,
//       "settle_before_window": true,
//       "transient_stress": true,
//       "max_failure_probability": 1e-4  // or {"value": 1e-4, "load_cases": ["c7"]}
//     },
//     "materials": [{"section": 0, "candidates": ["steel", "carbide"]}],
//     "solver": {"library": "nlopt", "algorithm": "LD_SLSQP", "tolerance": 1e-8,
//                "max_evaluations": 3000, "multistart": 0, "gradient_check": false,
//                "threads": 0, "max_enumeration": 729, "seed": 1}
//   }
//
// Rules:
//  - "section" is a 0-based index into /sting/sections or the "name" of
//    exactly one section; "field" is r_start, r_end, r_hole or length.
//  - variables (required, non-empty): "min" and "max" are both required
//    lengths, min < max <= 1000 m; min > 0 for r_start, r_end and length,
//    min >= 0 for r_hole. No (section, field) appears twice. The problem's
//    value is the initial design and may lie outside the bounds.
//  - links: the target (section, field) takes the value of the source
//    ("equals"). A target is neither a variable nor another link's target,
//    nor its own source; a length follows only a length and a radius only a
//    radius. Links are resolved in file order: a source is a variable, an
//    earlier link's target, or a fixed value (the problem's), never a later
//    link's target.
//  - objective: a type name (its defaults), an object {"type", "load_case",
//    "model", "weight", "scale"}, or a non-empty array of these (a weighted
//    sum, sum of weight * value / scale; strings allowed as elements).
//    Types: tip_deflection, tip_rotation (load_case: default the first load
//    case, the problem needs one), frequency ("model": "lumped" default, or
//    "reference"), mass, transient_peak, settling_time (these two need the
//    simulation block). load_case is for tip terms only, model for frequency
//    only. weight > 0 (default 1); scale > 0, a quantity of the term's kind
//    (length, angle, frequency, mass, angle, time; default: the term's value
//    at the initial design). No term appears twice. Absent: tip_deflection on
//    the first load case.
//  - constraints (all optional): stress true (all load cases; the problem
//    needs one) or {"load_cases": [names]} (non-empty, known, no duplicates);
//    brittle_safety_factor > 0; divergence_margin a number > -1, needing the
//    aerodynamics block with a body; min_frequency > 0; frequency_model
//    "lumped" | "reference", only with min_frequency; max_mass > 0 or
//    max_weight > 0 (converted by standard gravity), not both; envelope a
//    non-empty array of {"x", "r_max"} with x strictly increasing and
//    r_max > 0; min_wall > 0; total_length > 0, needing a length variable and
//    reachable within the bounds (links counted); settle_before_window and
//    transient_stress booleans, true needing the simulation block (and
//    settle_before_window its window); max_failure_probability in (0, 1), a
//    number (every load case) or {"value", "load_cases"} (as for stress),
//    needing a Weibull strength on a section's material or a candidate.
//  - materials: [{"section", "candidates"}], each section at most once,
//    candidates a non-empty list of known material names without duplicates
//    (resolved to the materials, with the file's overrides, in that order).
//  - solver: library "nlopt" (default) | "ipopt"; algorithm (NLopt only)
//    LD_SLSQP (default), LD_MMA, LD_CCSAQ, LN_COBYLA or GN_ISRES, and not
//    LD_MMA / LD_CCSAQ with total_length (they take no equality); tolerance
//    in (0, 0.1); max_evaluations 1 to 1e7; multistart 0 to 1000;
//    gradient_check a boolean; threads 0 to 256; max_enumeration 1 to 1e7;
//    seed 0 to 2^32 - 1.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sting/io/json_reader.h"
#include "sting/model/optimize.h"
#include "sting/model/problem.h"

namespace sting {

// The NLopt algorithms the optimiser offers (the reader's and the command
// line's one list).
inline constexpr const char* kNloptAlgorithms[] = {"LD_SLSQP", "LD_MMA", "LD_CCSAQ", "LN_COBYLA",
                                                   "GN_ISRES"};

// `node` is /optimize of a problem whose other blocks are read; `materials`
// the problem's material map (library and definitions); section_names[i] the
// "name" of /sting/sections/i ("" when it has none).
OptimizeSettings ReadOptimize(const JsonNode& node, const Problem& problem,
                              const std::map<std::string, Material>& materials,
                              const std::vector<std::string>& section_names);

}  // namespace sting
