#include "sting/io/aero_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>

#include "sting/core/errors.h"
#include "sting/io/csv_reader.h"

namespace sting {
namespace {

using QK = QuantityKind;

// The factor to SI of the plain numbers of a history: the file's unit of the
// kind, or the history's own "unit" (dimension-checked).
}  // namespace

double ValueFactor(const JsonNode& node, QK kind, const char* key) {
  if (auto u = node.Find(key)) {
    const std::string text = u->String();
    ParsedUnit unit;
    try {
      unit = ParseUnit(text);
    } catch (const std::invalid_argument& e) {
      u->Fail(e.what());
    }
    if (!(unit.dimension == DimensionOf(kind)))
      u->Fail(fmt::format("'{}' is not a unit of {} (e.g. '{}')", EchoInput(text), KindName(kind),
                          SystemUnit(node.units(), kind).label));
    return unit.to_si;
  }
  return SystemUnit(node.units(), kind).to_si;
}

namespace {

std::vector<double> Numbers(const JsonNode& node, double factor, bool non_empty = true) {
  const auto elements = node.Elements(non_empty);
  if (elements.size() > kMaxTablePoints)
    node.Fail(fmt::format("{} values: at most {} are accepted", elements.size(),
                          kMaxTablePoints));
  std::vector<double> out;
  out.reserve(elements.size());
  for (const auto& e : elements) {
    const double v = e.Number() * factor;
    if (!std::isfinite(v)) e.Fail("the value overflows");
    out.push_back(v);
  }
  return out;
}

Interpolation ReadInterpolation(const JsonNode& node) {
  if (auto i = node.Find("interpolation")) {
    const std::string s = i->String();
    if (s == "linear") return Interpolation::kLinear;
    if (s == "monotone_cubic") return Interpolation::kMonotoneCubic;
    i->Fail(fmt::format("unknown interpolation '{}' (valid: \"linear\", \"monotone_cubic\")", EchoInput(s)));
  }
  return Interpolation::kLinear;
}

// Times must increase strictly; the message names the first offender.
void CheckIncreasing(const JsonNode& array, const std::vector<double>& t) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      array.Elements()[i].Fail(fmt::format(
          "values must increase strictly: {} follows {}", t[i], t[i - 1]));
}

}  // namespace

CsvTable ReadTrace(const JsonNode& file_node, const std::string& base_dir) {
  std::filesystem::path path(file_node.String());
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    file_node.Fail(fmt::format("cannot open the trace '{}'", EchoInput(path.string(), 200)));
  try {
    return ReadCsvFile(path.string());
  } catch (const InputError& e) {
    throw InputError(e.file(), e.pointer(),
                     fmt::format("{} (the trace named at {} in {})", e.message(),
                                 file_node.pointer(), file_node.file()));
  }
}

std::vector<double> TraceColumn(const JsonNode& node, const CsvTable& table,
                                const char* key, const std::string& fallback,
                                double factor) {
  std::string name = fallback;
  std::optional<JsonNode> n = node.Find(key);
  if (n) name = n->String();
  std::size_t index = 0;
  try {
    index = table.Column(name);
  } catch (const std::invalid_argument& e) {
    (n ? *n : node).Fail(e.what());
  }
  std::vector<double> v = table.columns[index];
  for (double& x : v) x *= factor;
  return v;
}

void CheckTraceTimes(const JsonNode& node, const CsvTable& table,
                     const std::vector<double>& t) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(table.file, fmt::format("line {}", table.lines[i]),
                       fmt::format("times must increase strictly: {} s follows {} s "
                                   "(the trace named at {} in {})",
                                   t[i], t[i - 1], node.pointer(), node.file()));
}

TimeHistory ReadHistory(const JsonNode& node, QK kind, const std::string& base_dir) {
  if (node.value().is_number() || node.value().is_string())
    return TimeHistory::Constant(node.Quantity(kind));
  if (!node.value().is_object())
    node.Fail("expected a number, a string with a unit, or a history object "
              "with a \"type\"");
  const std::string type = node.At("type").String();
  try {
    if (type == "constant") {
      node.ExpectObject({"type", "value"});
      return TimeHistory::Constant(node.At("value").Quantity(kind));
    }
    if (type == "table") {
      node.ExpectObject({"type", "t", "values", "unit", "time_unit", "interpolation"});
      const JsonNode tn = node.At("t"), vn = node.At("values");
      const auto t = Numbers(tn, ValueFactor(node, QK::kTime, "time_unit"));
      const auto v = Numbers(vn, ValueFactor(node, kind));
      if (t.size() != v.size())
        vn.Fail(fmt::format("{} values for {} times", v.size(), t.size()));
      if (t.size() < 2) tn.Fail("a table needs at least two points");
      CheckIncreasing(tn, t);
      return TimeHistory::Table(t, v, ReadInterpolation(node));
    }
    if (type == "csv" || type == "fourier_fit") {
      if (type == "csv")
        node.ExpectObject({"type", "file", "time_column", "value_column", "unit",
                           "time_unit", "interpolation"});
      else
        node.ExpectObject({"type", "file", "time_column", "value_column", "unit",
                           "time_unit", "terms", "period"});
      const CsvTable table = ReadTrace(node.At("file"), base_dir);
      if (table.names.size() < 2)
        node.At("file").Fail(fmt::format("{} has one column: a trace needs a time "
                                         "and a value column", table.file));
      const auto t = TraceColumn(node, table, "time_column", table.names[0],
                                 ValueFactor(node, QK::kTime, "time_unit"));
      const auto v = TraceColumn(node, table, "value_column", table.names[1],
                                 ValueFactor(node, kind));
      if (t.size() < 2)
        node.At("file").Fail(fmt::format("{} has {} data row: a trace needs at least two",
                                         table.file, t.size()));
      CheckTraceTimes(node, table, t);
      if (type == "csv") return TimeHistory::Table(t, v, ReadInterpolation(node));
      const JsonNode terms_node = node.At("terms");
      const long terms = terms_node.Integer(0, kMaxFourierTerms);
      double period = 2.0 * (t.back() - t.front());
      if (auto p = node.Find("period")) period = p->PositiveQuantity(QK::kTime);
      try {
        return FitFourier(t, v, static_cast<int>(terms), period);
      } catch (const std::invalid_argument& e) {
        terms_node.Fail(e.what());
      }
    }
    if (type == "fourier") {
      node.ExpectObject({"type", "a0", "a", "b", "period", "unit"});
      const double f = ValueFactor(node, kind);
      const double a0 = node.Has("a0") ? node.At("a0").Number() * f : 0.0;
      const JsonNode an = node.At("a"), bn = node.At("b");
      auto a = Numbers(an, f, false), b = Numbers(bn, f, false);
      if (a.size() != b.size())
        bn.Fail(fmt::format("{} sine terms for {} cosine terms", b.size(), a.size()));
      if (static_cast<long>(a.size()) > kMaxFourierTerms)
        an.Fail(fmt::format("at most {} terms", kMaxFourierTerms));
      return TimeHistory::Fourier(a0, a, b, node.At("period").PositiveQuantity(QK::kTime));
    }
    if (type == "polynomial") {
      node.ExpectObject({"type", "coefficients", "t0", "unit"});
      // c_k is in (unit)/s^k.
      auto c = Numbers(node.At("coefficients"), ValueFactor(node, kind));
      if (c.size() > 30) node.At("coefficients").Fail("at most 30 coefficients");
      const double t0 = node.Has("t0") ? node.At("t0").Quantity(QK::kTime) : 0.0;
      return TimeHistory::Polynomial(c, t0);
    }
    if (type == "step") {
      node.ExpectObject({"type", "before", "after", "t"});
      return TimeHistory::Step(node.Has("before") ? node.At("before").Quantity(kind) : 0.0,
                               node.At("after").Quantity(kind),
                               node.At("t").Quantity(QK::kTime));
    }
    if (type == "ramp") {
      node.ExpectObject({"type", "from", "to", "t_start", "t_end"});
      const double t0 = node.At("t_start").Quantity(QK::kTime);
      const JsonNode end = node.At("t_end");
      const double t1 = end.Quantity(QK::kTime);
      if (!(t1 > t0))
        end.Fail(fmt::format("the ramp must end after it starts ({} s)", t0));
      return TimeHistory::Ramp(node.Has("from") ? node.At("from").Quantity(kind) : 0.0,
                               node.At("to").Quantity(kind), t0, t1);
    }
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
  node.At("type").Fail(fmt::format(
      "unknown history type '{}' (valid: constant, table, csv, fourier, fourier_fit, "
      "polynomial, step, ramp)",
      type));
}

namespace {

CoefficientCurve ReadCurve(const JsonNode& body, const char* slope_key,
                           const char* table_key) {
  CoefficientCurve c;
  if (body.Has(slope_key) && body.Has(table_key))
    body.At(table_key).Fail(fmt::format("give either {} or {}, not both", slope_key, table_key));
  if (auto s = body.Find(slope_key)) c.slope_per_rad = s->Quantity(QK::kPerAngle);
  if (auto t = body.Find(table_key)) {
    t->ExpectObject({"alpha", "values", "interpolation"});
    const JsonNode an = t->At("alpha"), vn = t->At("values");
    c.alpha_rad = Numbers(an, SystemUnit(t->units(), QK::kAngle).to_si);
    c.value = Numbers(vn, 1.0);
    if (c.alpha_rad.size() != c.value.size())
      vn.Fail(fmt::format("{} values for {} angles", c.value.size(), c.alpha_rad.size()));
    if (c.alpha_rad.size() < 2) an.Fail("a coefficient table needs at least two angles");
    CheckIncreasing(an, c.alpha_rad);
    c.interpolation = ReadInterpolation(*t);
    c.pointer = t->pointer();
  }
  return c;
}

AeroBody ReadBody(const JsonNode& node, const Problem& problem) {
  node.ExpectObject({"mass", "S", "d", "CN_alpha", "CN", "Cm_alpha", "Cm",
                     "CN_alphadot", "CN_q", "Cm_alphadot", "Cm_q", "CA"});
  AeroBody b;
  b.pointer = node.pointer();
  const JsonNode mass = node.At("mass");
  b.mass = mass.String();
  const auto it = std::find_if(problem.masses.begin(), problem.masses.end(),
                               [&](const Mass& m) { return m.name == b.mass; });
  if (it == problem.masses.end()) {
    std::string names;
    for (const auto& m : problem.masses) names += (names.empty() ? "" : ", ") + m.name;
    mass.Fail(fmt::format("no mass named '{}' (masses: {})", EchoInput(b.mass),
                          names.empty() ? "none" : names));
  }
  b.mass_index = static_cast<int>(it - problem.masses.begin());
  if (it->x_m >= problem.Length() * (1 - 1e-12))
    mass.Fail(fmt::format("mass '{}' stands at the root, where the sting does not move",
                          b.mass));
  b.area_m2 = node.At("S").PositiveQuantity(QK::kArea);
  if (!node.Has("CN_alpha") && !node.Has("CN"))
    node.Fail("give the normal force as CN_alpha (per rad) or a CN table");
  b.normal = ReadCurve(node, "CN_alpha", "CN");
  b.pitching = ReadCurve(node, "Cm_alpha", "Cm");
  auto number = [&](const char* key, double* out) {
    if (auto n = node.Find(key)) *out = n->Quantity(QK::kPerAngle);
  };
  number("CN_alphadot", &b.CN_alphadot);
  number("CN_q", &b.CN_q);
  number("Cm_alphadot", &b.Cm_alphadot);
  number("Cm_q", &b.Cm_q);
  if (auto ca = node.Find("CA")) b.CA = ca->Number();
  const bool needs_d = b.pitching.IsTable() || b.pitching.slope_per_rad != 0.0 ||
                       b.CN_alphadot != 0.0 || b.CN_q != 0.0 ||
                       b.Cm_alphadot != 0.0 || b.Cm_q != 0.0;
  if (auto d = node.Find("d"))
    b.length_m = d->PositiveQuantity(QK::kLength);
  else if (needs_d)
    node.Fail("the reference length d is needed for pitching moments and damping "
              "derivatives");
  return b;
}

StingAirloads ReadStingLoads(const JsonNode& node, const Problem& problem) {
  node.ExpectObject({"C", "estimate", "planform"});
  StingAirloads s;
  if (static_cast<int>(node.Has("C")) + static_cast<int>(node.Has("estimate")) +
          static_cast<int>(node.Has("planform")) != 1)
    node.Fail("give one of C (one value per lumping segment), estimate or planform");
  const std::size_t segments = problem.LumpSegmentCount();
  auto shielded_to = [&](const JsonNode& parent) {
    if (auto sh = parent.Find("shielded_to")) {
      s.shielded_to_m = sh->NonNegativeQuantity(QK::kLength);
      if (s.shielded_to_m >= problem.Length())
        sh->Fail("the whole sting would be shielded");
    }
  };
  if (auto c = node.Find("C")) {
    s.mode = StingAirloads::Mode::kGiven;
    s.given = Numbers(*c, 1.0);
    if (s.given.size() != segments)
      c->Fail(fmt::format("{} values for {} lumping segments", s.given.size(), segments));
    return s;
  }
  if (auto p = node.Find("planform")) {
    p->ExpectObject({"sum_C", "shielded_to", "cylinder_factor"});
    s.mode = StingAirloads::Mode::kPlanform;
    const JsonNode sum = p->At("sum_C");
    s.sum_C = sum.Number();
    if (!(s.sum_C > 0.0)) sum.Fail(fmt::format("sum_C must be positive, found {}", s.sum_C));
    if (auto f = p->Find("cylinder_factor")) {
      s.cylinder_factor = f->Number();
      if (!(s.cylinder_factor > 0.0))
        f->Fail(fmt::format("the cylinder factor C_N_cyl / C_N_1 must be positive, found {}",
                            s.cylinder_factor));
    }
    shielded_to(*p);
    if (segments == 0)
      p->Fail("a massless sting (0 lumping segments) has no sting lumps to carry the loads");
    return s;
  }
  const JsonNode e = node.At("estimate");
  e.ExpectObject({"model_planform_area", "alpha_ref", "cp_max", "shielded_to"});
  s.mode = StingAirloads::Mode::kEstimated;
  s.model_planform_m2 = e.At("model_planform_area").PositiveQuantity(QK::kArea);
  const JsonNode a = e.At("alpha_ref");
  s.alpha_ref_rad = a.Quantity(QK::kAngle);
  if (!(s.alpha_ref_rad > 0.0) || s.alpha_ref_rad >= std::numbers::pi / 2)
    a.Fail("the reference angle must lie between 0 and 90 deg");
  if (auto cp = e.Find("cp_max")) {
    s.cp_max = cp->Number();
    if (!(s.cp_max > 0.0 && s.cp_max <= 2.0))
      cp->Fail(fmt::format("Cp_max must lie in (0, 2], found {}", s.cp_max));
  }
  shielded_to(e);
  return s;
}

double HistoryMax(const JsonNode& q_node, const TimeHistory& q) {
  if (q.kind() == TimeHistory::Kind::kFourier || q.kind() == TimeHistory::Kind::kPolynomial)
    q_node.Fail("give q_max beside a fourier or polynomial q(t): its largest value "
                "depends on the run's length");
  // A table holds its ends; constant, step and ramp have two levels.
  return q.MaxOver(-1e300, 1e300);
}

}  // namespace

void CheckRunHistories(const JsonNode& aero_node, const Aerodynamics& a, double t0, double t1) {
  const JsonNode flow = aero_node.At("flow");
  auto sample = [&](const TimeHistory& h, const char* key, auto ok, const char* what) {
    if (h.kind() != TimeHistory::Kind::kFourier && h.kind() != TimeHistory::Kind::kPolynomial)
      return;
    for (int i = 0; i <= 4096; ++i) {
      const double t = t0 + (t1 - t0) * i / 4096.0;
      if (!ok(h.Value(t)))
        flow.At(key).Fail(fmt::format("{} at t = {:.6g} s, inside the run", what, t));
    }
  };
  sample(a.flow.q, "q", [](double v) { return v >= 0.0; }, "the dynamic pressure is negative");
  if (flow.Has("V"))
    sample(a.flow.V, "V", [](double v) { return v > 0.0; }, "the velocity is not positive");
  if (flow.Has("alpha_p"))
    sample(a.flow.alpha_p, "alpha_p",
           [](double v) { return std::fabs(v) < std::numbers::pi / 2; },
           "the sting pitch leaves (-90, 90) deg");
}

Aerodynamics ReadAerodynamics(const JsonNode& node, const Problem& problem) {
  node.ExpectObject({"flow", "q_max", "bodies", "sting_loads", "measured_loads", "plunge"});
  Aerodynamics a;
  if (auto pl = node.Find("plunge")) a.plunge = pl->Choice(kPlungeNames, "plunge form");
  const std::string base = std::filesystem::path(node.file()).parent_path().string();
  const JsonNode flow = node.At("flow");
  flow.ExpectObject({"q", "V", "alpha_p", "x_o", "z_o"});
  const JsonNode qn = flow.At("q");
  a.flow.q = ReadHistory(qn, QK::kStress, base);
  if (auto v = flow.Find("V")) a.flow.V = ReadHistory(*v, QK::kVelocity, base);
  if (auto v = flow.Find("alpha_p")) a.flow.alpha_p = ReadHistory(*v, QK::kAngle, base);
  if (auto v = flow.Find("x_o")) a.flow.x_o = ReadHistory(*v, QK::kLength, base);
  if (auto v = flow.Find("z_o")) a.flow.z_o = ReadHistory(*v, QK::kLength, base);
  // Levels of the bounded forms; Fourier and polynomial forms are sampled
  // over the run when the simulation block is read (CheckRunHistories).
  auto levels = [](const TimeHistory& h) {
    std::vector<double> v = h.values();
    if (h.kind() != TimeHistory::Kind::kTable) v = {h.Value(-1e300), h.Value(1e300)};
    return v;
  };
  auto sampled = [](const TimeHistory& h) {
    return h.kind() == TimeHistory::Kind::kFourier || h.kind() == TimeHistory::Kind::kPolynomial;
  };
  if (!sampled(a.flow.q))
    for (double v : levels(a.flow.q))
      if (v < 0.0) qn.Fail("the dynamic pressure must not be negative");
  if (auto ap = flow.Find("alpha_p"); ap && !sampled(a.flow.alpha_p))
    for (double v : levels(a.flow.alpha_p))
      if (!(std::fabs(v) < std::numbers::pi / 2))
        ap->Fail("the sting pitch must lie between -90 and 90 deg");
  if (flow.Has("V") && !sampled(a.flow.V))
    for (double v : levels(a.flow.V))
      if (!(v > 0.0)) flow.At("V").Fail("the velocity must be positive throughout");
  if (auto qm = node.Find("q_max")) {
    a.q_max_Pa = qm->PositiveQuantity(QK::kStress);
  } else {
    a.q_max_Pa = HistoryMax(qn, a.flow.q);
    if (!(a.q_max_Pa > 0.0)) qn.Fail("the dynamic pressure never rises above zero");
  }
  std::set<int> loaded;
  if (auto bodies = node.Find("bodies")) {
    for (const JsonNode& b : bodies->Elements()) {
      a.bodies.push_back(ReadBody(b, problem));
      if (!loaded.insert(a.bodies.back().mass_index).second)
        b.At("mass").Fail(fmt::format("mass '{}' already has a body", EchoInput(a.bodies.back().mass)));
    }
  }
  if (auto m = node.Find("measured_loads")) {
    m->ExpectObject({"N_T1", "M_T1"});
    if (auto n = m->Find("N_T1")) a.measured_normal = ReadHistory(*n, QK::kForce, base);
    if (auto n = m->Find("M_T1")) a.measured_moment = ReadHistory(*n, QK::kMoment, base);
  }
  if (auto s = node.Find("sting_loads")) {
    if (a.bodies.empty() && !a.measured_normal)
      s->Fail("sting loads scale with the model's normal force: give a body or a measured N_T1");
    a.sting = ReadStingLoads(*s, problem);
    if (a.bodies.empty() && a.sting.mode == StingAirloads::Mode::kEstimated)
      s->Fail("the estimate needs the model's C_N: give a body, or C per segment");
    if (a.sting.mode == StingAirloads::Mode::kEstimated) {
      const JsonNode ref = s->At("estimate").At("alpha_ref");
      const CoefficientCurve& cn = a.bodies.front().normal;
      const double alpha = a.sting.alpha_ref_rad;
      if (cn.IsTable() && (alpha < cn.alpha_rad.front() || alpha > cn.alpha_rad.back()))
        ref.Fail(fmt::format("{} lies outside the model's C_N table ({:.6g} to {:.6g} deg)",
                             ref.Describe(alpha, QK::kAngle),
                             cn.alpha_rad.front() * 180 / std::numbers::pi,
                             cn.alpha_rad.back() * 180 / std::numbers::pi));
      const double value = cn.IsTable() ? cn.Interpolant().Value(alpha) : cn.slope_per_rad * alpha;
      if (!(value > 0.0))
        ref.Fail(fmt::format("the model's C_N there is {:.6g}: the estimate needs it positive",
                             value));
    }
  }
  const bool dynamic_terms = std::any_of(a.bodies.begin(), a.bodies.end(), [](const AeroBody& b) {
    return b.CN_alphadot != 0.0 || b.CN_q != 0.0 || b.Cm_alphadot != 0.0 || b.Cm_q != 0.0;
  });
  if (dynamic_terms && !flow.Has("V"))
    flow.Fail("the damping derivatives need the velocity V(t)");
  return a;
}

}  // namespace sting
