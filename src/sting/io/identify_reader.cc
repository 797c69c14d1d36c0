#include "sting/io/identify_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/beam/modes.h"
#include "sting/core/errors.h"
#include "sting/io/aero_reader.h"
#include "sting/io/csv_reader.h"

namespace sting {
namespace {

using QK = QuantityKind;

struct KindInfo {
  IdentifyKind kind;
  QK quantity;
};

// The parameters by kind (named by ToString(IdentifyKind)), with the kind
// of quantity of their values.
constexpr KindInfo kKinds[] = {
    {IdentifyKind::kFcof, QK::kDimensionless},
    {IdentifyKind::kFcom, QK::kDimensionless},
    {IdentifyKind::kCoulombForce, QK::kForce},
    {IdentifyKind::kCoulombMoment, QK::kMoment},
    {IdentifyKind::kViscousRatio, QK::kDimensionless},
    {IdentifyKind::kRayleighMass, QK::kFrequency},
    {IdentifyKind::kRayleighStiffness, QK::kTime},
    {IdentifyKind::kStiffnessScale, QK::kDimensionless},
    {IdentifyKind::kJointKTheta, QK::kRotationalStiffness},
    {IdentifyKind::kJointKz, QK::kTranslationalStiffness},
    {IdentifyKind::kTimeShift, QK::kTime},
    {IdentifyKind::kOffset, QK::kDimensionless},  // the signal's kind
};

QK SignalKind(TraceQuantity q) { return q == TraceQuantity::kTheta1 ? QK::kAngle : QK::kLength; }

TraceQuantity ReadQuantity(const JsonNode& node) { return node.Choice(kTraceQuantityNames, "quantity"); }

double Weight(const JsonNode& node) {
  if (auto w = node.Find("weight")) {
    const double v = w->Number();
    if (!(v > 0.0 && v <= 1e6)) w->Fail(fmt::format("a weight must lie in (0, 1e6], found {}", v));
    return v;
  }
  return 1.0;
}

double Tolerance(const JsonNode& node) {
  if (auto t = node.Find("tolerance")) {
    const double v = t->Number();
    if (!(v > 0.0 && v <= 1.0))
      t->Fail(fmt::format("a relative tolerance must lie in (0, 1], found {}", v));
    return v;
  }
  return 0.01;
}

std::optional<TimeHistory> Override(const std::optional<JsonNode>& block, const char* key, QK kind,
                                    const std::string& base) {
  if (!block) return std::nullopt;
  if (auto h = block->Find(key)) return ReadHistory(*h, kind, base);
  return std::nullopt;
}

IdentifyRun ReadRun(const JsonNode& node, std::size_t index, const Problem& problem,
                    const std::string& base) {
  node.ExpectObject({"name", "file", "time_column", "time_unit", "signals", "window", "t_end",
                     "flow", "measured_loads"});
  IdentifyRun run;
  run.pointer = node.pointer();
  run.name = node.Has("name") ? node.At("name").String() : fmt::format("run {}", index + 1);
  const JsonNode file = node.At("file");
  const CsvTable table = ReadTrace(file, base);
  run.file = table.file;
  if (table.rows() < 2)
    file.Fail(fmt::format("{} has {} data row: a trace needs at least two", table.file,
                          table.rows()));
  const std::vector<double> t =
      TraceColumn(node, table, "time_column", table.names[0], ValueFactor(node, QK::kTime, "time_unit"));
  CheckTraceTimes(node, table, t);

  // The window, in the trace's time, inside the trace (the simulation's
  // span is checked with the time shifts, in ReadIdentify).
  run.window = {t.front(), t.back()};
  if (auto w = node.Find("window")) {
    const auto e = w->Elements();
    if (e.size() != 2) w->Fail("the window is [t_from, t_to]");
    const double a = e[0].Quantity(QK::kTime), b = e[1].Quantity(QK::kTime);
    if (!(b > a)) e[1].Fail("the window must end after it starts");
    const double slack = 1e-9 * std::max(1.0, std::fabs(t.back()));
    if (a < t.front() - slack || b > t.back() + slack)
      w->Fail(fmt::format("the window {} to {} s is not inside the trace {} ({} to {} s)", a, b,
                          table.file, t.front(), t.back()));
    run.window = {a, b};
  }

  const JsonNode signals = node.At("signals");
  std::set<TraceQuantity> seen;
  for (const JsonNode& s : signals.Elements(true)) {
    s.ExpectObject({"quantity", "column", "unit", "weight", "scale"});
    TraceSignal sig;
    sig.pointer = s.pointer();
    sig.quantity = ReadQuantity(s.At("quantity"));
    if (!seen.insert(sig.quantity).second)
      s.At("quantity").Fail(fmt::format("{} is measured twice in this run", ToString(sig.quantity)));
    sig.column = s.At("column").String();
    // Every sample for now; ReadIdentify keeps those in the window.
    sig.t = t;
    sig.value = TraceColumn(s, table, "column", sig.column, ValueFactor(s, SignalKind(sig.quantity)));
    sig.lines = table.lines;
    sig.weight = Weight(s);
    if (auto sc = s.Find("scale")) sig.scale = sc->PositiveQuantity(SignalKind(sig.quantity));
    run.signals.push_back(std::move(sig));
  }

  const auto flow = node.Find("flow");
  const auto loads = node.Find("measured_loads");
  if ((flow || loads) && !problem.aerodynamics)
    (flow ? *flow : *loads).Fail("a run's forcing replaces the problem's aerodynamics histories: "
                                 "the problem needs an aerodynamics block");
  if (flow) flow->ExpectObject({"q", "V", "alpha_p", "x_o", "z_o"});
  if (loads) loads->ExpectObject({"N_T1", "M_T1"});
  run.q = Override(flow, "q", QK::kStress, base);
  run.V = Override(flow, "V", QK::kVelocity, base);
  run.alpha_p = Override(flow, "alpha_p", QK::kAngle, base);
  run.x_o = Override(flow, "x_o", QK::kLength, base);
  run.z_o = Override(flow, "z_o", QK::kLength, base);
  run.measured_normal = Override(loads, "N_T1", QK::kForce, base);
  run.measured_moment = Override(loads, "M_T1", QK::kMoment, base);
  if (run.measured_moment && !run.measured_normal && !problem.aerodynamics->measured_normal)
    loads->At("M_T1").Fail("a measured M_T1 needs a measured N_T1 (here or in the aerodynamics)");
  if (auto e = node.Find("t_end")) {
    run.t_end_s = e->Quantity(QK::kTime);
    if (!(run.t_end_s > problem.simulation->t_start_s)) e->Fail("the run must end after the simulation starts");
  }
  return run;
}

const KindInfo& ReadParameterKind(const JsonNode& kn) {
  const std::string kind = kn.String();
  for (const KindInfo& k : kKinds)
    if (kind == ToString(k.kind)) return k;
  std::string valid;
  for (const KindInfo& k : kKinds) valid += fmt::format("{}\"{}\"", valid.empty() ? "" : ", ", ToString(k.kind));
  kn.Fail(fmt::format("unknown parameter '{}' (valid: {})", EchoInput(kind), valid));
}

// Friction at a joint: on the lumps of the lumping segments that hold the
// joint's station (both, when it is a segment boundary).
void ReadFrictionJoint(const JsonNode& node, const JsonNode& kn, const Problem& problem,
                       const std::vector<Lump>& lumps, IdentifyParameter& p) {
  if (problem.joints.empty()) kn.Fail(fmt::format("{} at a joint needs a joint in /sting/joints", kn.String()));
  p.joint = static_cast<int>(node.At("joint").Integer(0, static_cast<long>(problem.joints.size()) - 1));
  const double x = problem.joints[static_cast<std::size_t>(p.joint)].x_m;
  const auto& b = problem.lump_boundaries_m;
  const double tol = 1e-9 * std::max(1.0, problem.Length());
  for (std::size_t seg = 0; seg + 1 < b.size(); ++seg)
    if (x >= b[seg] - tol && x <= b[seg + 1] + tol)
      for (std::size_t l = 0; l < lumps.size(); ++l)
        for (int sg : lumps[l].segments)
          if (sg == static_cast<int>(seg) &&
              std::find(p.lumps.begin(), p.lumps.end(), static_cast<int>(l)) == p.lumps.end())
            p.lumps.push_back(static_cast<int>(l));
  if (p.lumps.empty())
    node.At("joint").Fail("no lump of the sting holds this joint (a massless sting has no segments)");
  std::sort(p.lumps.begin(), p.lumps.end());
}

// The run a time shift or an offset belongs to (the only run by default),
// and an offset's signal with its quantity kind.
void ReadParameterRun(const JsonNode& node, const JsonNode& kn, const IdentifySettings& s, IdentifyParameter& p,
                      QK& quantity, std::string& suffix) {
  if (s.runs.empty()) kn.Fail(fmt::format("{} needs a measured run", kn.String()));
  if (s.runs.size() == 1 && !node.Has("run"))
    p.run = 0;
  else
    p.run = static_cast<int>(node.At("run").Integer(0, static_cast<long>(s.runs.size()) - 1));
  suffix = fmt::format("[run {}]", p.run);
  if (p.kind != IdentifyKind::kOffset) return;
  const IdentifyRun& run = s.runs[static_cast<std::size_t>(p.run)];
  const JsonNode sn = node.At("signal");
  const TraceQuantity q = ReadQuantity(sn);
  for (std::size_t k = 0; k < run.signals.size(); ++k)
    if (run.signals[k].quantity == q) p.signal = static_cast<int>(k);
  if (p.signal < 0) sn.Fail(fmt::format("{} is not a signal of {}", ToString(q), run.name));
  quantity = SignalKind(q);
  suffix = fmt::format("[run {} {}]", p.run, ToString(q));
}

// The search bounds and start, with each kind's admissible range.
void ReadParameterBounds(const JsonNode& node, QK quantity, IdentifyParameter& p) {
  const std::string kind = ToString(p.kind);
  const JsonNode lo = node.At("min"), hi = node.At("max");
  p.lower = lo.Quantity(quantity);
  p.upper = hi.Quantity(quantity);
  if (!(p.upper > p.lower))
    hi.Fail(fmt::format("max {} must exceed min {}", hi.Describe(p.upper, quantity),
                        lo.Describe(p.lower, quantity)));
  switch (p.kind) {
    case IdentifyKind::kFcof:
    case IdentifyKind::kFcom:
      if (p.lower < 0.0 || p.upper > 10.0) node.Fail(fmt::format("{} must lie in [0, 10]", kind));
      break;
    case IdentifyKind::kViscousRatio:
      if (p.lower < 0.0 || p.upper >= 1.0) node.Fail("a damping ratio must lie in [0, 1)");
      break;
    case IdentifyKind::kCoulombForce:
    case IdentifyKind::kCoulombMoment:
    case IdentifyKind::kRayleighMass:
    case IdentifyKind::kRayleighStiffness:
      if (p.lower < 0.0) lo.Fail(fmt::format("{} must not be negative", kind));
      break;
    case IdentifyKind::kStiffnessScale:
      if (!(p.lower > 0.0) || p.upper > 100.0) node.Fail("a stiffness scale must lie in (0, 100]");
      break;
    case IdentifyKind::kJointKTheta:
    case IdentifyKind::kJointKz:
      if (!(p.lower > 0.0)) lo.Fail("a spring's stiffness must be positive (searched in log k)");
      break;
    case IdentifyKind::kTimeShift:
    case IdentifyKind::kOffset:
      break;
  }
  if (!std::isfinite(p.lower) || !std::isfinite(p.upper)) node.Fail("the bounds must be finite");
  if (auto st = node.Find("start")) {
    p.start = st->Quantity(quantity);
    if (*p.start < p.lower || *p.start > p.upper)
      st->Fail(fmt::format("the start {} is outside [{}, {}]", st->Describe(*p.start, quantity),
                           lo.Describe(p.lower, quantity), hi.Describe(p.upper, quantity)));
  }
}

IdentifyParameter ReadParameter(const JsonNode& node, const IdentifySettings& s,
                                const Problem& problem, const std::vector<Lump>& lumps) {
  node.ExpectObject({"parameter", "name", "min", "max", "start", "lump", "joint", "run", "signal"});
  IdentifyParameter p;
  p.pointer = node.pointer();
  const JsonNode kn = node.At("parameter");
  const KindInfo& info = ReadParameterKind(kn);
  const std::string kind = kn.String();
  p.kind = info.kind;
  QK quantity = info.quantity;
  const bool per_lump = p.kind == IdentifyKind::kFcof || p.kind == IdentifyKind::kFcom ||
                        p.kind == IdentifyKind::kCoulombForce || p.kind == IdentifyKind::kCoulombMoment;
  const bool per_joint = p.kind == IdentifyKind::kJointKTheta || p.kind == IdentifyKind::kJointKz;
  const bool per_run = p.kind == IdentifyKind::kTimeShift || p.kind == IdentifyKind::kOffset;
  auto forbid = [&](const char* key, bool allowed) {
    if (!allowed && node.Has(key)) node.At(key).Fail(fmt::format("'{}' does not apply to {}", EchoInput(key), EchoInput(kind)));
  };
  forbid("lump", per_lump);
  forbid("joint", per_joint || per_lump);
  if (node.Has("lump") && node.Has("joint")) node.At("joint").Fail("give a lump or a joint, not both");
  forbid("run", per_run);
  forbid("signal", p.kind == IdentifyKind::kOffset);
  std::string suffix;
  if (auto l = node.Find("lump")) {
    p.lump = static_cast<int>(l->Integer(1, static_cast<long>(lumps.size()))) - 1;
    p.lumps = {p.lump};
    suffix = fmt::format("[lump {}]", p.lump + 1);
  }
  if (per_lump && node.Has("joint")) {
    ReadFrictionJoint(node, kn, problem, lumps, p);
    suffix = fmt::format("[joint {}]", p.joint);
  }
  if (per_joint) {
    if (problem.joints.empty()) kn.Fail(fmt::format("{} needs a joint in /sting/joints", kind));
    p.joint = static_cast<int>(node.At("joint").Integer(0, static_cast<long>(problem.joints.size()) - 1));
    suffix = fmt::format("[joint {}]", p.joint);
    p.log_scale = true;
  }
  if (per_run) ReadParameterRun(node, kn, s, p, quantity, suffix);
  if ((IsDamping(p.kind) || p.kind == IdentifyKind::kTimeShift) && s.runs.empty())
    kn.Fail(fmt::format("{} acts on the transient only: give a measured run", kind));
  if (IsStiffness(p.kind) && s.runs.empty() && s.calibration.empty() && s.frequencies.empty())
    kn.Fail("a stiffness parameter needs a run, a calibration point or a frequency");
  p.name = node.Has("name") ? node.At("name").String() : kind + suffix;
  if (p.name.empty()) node.At("name").Fail("a parameter name must not be empty");
  ReadParameterBounds(node, quantity, p);
  return p;
}

void ReadRuns(const JsonNode& node, const Problem& problem, IdentifySettings& s) {
  auto runs = node.Find("runs");
  if (!runs) return;
  if (!problem.simulation) runs->Fail("a measured run is simulated: the problem needs a simulation block");
  const std::string base = std::filesystem::path(node.file()).parent_path().string();
  const auto e = runs->Elements(true);
  if (e.size() > 100) runs->Fail(fmt::format("{} runs: at most 100", e.size()));
  std::set<std::string> names;
  for (std::size_t i = 0; i < e.size(); ++i) {
    s.runs.push_back(ReadRun(e[i], i, problem, base));
    if (!names.insert(s.runs.back().name).second)
      e[i].Fail(fmt::format("a second run named '{}'", EchoInput(s.runs.back().name)));
  }
}

void ReadCalibration(const JsonNode& node, const Problem& problem, IdentifySettings& s) {
  auto cal = node.Find("calibration");
  if (!cal) return;
  const double L = problem.Length();
  for (const JsonNode& c : cal->Elements(true)) {
    c.ExpectObject({"x", "fz", "my", "deflection", "rotation", "weight", "tolerance"});
    CalibrationPoint p;
    p.pointer = c.pointer();
    p.x_m = c.Has("x") ? c.At("x").Quantity(QK::kLength) : 0.0;
    if (p.x_m >= L * (1 - 1e-12) || p.x_m < -1000.0)
      c.At("x").Fail(fmt::format("the station must lie ahead of the root ({})", c.Describe(L, QK::kLength)));
    if (auto f = c.Find("fz")) p.fz_N = f->Quantity(QK::kForce);
    if (auto m = c.Find("my")) p.my_Nm = m->Quantity(QK::kMoment);
    if (p.fz_N == 0.0 && p.my_Nm == 0.0) c.Fail("a calibration point needs a load (fz or my)");
    if (auto d = c.Find("deflection")) p.deflection_m = d->Quantity(QK::kLength);
    if (auto r = c.Find("rotation")) p.rotation_rad = r->Quantity(QK::kAngle);
    if (!p.deflection_m && !p.rotation_rad) c.Fail("give the measured deflection or rotation");
    for (auto [v, key] : {std::pair{p.deflection_m, "deflection"}, std::pair{p.rotation_rad, "rotation"}})
      if (v && *v == 0.0)
        c.At(key).Fail("a measured zero cannot be compared relatively (give the load that moves it)");
    p.weight = Weight(c);
    p.tolerance = Tolerance(c);
    s.calibration.push_back(p);
  }
}

void ReadFrequencies(const JsonNode& node, const Problem& problem, std::size_t lumps, IdentifySettings& s) {
  auto fr = node.Find("frequencies");
  if (!fr) return;
  int available_modes = -1;
  for (const JsonNode& f : fr->Elements(true)) {
    f.ExpectObject({"mode", "value", "weight", "tolerance"});
    MeasuredFrequency m;
    m.pointer = f.pointer();
    m.mode = f.Has("mode") ? static_cast<int>(f.At("mode").Integer(1, 2 * static_cast<long>(lumps))) : 1;
    if (available_modes < 0) {
      const BeamModel model(problem);
      available_modes =
          static_cast<int>(LumpedModes(problem, model, 2 * static_cast<int>(lumps)).frequencies_Hz.size());
    }
    if (m.mode > available_modes)
      (f.Has("mode") ? f.At("mode") : f)
          .Fail(fmt::format("the lumped system has {} modes with mass (massless directions have none)",
                            available_modes));
    m.hz = f.At("value").PositiveQuantity(QK::kFrequency);
    m.weight = Weight(f);
    m.tolerance = Tolerance(f);
    s.frequencies.push_back(m);
  }
}

// One form of friction per kind of DOF (the simulation refuses both).
void CheckFrictionForms(const std::vector<JsonNode>& pe, const Problem& problem, const IdentifySettings& s) {
  if (!problem.simulation) return;
  const DampingSettings& d = problem.simulation->damping;
  auto fitted = [&](IdentifyKind k) {
    for (std::size_t i = 0; i < s.parameters.size(); ++i)
      if (s.parameters[i].kind == k) return static_cast<int>(i);
    return -1;
  };
  const struct {
    IdentifyKind a, b;
    bool a_set, b_set;
  } pairs[] = {{IdentifyKind::kFcof, IdentifyKind::kCoulombForce, d.fcof.Any(), d.coulomb_force.Any()},
               {IdentifyKind::kFcom, IdentifyKind::kCoulombMoment, d.fcom.Any(), d.coulomb_moment.Any()}};
  for (const auto& pr : pairs) {
    const int ia = fitted(pr.a), ib = fitted(pr.b);
    if (ia >= 0 && ib >= 0)
      pe[static_cast<std::size_t>(std::max(ia, ib))].Fail(fmt::format(
          "{} and {} are two forms of friction on the same DOFs: fit one", ToString(pr.a), ToString(pr.b)));
    if ((ia >= 0 && pr.b_set) || (ib >= 0 && pr.a_set)) {
      const IdentifyKind fit = ia >= 0 ? pr.a : pr.b, other = ia >= 0 ? pr.b : pr.a;
      pe[static_cast<std::size_t>(std::max(ia, ib))].Fail(fmt::format(
          "{} is fitted while the simulation's damping has {}, a second form of friction on the same "
          "DOFs: set it to 0 there",
          ToString(fit), ToString(other)));
    }
  }
}

void ReadParameters(const JsonNode& params, const Problem& problem, const std::vector<Lump>& lumps,
                    IdentifySettings& s) {
  const auto pe = params.Elements(true);
  if (pe.size() > 50) params.Fail(fmt::format("{} parameters: at most 50", pe.size()));
  std::set<std::string> names;
  std::set<std::tuple<int, int, int, int, int>> targets;
  for (const JsonNode& e : pe) {
    IdentifyParameter p = ReadParameter(e, s, problem, lumps);
    if (!names.insert(p.name).second) e.Fail(fmt::format("a second parameter named '{}'", EchoInput(p.name)));
    if (!targets.insert({static_cast<int>(p.kind), p.lump, p.joint, p.run, p.signal}).second)
      e.Fail(fmt::format("{} is already a parameter", p.name));
    s.parameters.push_back(std::move(p));
  }
  // Two values of one law on one lump would fight.
  for (std::size_t a = 0; a < s.parameters.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) {
      const IdentifyParameter &p = s.parameters[a], &q = s.parameters[b];
      if (p.kind != q.kind || !IsDamping(p.kind)) continue;
      bool overlap = p.lumps.empty() || q.lumps.empty();
      for (int l : p.lumps) overlap |= std::find(q.lumps.begin(), q.lumps.end(), l) != q.lumps.end();
      if (overlap) pe[a].Fail(fmt::format("{} and {} act on the same lump", q.name, p.name));
    }
  CheckFrictionForms(pe, problem, s);
}

// A signal's samples inside the window, with its scale (the standard
// deviation there unless given).
TraceSignal WindowedSignal(const TraceSignal& sig, const IdentifyRun& run, const JsonNode& rn,
                           const std::string& file) {
  TraceSignal kept = sig;
  kept.t.clear();
  kept.value.clear();
  kept.lines.clear();
  for (std::size_t i = 0; i < sig.t.size(); ++i)
    if (sig.t[i] >= run.window.first - 1e-12 && sig.t[i] <= run.window.second + 1e-12) {
      kept.t.push_back(sig.t[i]);
      kept.value.push_back(sig.value[i]);
      kept.lines.push_back(sig.lines[i]);
    }
  if (kept.t.size() < 2)
    (rn.Has("window") ? rn.At("window") : rn.At("file"))
        .Fail(fmt::format("the window holds {} sample of {}: at least two are needed", kept.t.size(), run.file));
  if (kept.scale == 0.0) {
    double mean = 0.0, largest = 0.0;
    for (double v : kept.value) {
      mean += v;
      largest = std::max(largest, std::fabs(v));
    }
    mean /= static_cast<double>(kept.value.size());
    double ss = 0.0;
    for (double v : kept.value) ss += (v - mean) * (v - mean);
    kept.scale = std::sqrt(ss / static_cast<double>(kept.value.size()));
    if (!(kept.scale > 1e-12 * largest) || kept.scale == 0.0)
      throw InputError(file, kept.pointer,
                       fmt::format("the measured {} is constant in the window: give its scale",
                                   ToString(kept.quantity)));
  }
  return kept;
}

// Each run's window in model time (trace time plus the shift) lies inside
// the simulation, which runs far enough for the largest shift.
void FitRunWindows(const JsonNode& node, const Problem& problem, IdentifySettings& s) {
  const double t0 = problem.simulation ? problem.simulation->t_start_s : 0.0;
  for (std::size_t r = 0; r < s.runs.size(); ++r) {
    IdentifyRun& run = s.runs[r];
    const JsonNode rn = node.At("runs").Elements()[r];
    double shift_lo = 0.0, shift_hi = 0.0;
    for (const IdentifyParameter& p : s.parameters)
      if (p.kind == IdentifyKind::kTimeShift && p.run == static_cast<int>(r)) {
        shift_lo = p.lower;
        shift_hi = p.upper;
      }
    if (!rn.Has("window")) {
      run.window.first = std::max(run.window.first, t0 - shift_lo);
      if (!(run.window.second > run.window.first))
        rn.At("file").Fail(fmt::format("{} ends ({} s) before the simulation starts ({} s)", run.file,
                                       run.window.second, t0 - shift_lo));
    } else if (run.window.first + shift_lo < t0 - 1e-12) {
      rn.At("window").Fail(fmt::format("the window's start {} s shifted by {} s falls before the "
                                       "simulation starts ({} s)", run.window.first, shift_lo, t0));
    }
    const double rate = problem.simulation->output_rate_Hz;
    const double need = run.window.second + shift_hi + 1.0 / rate;  // the last output reaches it
    if (run.t_end_s == 0.0) {
      run.t_end_s = need + 1.0 / rate;
    } else if (run.t_end_s < need) {
      rn.At("t_end").Fail(fmt::format("the run must reach {} s (the window's end plus the largest "
                                      "time shift and one output interval)", need));
    }
    if ((run.t_end_s - t0) * rate > 2e6) rn.Fail("more than 2e6 output samples");
    for (TraceSignal& sig : run.signals) sig = WindowedSignal(sig, run, rn, node.file());
  }
}

void ReadFit(const JsonNode& node, IdentifySettings& s) {
  auto fit = node.Find("fit");
  if (!fit) return;
  fit->ExpectObject({"algorithm", "starts", "seed", "tolerance", "max_evaluations", "staged", "threads"});
  if (auto a = fit->Find("algorithm")) {
    s.algorithm = a->String();
    if (std::none_of(std::begin(kIdentifyAlgorithms), std::end(kIdentifyAlgorithms),
                     [&](const char* n) { return s.algorithm == n; }))
      a->Fail(fmt::format("unknown algorithm '{}' (valid: LN_BOBYQA, LN_NELDERMEAD, LN_COBYLA, "
                          "LN_SBPLX)", s.algorithm));
  }
  if (auto v = fit->Find("starts")) s.starts = static_cast<int>(v->Integer(1, 1000));
  if (auto v = fit->Find("seed")) s.seed = static_cast<unsigned>(v->Integer(0, 4294967295L));
  if (auto v = fit->Find("tolerance")) {
    s.tolerance = v->Number();
    if (!(s.tolerance > 0.0 && s.tolerance < 0.1)) v->Fail("the tolerance must lie in (0, 0.1)");
  }
  if (auto v = fit->Find("max_evaluations")) s.max_evaluations = static_cast<int>(v->Integer(1, 10000000));
  if (auto v = fit->Find("threads")) s.threads = static_cast<int>(v->Integer(0, 256));
  if (auto v = fit->Find("staged")) {
    s.staged = v->Bool();
    if (s.staged) {
      const bool stiff = std::any_of(s.parameters.begin(), s.parameters.end(),
                                     [](const IdentifyParameter& p) { return IsStiffness(p.kind); });
      if (!stiff || (s.calibration.empty() && s.frequencies.empty()))
        v->Fail("a staged fit first fits stiffness parameters to calibration points or "
                "frequencies: give both");
      if (s.runs.empty()) v->Fail("a staged fit then fits the rest to the runs: give a run");
    }
  }
}

void ReadCompareLaws(const JsonNode& node, IdentifySettings& s) {
  auto laws = node.Find("compare_laws");
  if (!laws) return;
  s.compare_laws.clear();
  if (laws->value().is_boolean()) {
    if (laws->Bool()) s.compare_laws = {DampingLaw::kCoulombLike, DampingLaw::kCoulomb, DampingLaw::kViscous};
    return;
  }
  for (const JsonNode& l : laws->Elements()) {
    const DampingLaw law = l.Choice(kDampingLawNames, "damping law");
    if (std::find(s.compare_laws.begin(), s.compare_laws.end(), law) != s.compare_laws.end())
      l.Fail(fmt::format("{} is listed twice", l.String()));
    s.compare_laws.push_back(law);
  }
}

}  // namespace

IdentifySettings ReadIdentify(const JsonNode& node, const Problem& problem) {
  node.ExpectObject({"runs", "calibration", "frequencies", "parameters", "fit", "compare_laws"});
  IdentifySettings s;
  s.pointer = node.pointer();
  const std::vector<Lump> lump_list = BuildLumps(problem, BeamModel(problem));
  ReadRuns(node, problem, s);
  ReadCalibration(node, problem, s);
  ReadFrequencies(node, problem, lump_list.size(), s);
  if (s.runs.empty() && s.calibration.empty() && s.frequencies.empty())
    node.Fail("nothing to fit to: give runs, calibration points or frequencies");
  const JsonNode params = node.At("parameters");
  ReadParameters(params, problem, lump_list, s);
  FitRunWindows(node, problem, s);

  // A calibration point gives a residual for each of its deflection and
  // rotation.
  std::size_t rows = s.frequencies.size();
  for (const CalibrationPoint& c : s.calibration)
    rows += static_cast<std::size_t>(c.deflection_m.has_value()) + c.rotation_rad.has_value();
  for (const IdentifyRun& run : s.runs)
    for (const TraceSignal& sig : run.signals) rows += sig.t.size();
  if (rows <= s.parameters.size())
    params.Fail(fmt::format("{} parameters from {} measured values: fewer data than unknowns",
                            s.parameters.size(), rows));
  ReadFit(node, s);
  ReadCompareLaws(node, s);
  if (s.runs.empty()) s.compare_laws.clear();
  return s;
}

}  // namespace sting
