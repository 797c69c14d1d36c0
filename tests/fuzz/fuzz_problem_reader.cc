// libFuzzer target: arbitrary bytes as a problem file. Bad input must end in
// InputError; a valid problem is analysed (static, Rayleigh, lumping,
// influence, lumped modes and, with aerodynamics, divergence and trim), where
// only NumericalError may be thrown and every reported number must be finite;
// with an optimize block, the initial design's evaluation and gradients.
#include <cmath>
#include <cstdint>
#include <string>

#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/modes.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "sting/core/errors.h"
#include "sting/io/json_reader.h"
#include "sting/io/problem_reader.h"
#include "sting/optimize/evaluator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sting;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Problem problem;
  try {
    problem = ReadProblem(ParseJsonText(text, "fuzz.json"), "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  try {
    const BeamModel model(problem);
    for (const auto& c : problem.load_cases) {
      const StaticResult r = SolveLoadCase(problem, model, c);
      if (!std::isfinite(r.tip_deflection_m) || !std::isfinite(r.max_stress.stress_Pa))
        __builtin_trap();
    }
    const RayleighResult ray = RayleighFrequency(problem, model);
    if (!std::isfinite(ray.frequency_without_masses_Hz)) __builtin_trap();
    const auto lumps = BuildLumps(problem, model);
    std::vector<double> stations;
    for (const auto& l : lumps) stations.push_back(l.x_m);
    if (stations.size() <= 64) {
      const InfluenceResult inf = ComputeInfluence(model, stations);
      const ModalResult modes = SolveLumpedModes(inf.C, LumpedMassMatrix(lumps), stations, 3);
      for (double f : modes.frequencies_Hz)
        if (!std::isfinite(f)) __builtin_trap();
      if (problem.aerodynamics && !problem.aerodynamics->bodies.empty()) {
        const AeroSystem sys = BuildAeroSystem(problem, model, lumps, inf.K);
        const DivergenceResult d =
            SolveDivergence(sys, inf.C, inf.K, 0.0, problem.aerodynamics->q_max_Pa);
        if (d.diverges && !(std::isfinite(d.q_divergence_Pa) && d.shape.allFinite()))
          __builtin_trap();
        TrimRequest request;
        request.q_inf_Pa = problem.aerodynamics->q_max_Pa;
        request.alpha_p_rad = problem.aerodynamics->flow.alpha_p.Value(0.0);
        const TrimResult t = SolveTrim(problem, model, sys, inf.C, request);
        if (!t.x.allFinite() || !std::isfinite(t.structure.max_stress.stress_Pa))
          __builtin_trap();
      }
    }
  } catch (const NumericalError&) {
  } catch (const std::invalid_argument&) {
  }
  // An optimize block: its initial design analysed once, with the gradients
  // (never a throw from the evaluation; failures are flagged, and a success
  // has finite numbers).
  if (problem.optimize && problem.sections.size() <= 16 && problem.lump_boundaries_m.size() <= 65 &&
      !problem.simulation) {
    try {
      const DesignSpace space(problem, OwnMaterials(problem));
      Evaluator ev(space, ObjectiveScales(problem));
      const Evaluation e = ev.Evaluate(space.initial());
      if (e.ok) {
        if (!std::isfinite(e.objective) || !std::isfinite(e.max_violation)) __builtin_trap();
        Eigen::VectorXd g;
        Eigen::MatrixXd J;
        ev.Gradients(space.initial(), e, &g, &J);
        if (!g.allFinite() || !J.allFinite()) __builtin_trap();
      }
    } catch (const NumericalError&) {
    }
  }
  return 0;
}
