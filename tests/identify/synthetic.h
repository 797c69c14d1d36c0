// Synthetic measured traces for the identification tests and benchmarks:
// the transient solver run with known constants, sampled, with seeded
// Gaussian noise of a given fraction of each signal's oscillation amplitude.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/dynamics/transient.h"
#include "sting/io/problem_reader.h"

namespace sting::test {

struct SyntheticTrace {
  double theta_amplitude_rad = 0.0, z_amplitude_m = 0.0;
  int rows = 0;
};

// Simulates `json` (a problem with a simulation block) after `edit` has
// changed the read problem (the true constants), keeps every `stride`-th
// output from the `first` in [from, to] and writes "t,theta_1_deg,z_1_m" to `csv` with noise
// of `noise` times each signal's amplitude over those samples.
inline SyntheticTrace WriteSyntheticTrace(const nlohmann::json& json, const std::string& file,
                                          const std::function<void(Problem*)>& edit, double from,
                                          double to, int stride, double noise, unsigned seed,
                                          const std::filesystem::path& csv, int first = 0) {
  Problem p = ReadProblem(json, file);
  edit(&p);
  const BeamModel model(p);
  const TransientModel system(p, model, *p.simulation);
  const TransientResult r = system.Simulate();
  const int n = system.lumps();
  std::vector<double> t, th, z;
  for (std::size_t k = static_cast<std::size_t>(first); k < r.t.size(); k += static_cast<std::size_t>(stride))
    if (r.t[k] >= from - 1e-12 && r.t[k] <= to + 1e-12) {
      t.push_back(r.t[k]);
      th.push_back(r.q[k](n));
      z.push_back(r.q[k](0));
    }
  SyntheticTrace out;
  out.theta_amplitude_rad = OscillationAmplitude(t, th);
  out.z_amplitude_m = OscillationAmplitude(t, z);
  out.rows = static_cast<int>(t.size());
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::ofstream f(csv);
  f << "t,theta_1_deg,z_1_m\n";
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double a = th[k] + noise * out.theta_amplitude_rad * gauss(rng);
    const double b = z[k] + noise * out.z_amplitude_m * gauss(rng);
    f << fmt::format("{:.7f},{:.10g},{:.10g}\n", t[k], a * 180.0 / 3.141592653589793, b);
  }
  return out;
}

}  // namespace sting::test
