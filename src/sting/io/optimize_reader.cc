#include "sting/io/optimize_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>
#include <cmath>
#include <set>
#include <utility>

#include "sting/core/errors.h"
#include "sting/io/problem_reader.h"
#include "sting/io/weibull_reader.h"

namespace sting {
namespace {

using QK = QuantityKind;


struct ObjectiveInfo {
  const char* name;
  ObjectiveKind kind;
  QK scale_kind;
};
constexpr ObjectiveInfo kObjectives[] = {
    {"tip_deflection", ObjectiveKind::kTipDeflection, QK::kLength},
    {"tip_rotation", ObjectiveKind::kTipRotation, QK::kAngle},
    {"frequency", ObjectiveKind::kFrequency, QK::kFrequency},
    {"mass", ObjectiveKind::kMass, QK::kMass},
    {"transient_peak", ObjectiveKind::kTransientPeak, QK::kAngle},
    {"settling_time", ObjectiveKind::kSettlingTime, QK::kTime},
};

constexpr const auto& kAlgorithms = kNloptAlgorithms;

template <typename Range>
std::string QuotedList(const Range& names) {
  std::string out;
  for (const auto& n : names) out += fmt::format("{}\"{}\"", out.empty() ? "" : ", ", n);
  return out;
}

std::string FieldList() {
  std::vector<std::string> names;
  for (const auto& [name, field] : kDesignFields) names.emplace_back(name);
  return QuotedList(names);
}

bool IsRadius(DesignField f) { return f != DesignField::kLength; }

// A (section, field) pair of the design.
struct Slot {
  int section = 0;
  DesignField field = DesignField::kRStart;
  friend bool operator==(const Slot&, const Slot&) = default;
};

std::string Describe(const Slot& s) {
  return fmt::format("section {}'s {}", s.section, ToString(s.field));
}

class Reader {
 public:
  Reader(const Problem& problem, const std::map<std::string, Material>& materials,
         const std::vector<std::string>& section_names)
      : problem_(problem), materials_(materials), names_(section_names) {}

  OptimizeSettings Read(const JsonNode& node) {
    node.ExpectObject({"variables", "links", "objective", "constraints", "materials", "solver"});
    ReadVariables(node.At("variables"));
    if (auto l = node.Find("links")) ReadLinks(*l);
    if (auto o = node.Find("objective"))
      ReadObjective(*o);
    else
      DefaultObjective(node);
    if (auto c = node.Find("constraints")) ReadConstraints(*c);
    if (auto m = node.Find("materials")) ReadMaterialChoices(*m);
    if (auto s = node.Find("solver")) ReadSolver(*s);
    if (out_.constraints.max_failure_probability)
      CheckFailureProbabilityMaterials(node.At("constraints").At("max_failure_probability"),
                                       problem_, out_);
    return std::move(out_);
  }

 private:
  int SectionIndex(const JsonNode& node) const {
    const int n = static_cast<int>(problem_.sections.size());
    if (node.value().is_number_integer() && node.value().get<long long>() >= n)
      node.Fail(fmt::format("there is no section {}: the sting has {} (0 to {})",
                            node.value().dump(), n, n - 1));
    if (node.value().is_number()) return static_cast<int>(node.Integer(0, n - 1));
    if (!node.value().is_string())
      node.Fail("expected a section index (0-based) or a section name");
    const std::string name = node.String();
    int found = -1;
    std::string named;
    for (int i = 0; i < static_cast<int>(names_.size()); ++i) {
      const std::string& candidate = names_[static_cast<std::size_t>(i)];
      if (candidate.empty()) continue;
      named += fmt::format("{}'{}'", named.empty() ? "" : ", ", EchoInput(candidate));
      if (candidate != name) continue;
      if (found >= 0)
        node.Fail(fmt::format("sections {} and {} are both named '{}': use the index", found,
                              i, name));
      found = i;
    }
    if (found < 0)
      node.Fail(named.empty()
                    ? fmt::format("no section is named '{}' (no section has a name)", EchoInput(name))
                    : fmt::format("no section is named '{}' (named: {})", EchoInput(name), named));
    return found;
  }

  static DesignField Field(const JsonNode& node) {
    const std::string text = node.String();
    if (auto f = DesignFieldFromString(text)) return *f;
    node.Fail(fmt::format("unknown field '{}' (valid: {})", EchoInput(text), FieldList()));
  }

  Slot ReadSlot(const JsonNode& node) const {
    return {SectionIndex(node.At("section")), Field(node.At("field"))};
  }

  // A length no sting has: over kMaxDimension_m.
  static double Plausible(const JsonNode& node, double v) {
    if (v > kMaxDimension_m)
      node.Fail(fmt::format("{} is implausibly large (at most {})", node.Describe(v, QK::kLength),
                            node.Describe(kMaxDimension_m, QK::kLength)));
    return v;
  }

  static double Bound(const JsonNode& node) { return Plausible(node, node.Quantity(QK::kLength)); }

  void ReadVariables(const JsonNode& node) {
    const auto entries = node.Elements(true);
    for (const JsonNode& e : entries) {
      e.ExpectObject({"section", "field", "min", "max"});
      const Slot slot = ReadSlot(e);
      const JsonNode lo = e.At("min"), hi = e.At("max");
      DesignVariable v;
      v.section = slot.section;
      v.field = slot.field;
      v.lower = Bound(lo);
      v.upper = Bound(hi);
      v.pointer = e.pointer();
      if (slot.field == DesignField::kRHole) {
        if (v.lower < 0.0)
          lo.Fail(fmt::format("the lower bound of a hole radius must not be negative, found {}",
                              lo.Describe(v.lower, QK::kLength)));
      } else if (!(v.lower > 0.0)) {
        lo.Fail(fmt::format("the lower bound of {} must be positive, found {}",
                            ToString(slot.field), lo.Describe(v.lower, QK::kLength)));
      } else if (v.lower < 1e-6) {
        // The reader's smallest section dimension: a design at the bound
        // must read back.
        lo.Fail(fmt::format("the lower bound of {} is implausibly small (at least {})",
                            ToString(slot.field), lo.Describe(1e-6, QK::kLength)));
      }
      if (!(v.upper > v.lower))
        hi.Fail(fmt::format("max {} is not above min {}", hi.Describe(v.upper, QK::kLength),
                            hi.Describe(v.lower, QK::kLength)));
      for (const DesignVariable& other : out_.variables)
        if (Slot{other.section, other.field} == slot)
          e.Fail(fmt::format("{} is already a variable ({})", Describe(slot), other.pointer));
      out_.variables.push_back(v);
    }
  }

  void ReadLinks(const JsonNode& node) {
    const auto entries = node.Elements();
    std::vector<JsonNode> sources;
    for (const JsonNode& e : entries) {
      e.ExpectObject({"section", "field", "equals"});
      const Slot target = ReadSlot(e);
      const JsonNode eq = e.At("equals");
      eq.ExpectObject({"section", "field"});
      const Slot source = ReadSlot(eq);
      if (source == target) eq.Fail(fmt::format("{} cannot follow itself", Describe(target)));
      if (IsRadius(source.field) != IsRadius(target.field))
        eq.At("field").Fail(fmt::format("a {} cannot follow a {}",
                                        IsRadius(target.field) ? "radius" : "length",
                                        IsRadius(source.field) ? "radius" : "length"));
      for (const DesignVariable& v : out_.variables)
        if (Slot{v.section, v.field} == target)
          e.Fail(fmt::format("{} is a variable ({}): it cannot also follow a link",
                             Describe(target), v.pointer));
      for (const DesignLink& l : out_.links)
        if (Slot{l.section, l.field} == target)
          e.Fail(fmt::format("{} already follows the link {}", Describe(target), l.pointer));
      DesignLink l;
      l.section = target.section;
      l.field = target.field;
      l.source_section = source.section;
      l.source_field = source.field;
      l.pointer = e.pointer();
      out_.links.push_back(l);
      sources.push_back(eq);
    }
    // Resolution in file order: no source is set by a later link.
    for (std::size_t i = 0; i < out_.links.size(); ++i)
      for (std::size_t j = i + 1; j < out_.links.size(); ++j) {
        const DesignLink& a = out_.links[i];
        const DesignLink& b = out_.links[j];
        if (a.source_section == b.section && a.source_field == b.field)
          sources[i].Fail(fmt::format(
              "{} is the target of the later link {}: links are resolved in file order, "
              "so put that link first",
              Describe({b.section, b.field}), b.pointer));
      }
  }

  static bool IsTip(ObjectiveKind k) {
    return k == ObjectiveKind::kTipDeflection || k == ObjectiveKind::kTipRotation;
  }

  std::string LoadCaseList() const {
    std::vector<std::string> names;
    for (const auto& c : problem_.load_cases) names.push_back(c.name);
    return QuotedList(names);
  }

  // The name of a known load case.
  std::string LoadCase(const JsonNode& node) const {
    const std::string name = node.String();
    for (const auto& c : problem_.load_cases)
      if (c.name == name) return name;
    node.Fail(problem_.load_cases.empty()
                  ? fmt::format("unknown load case '{}': the problem has none", EchoInput(name))
                  : fmt::format("unknown load case '{}' (known: {})", EchoInput(name), LoadCaseList()));
  }

  static FrequencyModel Model(const JsonNode& node) {
    const std::string v = node.String();
    if (v == "lumped") return FrequencyModel::kLumped;
    if (v == "reference") return FrequencyModel::kReference;
    node.Fail(fmt::format("unknown frequency model '{}' (valid: \"lumped\", \"reference\")", EchoInput(v)));
  }

  const ObjectiveInfo& Objective(const JsonNode& node) const {
    const std::string v = node.String();
    for (const ObjectiveInfo& info : kObjectives) {
      if (v != info.name) continue;
      if ((info.kind == ObjectiveKind::kTransientPeak ||
           info.kind == ObjectiveKind::kSettlingTime) &&
          !problem_.simulation)
        node.Fail(fmt::format("a {} objective needs the simulation block (/simulation)", v));
      return info;
    }
    std::vector<std::string> names;
    for (const ObjectiveInfo& info : kObjectives) names.emplace_back(info.name);
    node.Fail(fmt::format("unknown objective '{}' (valid: {})", EchoInput(v), QuotedList(names)));
  }

  ObjectiveTerm ReadTerm(const JsonNode& node) const {
    ObjectiveTerm t;
    if (node.value().is_string()) {
      t.kind = Objective(node).kind;
      if (IsTip(t.kind)) {
        if (problem_.load_cases.empty())
          node.Fail(fmt::format("a {} objective needs a load case: the problem has none",
                                node.String()));
        t.load_case = problem_.load_cases.front().name;
      }
      return t;
    }
    node.ExpectObject({"type", "load_case", "model", "weight", "scale"});
    const JsonNode type = node.At("type");
    const ObjectiveInfo& info = Objective(type);
    t.kind = info.kind;
    if (auto c = node.Find("load_case")) {
      if (!IsTip(t.kind))
        c->Fail(fmt::format("a {} term takes no load case (only tip_deflection and tip_rotation)",
                            info.name));
      t.load_case = LoadCase(*c);
    } else if (IsTip(t.kind)) {
      if (problem_.load_cases.empty())
        type.Fail(fmt::format("a {} objective needs a load case: the problem has none",
                              info.name));
      t.load_case = problem_.load_cases.front().name;
    }
    if (auto m = node.Find("model")) {
      if (t.kind != ObjectiveKind::kFrequency)
        m->Fail(fmt::format("a {} term takes no frequency model (only frequency)", info.name));
      t.frequency_model = Model(*m);
    }
    if (auto w = node.Find("weight")) {
      t.weight = w->Number();
      if (!(t.weight > 0.0)) w->Fail(fmt::format("the weight must be positive, found {}", t.weight));
    }
    if (auto s = node.Find("scale")) t.scale = s->PositiveQuantity(info.scale_kind);
    return t;
  }

  void AddTerm(const JsonNode& node, const ObjectiveTerm& t) {
    for (std::size_t i = 0; i < out_.objective.size(); ++i) {
      const ObjectiveTerm& o = out_.objective[i];
      if (o.kind == t.kind && o.load_case == t.load_case &&
          o.frequency_model == t.frequency_model)
        node.Fail(fmt::format("this term repeats the term {}/{}", term_parent_, i));
    }
    out_.objective.push_back(t);
  }

  void ReadObjective(const JsonNode& node) {
    if (node.value().is_array()) {
      term_parent_ = node.pointer();
      for (const JsonNode& e : node.Elements(true)) AddTerm(e, ReadTerm(e));
    } else if (node.value().is_string() || node.value().is_object()) {
      out_.objective.push_back(ReadTerm(node));
    } else {
      node.Fail("expected an objective name, an objective object or an array of them");
    }
  }

  void DefaultObjective(const JsonNode& node) {
    if (problem_.load_cases.empty())
      throw InputError(node.file(), node.pointer() + "/objective",
                       "the default objective, the tip deflection, needs a load case: the "
                       "problem has none, so give an objective");
    ObjectiveTerm t;
    t.kind = ObjectiveKind::kTipDeflection;
    t.load_case = problem_.load_cases.front().name;
    out_.objective.push_back(t);
  }

  void ReadStress(const JsonNode& node) {
    OptimizeConstraints& c = out_.constraints;
    if (node.value().is_boolean()) {
      c.stress = node.Bool();
      if (c.stress && problem_.load_cases.empty())
        node.Fail("the stress constraint holds under the load cases: the problem has none");
      return;
    }
    if (!node.value().is_object())
      node.Fail("expected true, false or {\"load_cases\": [names]}");
    node.ExpectObject({"load_cases"});
    c.stress = true;
    for (const JsonNode& e : node.At("load_cases").Elements(true)) {
      const std::string name = LoadCase(e);
      if (std::find(c.stress_load_cases.begin(), c.stress_load_cases.end(), name) !=
          c.stress_load_cases.end())
        e.Fail(fmt::format("load case '{}' is listed twice", EchoInput(name)));
      c.stress_load_cases.push_back(name);
    }
  }

  // A tip limit: a positive quantity (under every load case), or
  // {"value", "load_case"} (under that one).
  double ReadTipLimit(const JsonNode& node, QK kind, std::string* load_case) const {
    if (problem_.load_cases.empty())
      node.Fail("a tip limit holds under the load cases: the problem has none");
    const bool object = node.value().is_object();
    if (object) node.ExpectObject({"value", "load_case"});
    const JsonNode value = object ? node.At("value") : node;
    const double limit = value.PositiveQuantity(kind);
    if (kind == QK::kAngle && !(limit < 0.5 * std::numbers::pi))
      value.Fail("a tip rotation limit must be below 90 deg");
    if (object)
      if (auto c = node.Find("load_case")) *load_case = LoadCase(*c);
    return limit;
  }

  static double PlausibleLength(const JsonNode& node) {
    return Plausible(node, node.PositiveQuantity(QK::kLength));
  }

  void ReadEnvelope(const JsonNode& node) {
    auto& envelope = out_.constraints.envelope;
    for (const JsonNode& e : node.Elements(true)) {
      e.ExpectObject({"x", "r_max"});
      const JsonNode xn = e.At("x");
      EnvelopePoint p;
      p.x_m = xn.Quantity(QK::kLength);
      if (std::fabs(p.x_m) > kMaxDimension_m)
        xn.Fail(fmt::format("{} is implausibly far from the sting (at most {} either way)",
                            xn.Describe(p.x_m, QK::kLength),
                            xn.Describe(kMaxDimension_m, QK::kLength)));
      if (!envelope.empty() && !(p.x_m > envelope.back().x_m))
        xn.Fail(fmt::format("the envelope's x must increase: {} follows {}",
                            xn.Describe(p.x_m, QK::kLength),
                            xn.Describe(envelope.back().x_m, QK::kLength)));
      p.r_max_m = PlausibleLength(e.At("r_max"));
      envelope.push_back(p);
    }
  }

  // The range of the sting's length within the bounds: each section's
  // length is fixed, a variable, or follows a link resolved in file order.
  std::pair<double, double> LengthRange() const {
    const std::size_t n = problem_.sections.size();
    std::vector<std::pair<double, double>> range(n);
    for (std::size_t i = 0; i < n; ++i)
      range[i] = {problem_.sections[i].length_m, problem_.sections[i].length_m};
    for (const DesignVariable& v : out_.variables)
      if (v.field == DesignField::kLength)
        range[static_cast<std::size_t>(v.section)] = {v.lower, v.upper};
    for (const DesignLink& l : out_.links)
      if (l.field == DesignField::kLength)
        range[static_cast<std::size_t>(l.section)] =
            range[static_cast<std::size_t>(l.source_section)];
    std::pair<double, double> total{0.0, 0.0};
    for (const auto& [lo, hi] : range) {
      total.first += lo;
      total.second += hi;
    }
    return total;
  }

  void ReadConstraints(const JsonNode& node) {
    node.ExpectObject({"stress", "brittle_safety_factor", "divergence_margin", "min_frequency",
                       "frequency_model", "max_mass", "max_weight", "envelope", "min_wall",
                       "total_length", "settle_before_window", "transient_stress",
                       "max_failure_probability", "max_tip_deflection", "max_tip_rotation"});
    OptimizeConstraints& c = out_.constraints;
    if (auto s = node.Find("stress")) ReadStress(*s);
    if (auto b = node.Find("brittle_safety_factor")) {
      const double sf = b->Number();
      if (!(sf >= 1.0))
        b->Fail(fmt::format("a safety factor below 1 would allow more than the yield stress, "
                            "found {}",
                            sf));
      c.brittle_safety_factor = sf;
    }
    if (auto d = node.Find("divergence_margin")) {
      const double m = d->Number();
      if (!(m > -1.0))
        d->Fail(fmt::format("the margin q_D / q_max - 1 must exceed -1, found {}", m));
      if (!problem_.aerodynamics || !(problem_.aerodynamics->q_max_Pa > 0.0))
        d->Fail("the divergence margin needs the aerodynamics block (/aerodynamics) and its q_max");
      if (problem_.aerodynamics->bodies.empty())
        d->Fail("the divergence margin needs an aerodynamic body (/aerodynamics/bodies)");
      c.min_divergence_margin = m;
    }
    if (auto f = node.Find("min_frequency")) c.min_frequency_Hz = f->PositiveQuantity(QK::kFrequency);
    if (auto m = node.Find("frequency_model")) {
      c.frequency_model = Model(*m);
      if (!c.min_frequency_Hz)
        m->Fail("the frequency model applies to min_frequency, which is not given");
    }
    if (node.Has("max_mass") && node.Has("max_weight"))
      node.At("max_weight").Fail("give either max_mass or max_weight, not both");
    if (auto m = node.Find("max_mass")) c.max_mass_kg = m->PositiveQuantity(QK::kMass);
    if (auto w = node.Find("max_weight"))
      c.max_mass_kg = w->PositiveQuantity(QK::kForce) / kStandardGravity;
    if (auto e = node.Find("envelope")) ReadEnvelope(*e);
    if (auto w = node.Find("min_wall")) c.min_wall_m = PlausibleLength(*w);
    if (auto t = node.Find("total_length")) {
      const double L = PlausibleLength(*t);
      if (std::none_of(out_.variables.begin(), out_.variables.end(),
                       [](const DesignVariable& v) { return v.field == DesignField::kLength; }))
        t->Fail("the total length needs a section length among the variables");
      const auto [lo, hi] = LengthRange();
      if (L < lo * (1 - 1e-12) || L > hi * (1 + 1e-12))
        t->Fail(fmt::format("{} is out of reach: within the bounds the sting is {} to {} long",
                            t->Describe(L, QK::kLength), t->Describe(lo, QK::kLength),
                            t->Describe(hi, QK::kLength)));
      c.total_length_m = L;
    }
    if (auto s = node.Find("settle_before_window")) {
      c.settle_before_window = s->Bool();
      if (c.settle_before_window && !problem_.simulation)
        s->Fail("settling before the window needs the simulation block (/simulation)");
      if (c.settle_before_window && !problem_.simulation->window_s)
        s->Fail("settling before the window needs the simulation's window (/simulation/window)");
    }
    if (auto f = node.Find("max_failure_probability"))
      ReadMaxFailureProbability(*f, problem_, &c);
    if (auto t = node.Find("max_tip_deflection"))
      c.max_tip_deflection_m = ReadTipLimit(*t, QK::kLength, &c.tip_deflection_load_case);
    if (auto t = node.Find("max_tip_rotation"))
      c.max_tip_rotation_rad = ReadTipLimit(*t, QK::kAngle, &c.tip_rotation_load_case);
    if (auto s = node.Find("transient_stress")) {
      c.transient_stress = s->Bool();
      if (c.transient_stress && !problem_.simulation)
        s->Fail("the transient stress needs the simulation block (/simulation)");
    }
  }

  void ReadMaterialChoices(const JsonNode& node) {
    for (const JsonNode& e : node.Elements()) {
      e.ExpectObject({"section", "candidates"});
      const JsonNode sn = e.At("section");
      MaterialChoice choice;
      choice.section = SectionIndex(sn);
      choice.pointer = e.pointer();
      for (const MaterialChoice& other : out_.materials)
        if (other.section == choice.section)
          sn.Fail(fmt::format("section {} already has material candidates ({})", choice.section,
                              other.pointer));
      for (const JsonNode& c : e.At("candidates").Elements(true)) {
        const std::string name = c.String();
        const auto it = materials_.find(name);
        if (it == materials_.end()) {
          std::string known;
          for (const auto& [k, v] : materials_) known += (known.empty() ? "" : ", ") + k;
          c.Fail(fmt::format("unknown material '{}' (known: {})", EchoInput(name), known));
        }
        if (std::any_of(choice.candidates.begin(), choice.candidates.end(),
                        [&](const Material& m) { return m.name == name; }))
          c.Fail(fmt::format("material '{}' is listed twice", EchoInput(name)));
        choice.candidates.push_back(it->second);
      }
      out_.materials.push_back(choice);
    }
  }

  void ReadSolver(const JsonNode& node) {
    node.ExpectObject({"library", "algorithm", "tolerance", "max_evaluations", "multistart",
                       "gradient_check", "gradients", "threads", "max_enumeration", "seed"});
    OptimizerSettings& s = out_.solver;
    if (auto l = node.Find("library")) s.library = l->Choice(kOptimizerLibraryNames, "library");
    if (auto a = node.Find("algorithm")) {
      if (s.library == OptimizerLibrary::kIpopt)
        a->Fail("the algorithm is NLopt's: Ipopt takes none (omit the key, or use \"library\": "
                "\"nlopt\")");
      const std::string v = a->String();
      if (std::find_if(std::begin(kAlgorithms), std::end(kAlgorithms),
                       [&](const char* k) { return v == k; }) == std::end(kAlgorithms))
        a->Fail(fmt::format("unknown algorithm '{}' (valid: {})", EchoInput(v), QuotedList(kAlgorithms)));
      if ((v == "LD_MMA" || v == "LD_CCSAQ") && out_.constraints.total_length_m)
        a->Fail(fmt::format("{} takes no equality constraint, and total_length is one: use "
                            "LD_SLSQP, LN_COBYLA or GN_ISRES",
                            v));
      s.algorithm = v;
    }
    if (auto t = node.Find("tolerance")) {
      s.tolerance = t->Number();
      if (!(s.tolerance > 0.0 && s.tolerance < 0.1))
        t->Fail(fmt::format("the tolerance must lie in (0, 0.1), found {}", s.tolerance));
    }
    if (auto m = node.Find("max_evaluations"))
      s.max_evaluations = static_cast<int>(m->Integer(1, 10'000'000));
    if (auto m = node.Find("multistart")) s.multistart = static_cast<int>(m->Integer(0, 1000));
    if (auto g = node.Find("gradient_check")) s.gradient_check = g->Bool();
    if (auto g = node.Find("gradients")) {
      const std::string v = g->String();
      if (v == "analytic")
        s.analytic_gradients = true;
      else if (v == "finite_difference")
        s.analytic_gradients = false;
      else
        g->Fail(fmt::format("unknown gradients '{}' (valid: \"analytic\", \"finite_difference\")", EchoInput(v)));
    }
    if (auto t = node.Find("threads")) s.threads = static_cast<int>(t->Integer(0, 256));
    if (auto m = node.Find("max_enumeration")) s.max_enumeration = m->Integer(1, 10'000'000);
    if (auto r = node.Find("seed")) s.seed = static_cast<unsigned>(r->Integer(0, 4'294'967'295L));
  }

  const Problem& problem_;
  const std::map<std::string, Material>& materials_;
  const std::vector<std::string>& names_;
  OptimizeSettings out_;
  std::string term_parent_;
};

}  // namespace

OptimizeSettings ReadOptimize(const JsonNode& node, const Problem& problem,
                              const std::map<std::string, Material>& materials,
                              const std::vector<std::string>& section_names) {
  return Reader(problem, materials, section_names).Read(node);
}

}  // namespace sting
