#include "sting/io/simulation_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <numbers>

#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/core/errors.h"

namespace sting {
namespace {

using QK = QuantityKind;

PerLump ReadPerLump(const JsonNode& node, QK kind) {
  PerLump p;
  p.pointer = node.pointer();
  if (node.value().is_array()) {
    for (const JsonNode& e : node.Elements(true)) p.values.push_back(e.NonNegativeQuantity(kind));
  } else {
    p.values.push_back(node.NonNegativeQuantity(kind));
  }
  return p;
}

// The per-lump settings against the lumps the problem makes (BuildLumps):
// a damping value once for every lump or once per lump, a given initial
// state once per lump, and a friction level and a fraction of the load
// (FCOF, FCOM) never both on the same DOFs.
void CheckPerLump(const SimulationSettings& s, const Problem& problem) {
  const std::size_t n = BuildLumps(problem, BeamModel(problem)).size();
  const DampingSettings& d = s.damping;
  for (const PerLump* v : {&d.fcof, &d.fcom, &d.coulomb_force, &d.coulomb_moment})
    if (v->values.size() > 1 && v->values.size() != n)
      throw InputError(problem.file, v->pointer,
                       fmt::format("{} values for {} lumps (one value, or one per lump in the "
                                   "order of increasing x)",
                                   v->values.size(), n));
  if (s.initial == SimulationSettings::Initial::kGiven)
    for (const PerLump* v : {&s.initial_z, &s.initial_theta})
      if (!v->values.empty() && v->values.size() != n)
        throw InputError(problem.file, v->pointer,
                         fmt::format("{} values for {} lumps", v->values.size(), n));
  if (d.coulomb_force.Any() && d.fcof.Any())
    throw InputError(problem.file, d.fcof.pointer, "give either coulomb_force or fcof, not both");
  if (d.coulomb_moment.Any() && d.fcom.Any())
    throw InputError(problem.file, d.fcom.pointer, "give either coulomb_moment or fcom, not both");
}

}  // namespace

SimulationSettings ReadSimulation(const JsonNode& node, const Problem& problem) {
  node.ExpectObject({"t_start", "t_end", "output_rate", "integrator", "tolerance", "step",
                     "initial", "self_weight", "nose_x", "window", "settling_amplitude",
                     "stop", "damping", "reduction", "max_steps"});
  SimulationSettings s;
  if (auto t = node.Find("t_start")) s.t_start_s = t->Quantity(QK::kTime);
  const JsonNode end = node.At("t_end");
  s.t_end_s = end.Quantity(QK::kTime);
  if (!(s.t_end_s > s.t_start_s))
    end.Fail(fmt::format("the run must end after it starts ({} s)", s.t_start_s));
  if (s.t_end_s - s.t_start_s > 3600.0) end.Fail("a run of more than an hour is not a tunnel start");
  if (auto r = node.Find("output_rate")) {
    s.output_rate_Hz = r->PositiveQuantity(QK::kFrequency);
    if ((s.t_end_s - s.t_start_s) * s.output_rate_Hz > kMaxOutputSamples)
      r->Fail(fmt::format("{:.4g} output samples: at most {:.0f}",
                          (s.t_end_s - s.t_start_s) * s.output_rate_Hz, kMaxOutputSamples));
  }
  if (auto i = node.Find("integrator")) s.integrator = i->Choice(SimulationSettings::kIntegratorNames, "integrator");
  if (auto t = node.Find("tolerance")) {
    s.tolerance = t->Number();
    if (!(s.tolerance >= 1e-13 && s.tolerance <= 1e-2))
      t->Fail(fmt::format("the tolerance must lie in [1e-13, 1e-2], found {}", s.tolerance));
  }
  if (auto h = node.Find("step")) {
    s.rk4_step_s = h->PositiveQuantity(QK::kTime);
    if ((s.t_end_s - s.t_start_s) / s.rk4_step_s > 5e7)
      h->Fail("more than 5e7 steps");
  }
  if (auto m = node.Find("max_steps")) s.max_steps = m->Integer(1, 1000000000);
  if (auto i = node.Find("initial"); i && i->value().is_object()) {
    i->ExpectObject({"z", "theta"});
    s.initial = SimulationSettings::Initial::kGiven;
    auto read = [&](const char* key, QK kind, PerLump* out) {
      out->pointer = i->pointer() + "/" + key;
      if (auto e = i->Find(key))
        for (const JsonNode& x : e->Elements(true)) out->values.push_back(x.Quantity(kind));
    };
    read("z", QK::kLength, &s.initial_z);
    read("theta", QK::kAngle, &s.initial_theta);
  } else if (i) {
    s.initial = i->Choice(SimulationSettings::kInitialNames, "initial state");
  }
  if (auto w = node.Find("self_weight")) s.self_weight = w->Bool();
  if (auto x = node.Find("nose_x")) {
    s.nose_x_m = x->Quantity(QK::kLength);
    if (std::fabs(*s.nose_x_m) > 1000.0) x->Fail("the nose is implausibly far away");
  }
  if (auto w = node.Find("window")) {
    const auto e = w->Elements();
    if (e.size() != 2) w->Fail("the window is [t_from, t_to]");
    const double a = e[0].Quantity(QK::kTime), b = e[1].Quantity(QK::kTime);
    if (!(b > a)) e[1].Fail("the window must end after it starts");
    if (a < s.t_start_s || b > s.t_end_s)
      w->Fail(fmt::format("the window must lie inside the run, {} to {} s", s.t_start_s, s.t_end_s));
    s.window_s = std::make_pair(a, b);
  }
  if (auto a = node.Find("settling_amplitude"))
    s.settling_amplitude_rad = a->PositiveQuantity(QK::kAngle);
  if (auto st = node.Find("stop")) {
    st->ExpectObject({"max_rotation", "stress_factor"});
    if (auto r = st->Find("max_rotation")) {
      s.stop_rotation_rad = r->PositiveQuantity(QK::kAngle);
      if (s.stop_rotation_rad > std::numbers::pi / 2) r->Fail("at most 90 deg");
    }
    if (auto f = st->Find("stress_factor")) {
      s.stop_stress_factor = f->Number();
      if (!(s.stop_stress_factor > 0.0)) f->Fail("the stress factor must be positive");
    }
  }
  if (auto red = node.Find("reduction")) {
    red->ExpectObject({"cutoff", "modes"});
    if (red->Has("cutoff") == red->Has("modes"))
      red->Fail("give either cutoff (a frequency) or modes (a count)");
    if (auto c = red->Find("cutoff")) s.modal_cutoff_Hz = c->PositiveQuantity(QK::kFrequency);
    if (auto m = red->Find("modes")) s.modal_count = static_cast<int>(m->Integer(1, 1002));
  }
  if (auto d = node.Find("damping")) {
    d->ExpectObject({"fcof", "fcom", "coulomb_force", "coulomb_moment", "modal", "rayleigh"});
    if (auto v = d->Find("fcof")) s.damping.fcof = ReadPerLump(*v, QK::kDimensionless);
    if (auto v = d->Find("fcom")) s.damping.fcom = ReadPerLump(*v, QK::kDimensionless);
    if (auto v = d->Find("coulomb_force")) s.damping.coulomb_force = ReadPerLump(*v, QK::kForce);
    if (auto v = d->Find("coulomb_moment")) s.damping.coulomb_moment = ReadPerLump(*v, QK::kMoment);
    if (auto v = d->Find("modal")) {
      for (const JsonNode& e : v->Elements(true)) {
        const double z = e.Number();
        if (!(z >= 0.0 && z < 1.0)) e.Fail(fmt::format("a damping ratio must lie in [0, 1), found {}", z));
        s.damping.modal_ratios.push_back(z);
      }
    }
    if (auto r = d->Find("rayleigh")) {
      r->ExpectObject({"mass", "stiffness"});
      if (auto a = r->Find("mass")) s.damping.rayleigh_mass = a->NonNegativeQuantity(QK::kFrequency);
      if (auto b = r->Find("stiffness")) s.damping.rayleigh_stiffness = b->NonNegativeQuantity(QK::kTime);
    }
  }
  CheckPerLump(s, problem);
  return s;
}

}  // namespace sting
