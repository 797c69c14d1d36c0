// Reading the `identify` block of a problem (docs/commands/identify.md)
// into IdentifySettings (model/identify.h), in SI, with its traces. Every
// failure throws InputError naming the file and the JSON pointer, or the
// CSV file and its line.
//
//   "identify": {
//     "runs": [{"name": "run 1", "file": "run1.csv", "time_column": "t", "time_unit": "s",
//               "signals": [{"quantity": "theta_1", "column": "theta", "unit": "deg",
//                            "weight": 1, "scale": "0.1 deg"}],
//               "window": [0.02, 0.2], "t_end": 0.2,
//               "flow": {"q": ..., "V": ..., "alpha_p": ..., "x_o": ..., "z_o": ...},
//               "measured_loads": {"N_T1": ..., "M_T1": ...}}],
//     "calibration": [{"x": 0, "fz": "1000 lbf", "my": 0, "deflection": "0.01 in",
//                      "rotation": "0.05 deg", "weight": 1, "tolerance": 0.01}],
//     "frequencies": [{"mode": 1, "value": "55 Hz", "weight": 1, "tolerance": 0.01}],
//     "parameters": [{"parameter": "fcof", "min": 0, "max": 0.2, "start": 0.03,
//                     "lump": 1, "joint": 0, "run": 0, "signal": "theta_1", "name": "..."}],
//     "fit": {"algorithm": "LN_BOBYQA", "starts": 4, "seed": 1, "tolerance": 1e-6,
//             "max_evaluations": 2000, "staged": false, "threads": 0},
//     "compare_laws": ["coulomb_like", "coulomb", "viscous"]
//   }
//
// The rules are docs/problem-file.md's "Validation" list, "identify".
#pragma once

#include <string>

#include "sting/io/json_reader.h"
#include "sting/model/identify.h"
#include "sting/model/problem.h"

namespace sting {

inline constexpr const char* kIdentifyAlgorithms[] = {"LN_BOBYQA", "LN_NELDERMEAD", "LN_COBYLA",
                                                      "LN_SBPLX"};

// `node` is /identify of a problem whose other blocks are read.
IdentifySettings ReadIdentify(const JsonNode& node, const Problem& problem);

}  // namespace sting
