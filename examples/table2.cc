// The report's Table 2 beside the shipped HIRT-like stings: tip rotation and
// deflection under the 24,000 lbf normal force of condition 7 and the bare
// sting's Rayleigh frequency, for steel, carbide and the carbide-steel
// composite. Exit status 0 when the steel and carbide rows are within 2 % of
// Table 2 (the composite row cannot be matched; README.md explains why).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "sting/io/problem_reader.h"

int main() {
  using namespace sting;
  struct Row { const char* file; const char* label; double rotation_deg, deflection_in, frequency_hz; };
  const Row rows[] = {{"problems/hirt_steel.json", "steel", 7.37, 8.30, 17.0},
                      {"problems/hirt_carbide.json", "carbide", 2.47, 2.74, 21.5},
                      {"problems/hirt_composite.json", "composite", 2.88, 3.81, 16.0}};
  std::printf("%-10s %22s %22s %22s\n", "sting", "rotation deg (Table 2)", "deflection in (T. 2)",
              "frequency Hz (T. 2)");
  bool ok = true;
  for (const Row& row : rows) {
    const Problem p = ReadProblemFile(std::string(STING_SOURCE_DIR) + "/" + row.file);
    const BeamModel model(p);
    const StaticResult r = SolveLoadCase(p, model, p.load_cases.at(0));
    const double rot = r.tip_rotation_rad * 180 / std::numbers::pi;
    const double z = r.tip_deflection_m / 0.0254;
    const double f = RayleighFrequency(p, model).frequency_without_masses_Hz;
    std::printf("%-10s %12.3f (%6.2f) %12.3f (%6.2f) %12.2f (%6.1f)\n", row.label, rot,
                row.rotation_deg, z, row.deflection_in, f, row.frequency_hz);
    if (std::string(row.label) != "composite")
      ok = ok && std::fabs(rot / row.rotation_deg - 1) < 0.02 &&
           std::fabs(z / row.deflection_in - 1) < 0.02 && std::fabs(f / row.frequency_hz - 1) < 0.02;
  }
  return ok ? 0 : 1;
}
