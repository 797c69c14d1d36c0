#include "commands.h"

#include <stdexcept>
#include <string>

namespace sting::cli {

// Defined in cmd_<name>.cc.
Setup SetupCheck, SetupStatic, SetupInfluence, SetupModes, SetupDivergence, SetupAeroelastic,
    SetupTrim, SetupSimulate, SetupOptimize, SetupIdentify, SetupStudy, SetupWeibull,
    SetupSchema;

namespace {

constexpr std::string_view kProblem = "Problem JSON file";
constexpr std::string_view kResults = "the results";

}  // namespace

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {{"check",
        "Validate a problem file and print a summary of the parsed model (sections, lengths, masses, "
        "materials, lumps) without analysing.",
        kProblem, "the summary"},
       &SetupCheck},
      {{"static",
        "Static deflection, rotation, bending moment, stress and strain of each load case, and "
        "Rayleigh's first frequency.",
        kProblem, kResults},
       &SetupStatic},
      {{"influence",
        "Flexibility influence coefficients C (CTF, CTM, CAF, CAM) and stiffness K = C^-1 at the lump "
        "stations or chosen stations.",
        kProblem, "C, K and the checks"},
       &SetupInfluence},
      {{"modes",
        "Natural frequencies and mode shapes: lumped 2n-DOF model, the report's Eq. 11 form and a "
        "converged finite-element reference, with their errors.",
        kProblem, kResults},
       &SetupModes},
      {{"divergence",
        "Static divergence of the sting-model system: q_D from K x = q_D A x, the margin q_D/q_max - 1 "
        "and the divergent shape. Exit 1 if q_D < q_max.",
        "Problem JSON file with an aerodynamics block", kResults},
       &SetupDivergence},
      {{"aeroelastic",
        "Aeroelastic frequencies and damping ratios against the dynamic pressure: the transient "
        "linearised about the static trim, its eigenvalues, the divergence and flutter pressures and "
        "the V-g plots. Exit 1 if the system is unstable at or below q_max.",
        "Problem JSON file with an aerodynamics block", kResults},
       &SetupAeroelastic},
      {{"trim",
        "Static aeroelastic equilibrium at q and alpha_p, or the alpha_p that gives a target model "
        "angle of attack. Exit 1 if the stress exceeds the allowable.",
        "Problem JSON file with an aerodynamics block", kResults},
       &SetupTrim},
      {{"simulate",
        "Transient sting-model motion (SMD2NDOF) over the problem's simulation block. Exit 1 if the "
        "sting diverges.",
        "Problem JSON file with a simulation block", "the summary"},
       &SetupSimulate},
      {{"optimize",
        "Size the sting (radii, lengths, materials) under the problem's optimize block. Exit 1 if no "
        "design satisfies every constraint, the solver did not converge, or the run was interrupted "
        "(Ctrl-C: the results so far are written).",
        "Problem JSON file with an optimize block", kResults},
       &SetupOptimize},
      {{"identify",
        "Fit damping (FCOF, FCOM, Coulomb, viscous) and stiffness constants to measured traces, "
        "calibration points and frequencies (the problem's identify block). Exit 1 if the fit did "
        "not converge or was interrupted (Ctrl-C: the best fit so far is written).",
        "Problem JSON file with an identify block", kResults},
       &SetupIdentify},
      {{"study",
        "A trade study: factors set by JSON pointer in a base problem, cases run in parallel, "
        "responses from the analyses into DIR/results.csv and results.json. Exit 1 if interrupted "
        "(Ctrl-C: the finished cases are kept) or a merge is incomplete.",
        "Study JSON file", "", "study"},
       &SetupStudy},
      {{"weibull",
        "Weibull modulus and characteristic strength of specimen fracture strengths (maximum "
        "likelihood, ASTM C1239) with the unbiased modulus and confidence bounds, the specimens' "
        "effective volume and area (ASTM C1683), and a material's weibull block.",
        "CSV file of fracture strengths, one specimen a row", kResults, "data"},
       &SetupWeibull},
      {{"schema",
        "Print the JSON Schema (draft 2020-12) of a problem file or a study file, for editors and "
        "validators (docs/problem-file.md, \"JSON Schema\").",
        "Which file's schema: problem (the default) or study", "", "file"},
       &SetupSchema},
  };
  return commands;
}

const CommandHelp& HelpOf(std::string_view name) {
  for (const Command& c : Commands())
    if (c.help.name == name) return c.help;
  throw std::out_of_range("no command " + std::string(name));
}

}  // namespace sting::cli
