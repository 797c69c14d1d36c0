// libFuzzer target: arbitrary bytes as a study file. Without a "base" the
// study gets a small inline problem (a path as base is read relative to an
// empty scratch folder). Bad input must end in InputError naming the file;
// a valid study's cases must be generated within the size limit, and its
// first cases run (static and modes only, to keep each input fast) must be
// recorded as ok or failed, never throw.

#include <cstdint>
#include <filesystem>
#include <string>

#include "sting/io/json_reader.h"
#include "sting/io/study_reader.h"
#include "sting/core/errors.h"
#include "scratch_folder.h"
#include "sting/app/study.h"

namespace {

const char* kBase = R"({"units": "SI",
  "sting": {"sections": [{"length": 1.0, "r_start": 0.03, "r_end": 0.04, "r_hole": 0.005, "material": "steel"},
                         {"length": 0.5, "r_start": 0.04, "r_end": 0.04, "r_hole": 0, "material": "carbide"}]},
  "masses": [{"name": "model", "x": 0, "mass": 20, "Iy_cg": 0.5, "cg": [-0.1, 0]}],
  "load_cases": [{"name": "tip", "forces": [{"x": 0, "fz": 1000}]}],
  "lumping": {"segments": 4}})";


}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sting;
  const std::string file = (fuzz::ScratchFolder() / "study.json").string();
  const std::string text(reinterpret_cast<const char*>(data), size);
  Study study;
  try {
    nlohmann::json j = ParseJsonText(text, file);
    if (j.is_object() && !j.contains("base")) j["base"] = ParseJsonText(kBase, file);
    study = ReadStudy(j, file);
  } catch (const InputError& e) {
    if (e.file().empty()) __builtin_trap();  // an error names where
    return 0;
  }
  if (study.cases.empty() || study.cases.size() > static_cast<std::size_t>(kMaxStudyCases)) __builtin_trap();
  for (const StudyCase& c : study.cases)
    if (c.values.size() != study.factors.size()) __builtin_trap();
  for (Analysis a : study.analyses)
    if (a != Analysis::kStatic && a != Analysis::kModes) return 0;
  if (study.settings.modes.tolerance < 1e-5) return 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(study.cases.size(), 2); ++i) {
    const CaseRecord r = RunCase(study, study.cases[i]);
    if (r.ok != (r.status == "ok") || r.responses.size() != study.responses.size()) __builtin_trap();
    if (r.ok)
      for (const auto& v : r.responses)
        if (v.is_number_float() && !std::isfinite(v.get<double>())) __builtin_trap();
  }
  return 0;
}
