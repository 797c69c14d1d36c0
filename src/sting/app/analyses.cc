#include "sting/app/analyses.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "sting/beam/modes.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "sting/core/errors.h"
#include "sting/dynamics/transient.h"
#include "sting/io/aero_results.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"
#include "sting/io/transient_results.h"
#include "sting/model/units.h"
#include "sting/optimize/evaluator.h"

namespace sting {

AeroContext BuildAeroContext(Problem problem, const std::string& command) {
  if (!problem.aerodynamics || problem.aerodynamics->bodies.empty())
    throw InputError(problem.file, problem.aerodynamics ? "/aerodynamics/bodies" : "/aerodynamics",
                     fmt::format("`sting {}` needs an aerodynamics block with at least one "
                                 "body (see docs/problem-file.md, \"Aerodynamics\")",
                                 command));
  AeroContext c;
  c.problem = std::move(problem);
  c.model = std::make_unique<BeamModel>(c.problem);
  c.lumps = BuildLumps(c.problem, *c.model);
  std::vector<double> stations;
  for (const auto& l : c.lumps) stations.push_back(l.x_m);
  c.influence = ComputeInfluence(*c.model, stations);
  c.system = BuildAeroSystem(c.problem, *c.model, c.lumps, c.influence.K);
  return c;
}

std::vector<LoadCase> LoadCasesOrSelfWeight(const Problem& problem) {
  if (!problem.load_cases.empty()) return problem.load_cases;
  return {LoadCase{"self weight", true, {}, {}}};
}

ModesReport ComputeModes(const Problem& problem, const BeamModel& model,
                         const ModesSettings& settings) {
  ModesReport report;
  report.count = settings.count;
  report.tolerance = settings.tolerance;
  report.lump_count = static_cast<int>(BuildLumps(problem, model).size());
  report.lumped = LumpedModes(problem, model, settings.count);
  report.translational = TranslationalModes(problem, model, settings.count);
  ReferenceOptions ref;
  ref.count = settings.count;
  ref.tolerance = settings.tolerance;
  ref.theory = settings.theory;
  report.reference = ConvergedReference(problem, model, ref);
  if (settings.shear && settings.theory != BeamTheory::kTimoshenko) {
    // Its frequencies alone are used: extrapolated from two meshes (the
    // Timoshenko element's frequencies converge as h^2), they reach the
    // tolerance on meshes some 4 times coarser.
    ReferenceOptions shear = ref;
    shear.theory = BeamTheory::kTimoshenko;
    shear.extrapolate = true;
    report.shear = ConvergedReference(problem, model, shear);
  }
  report.rayleigh = RayleighFrequency(problem, model);
  return report;
}

TrimRequest DefaultTrimRequest(const Problem& problem) {
  TrimRequest request;
  request.q_inf_Pa = problem.aerodynamics->q_max_Pa;
  request.alpha_p_rad = problem.aerodynamics->flow.alpha_p.Value(0.0);
  return request;
}

TrimReport SolveTrimReport(const AeroContext& c, const TrimRequest& request) {
  const double q_ref = request.q_inf_Pa > 0 ? request.q_inf_Pa : c.problem.aerodynamics->q_max_Pa;
  // For tables the divergence solve may fail where the trim does not; it is
  // then reported as unknown rather than failing the trim.
  auto divergence_at = [&](double alpha_p) {
    try {
      return SolveDivergenceRefined(c.problem, *c.model, c.lumps, c.system, c.influence, alpha_p,
                                    q_ref);
    } catch (const NumericalError&) {
      DivergenceResult none;
      none.q_divergence_Pa = std::numeric_limits<double>::quiet_NaN();
      none.shape = Eigen::VectorXd::Zero(2 * c.system.n);
      return none;
    }
  };
  TrimReport report;
  report.trim = TrySolveTrim(c.problem, *c.model, c.system, c.influence.C, request);
  if (!report.trim.failure.empty()) {
    const DivergenceResult d0 =
        divergence_at(request.alpha_p_rad.value_or(request.target_alpha_T_rad.value_or(0.0)));
    const UnitInfo stress = SystemUnit(c.problem.units, QuantityKind::kStress);
    throw NumericalError(fmt::format(
        "trim at q = {:.6g} {} (divergence at {}): {}", request.q_inf_Pa / stress.to_si,
        stress.label,
        d0.diverges ? fmt::format("{:.6g} {}", d0.q_divergence_Pa / stress.to_si, stress.label)
                    : "none found",
        report.trim.failure));
  }
  report.divergence = divergence_at(report.trim.alpha_p_rad);
  return report;
}

OptimizeOutcome RunOptimization(const nlohmann::json& source, const Problem& problem,
                                const std::string& target_file) {
  OptimizeOutcome out;
  out.result = Optimize(problem);
  const CandidateResult& w = out.result.candidates[static_cast<std::size_t>(out.result.winner)];
  const DesignSpace space(problem, w.materials);
  out.design = space.Apply(w.x);
  out.design_json = DesignJson(source, problem, out.design, problem.file, target_file);
  Problem reread;
  try {
    reread = ReadProblem(out.design_json, target_file);
  } catch (const InputError& e) {
    throw NumericalError(
        fmt::format("the optimal design does not read back as a valid problem: {}", e.what()));
  }
  const Evaluator ev(space, ObjectiveScales(problem));
  out.recheck.evaluation = ev.AnalyseProblem(reread);
  if (!out.recheck.evaluation.ok)
    throw NumericalError("the re-check of the optimal design failed: " +
                         out.recheck.evaluation.error);
  out.recheck.feasible = out.recheck.evaluation.max_violation <= 1e-6;
  out.recheck.active = ActiveConstraints(out.recheck.evaluation);
  out.json = OptimizeJson(problem, out.result, out.design_json, out.recheck);
  return out;
}

namespace {

AnalysisOutcome Analyse(Analysis a, const Problem& problem, const nlohmann::json& source,
                        const AnalysisSettings& settings) {
  AnalysisOutcome out;
  switch (a) {
    case Analysis::kStatic: {
      const BeamModel model(problem);
      std::vector<StaticResult> results;
      StaticOptions options;
      options.governing_stations = true;  // as `sting static` reports them
      for (const auto& c : LoadCasesOrSelfWeight(problem))
        results.push_back(SolveLoadCase(problem, model, c, options));
      out.json = StaticJson(problem, model, results, RayleighFrequency(problem, model));
      break;
    }
    case Analysis::kModes: {
      const BeamModel model(problem);
      const ModesReport report = ComputeModes(problem, model, settings.modes);
      out.json = ModesJson(problem, report);
      if (!report.reference.converged)
        out.failure = fmt::format(
            "the finite-element reference did not converge to {:.0e} (last change {:.2e} at "
            "{} elements)",
            settings.modes.tolerance, report.reference.relative_change,
            report.reference.solution.elements);
      break;
    }
    case Analysis::kDivergence: {
      const auto c = BuildAeroContext(problem, "divergence");
      const Aerodynamics& aero = *c.problem.aerodynamics;
      const DivergenceResult d =
          SolveDivergenceRefined(c.problem, *c.model, c.lumps, c.system, c.influence,
                                 aero.flow.alpha_p.Value(0.0), aero.q_max_Pa);
      out.json = DivergenceJson(c.problem, c.lumps, c.system, d);
      break;
    }
    case Analysis::kTrim: {
      const auto c = BuildAeroContext(problem, "trim");
      const TrimReport t = SolveTrimReport(c, DefaultTrimRequest(c.problem));
      out.json = TrimJson(c.problem, *c.model, c.lumps, c.system, t.trim, t.divergence);
      break;
    }
    case Analysis::kSimulate: {
      if (!problem.simulation)
        throw InputError(problem.file, "/simulation", "`sting simulate` needs a simulation block");
      const BeamModel model(problem);
      const TransientModel system(problem, model, *problem.simulation);
      const TransientResult r = system.Simulate();
      out.json = SimulateJson(problem, model, system, *problem.simulation, r);
      if (r.diverged) out.failure = r.message;
      break;
    }
    case Analysis::kOptimize: {
      if (!problem.optimize)
        throw InputError(problem.file, "/optimize",
                         "`sting optimize` needs an optimize block (see docs/commands/optimize.md)");
      Problem p = problem;
      p.optimize->solver.threads = settings.optimize_threads;
      OptimizeOutcome o = RunOptimization(source, p, p.file);
      if (o.result.interrupted) throw InterruptedError();
      out.json = std::move(o.json);
      break;
    }
  }
  if (out.failure.empty()) CheckFinite(out.json, ToString(a), problem);
  return out;
}

}  // namespace

AnalysisOutcome RunAnalysis(Analysis a, const Problem& problem, const nlohmann::json& source,
                            const AnalysisSettings& settings) {
  try {
    return Analyse(a, problem, source, settings);
  } catch (const NumericalError& e) {
    AnalysisOutcome out;
    out.failure = e.what();
    return out;
  }
}

}  // namespace sting
