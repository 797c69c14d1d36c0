#include "sting/io/problem_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "sting/io/aero_reader.h"
#include "sting/io/json_reader.h"
#include "sting/io/identify_reader.h"
#include "sting/io/optimize_reader.h"
#include "sting/io/simulation_reader.h"
#include "sting/core/errors.h"
#include "sting/io/weibull_reader.h"
#include "sting_embedded_materials.h"

namespace sting {
namespace {

using QK = QuantityKind;

UnitSystem ReadUnits(const JsonNode& root) {
  const JsonNode u = root.At("units");
  const std::string text = u.String();
  try {
    return UnitSystemFromString(text);
  } catch (const std::invalid_argument& e) {
    u.Fail(e.what());
  }
}

// Reads the fields of a material entry into `m`; with `partial`, absent
// fields keep their values (an override of a library material).
void ReadMaterialFields(const JsonNode& node, Material* m, bool partial) {
  node.ExpectObject({"name", "E", "specific_weight", "density", "yield_stress",
                     "poisson_ratio", "brittle", "safety_factor", "weibull", "source",
                     "description"});
  if (node.Has("specific_weight") && node.Has("density"))
    node.At("density").Fail("give either specific_weight or density, not both");
  if (auto v = node.Find("E"))
    m->youngs_modulus_Pa = v->PositiveQuantity(QK::kStress);
  else if (!partial)
    node.At("E");
  if (auto v = node.Find("specific_weight"))
    m->density_kg_per_m3 =
        v->PositiveQuantity(QK::kSpecificWeight) / kStandardGravity;
  else if (auto d = node.Find("density"))
    m->density_kg_per_m3 = d->PositiveQuantity(QK::kDensity);
  else if (!partial)
    node.At("specific_weight");
  if (auto v = node.Find("yield_stress"))
    m->yield_stress_Pa = v->PositiveQuantity(QK::kStress);
  else if (!partial)
    node.At("yield_stress");
  if (auto v = node.Find("poisson_ratio")) {
    const double nu = v->Number();
    if (!(nu > -1.0 && nu < 0.5))
      v->Fail(fmt::format("Poisson's ratio must lie in (-1, 0.5), found {}", nu));
    m->poisson_ratio = nu;
  }
  if (auto v = node.Find("brittle")) m->brittle = v->Bool();
  if (auto v = node.Find("safety_factor")) {
    const double sf = v->Number();
    if (!(sf > 0.0)) v->Fail(fmt::format("safety factor must be positive, found {}", sf));
    m->safety_factor = sf;
  }
  if (auto v = node.Find("weibull")) m->weibull = ReadWeibullStrength(*v);
  if (m->weibull && !m->brittle)
    (node.Has("weibull") ? node.At("weibull") : node.At("brittle"))
        .Fail(fmt::format("material '{}' has a Weibull strength but is not brittle: the "
                          "failure probability is for brittle materials (\"brittle\": true)",
                          m->name));
  if (auto v = node.Find("source")) m->source = v->String();
  if (auto v = node.Find("description")) v->String();
}

std::string MaterialName(const JsonNode& node) {
  const JsonNode n = node.At("name");
  const std::string name = n.String();
  if (name.empty()) n.Fail("a material name must not be empty");
  return name;
}

std::vector<Material> ReadLibrary(const JsonNode& root) {
  root.ExpectObject({"$schema", "units", "materials", "description"});
  JsonNode with_units = root;
  with_units.set_units(ReadUnits(root));
  if (auto d = root.Find("description")) d->String();
  if (auto d = root.Find("$schema")) d->String();
  std::vector<Material> out;
  std::set<std::string> names;
  for (const JsonNode& entry : with_units.At("materials").Elements(true)) {
    Material m;
    m.name = MaterialName(entry);
    if (!names.insert(m.name).second)
      entry.At("name").Fail(fmt::format("material '{}' is defined twice", EchoInput(m.name)));
    ReadMaterialFields(entry, &m, false);
    out.push_back(m);
  }
  return out;
}

std::map<std::string, Material> ReadMaterials(const JsonNode& root,
                                              const std::string& file) {
  std::vector<Material> library;
  std::optional<JsonNode> block = root.Find("materials");
  if (block) block->ExpectObject({"library", "define"});
  if (block && block->Has("library")) {
    const JsonNode lib = block->At("library");
    std::filesystem::path path(lib.String());
    if (path.is_relative())
      path = std::filesystem::path(file).parent_path() / path;
    nlohmann::json json;
    try {
      json = ReadJsonFile(path.string());
    } catch (const InputError& e) {
      if (e.pointer().empty())
        lib.Fail(fmt::format("material library '{}': {}", EchoInput(path.string(), 200), e.message()));
      throw;
    }
    library = ReadMaterialLibrary(json, path.string());
  } else {
    // Parsed once: a study or an optimiser reads many problems.
    static const std::vector<Material> standard = ReadMaterialLibrary(
        ParseJsonText(StandardMaterialsText(), kStandardMaterialsName), kStandardMaterialsName);
    library = standard;
  }
  std::map<std::string, Material> materials;
  for (auto& m : library) materials[m.name] = m;
  if (block && block->Has("define")) {
    std::set<std::string> defined;
    for (const JsonNode& entry : block->At("define").Elements()) {
      const std::string name = MaterialName(entry);
      if (!defined.insert(name).second)
        entry.At("name").Fail(fmt::format("material '{}' is defined twice", EchoInput(name)));
      auto it = materials.find(name);
      if (it != materials.end()) {
        Material m = it->second;
        ReadMaterialFields(entry, &m, true);
        m.source = entry.Has("source") ? m.source : "override in " + file;
        it->second = m;
      } else {
        Material m;
        m.name = name;
        ReadMaterialFields(entry, &m, false);
        if (m.source.empty()) m.source = "defined in " + file;
        materials[name] = m;
      }
    }
  }
  return materials;
}

// A positive sting dimension above a micrometre and below kMaxDimension_m.
constexpr double kMinDimension_m = 1e-6;
double Dimension(const JsonNode& node) {
  const double v = node.PositiveQuantity(QK::kLength);
  if (v > kMaxDimension_m)
    node.Fail(fmt::format("{} is implausibly large (at most {})", node.Describe(v, QK::kLength),
                          node.Describe(kMaxDimension_m, QK::kLength)));
  if (v < kMinDimension_m)
    node.Fail(fmt::format("{} is implausibly small (at least {})", node.Describe(v, QK::kLength),
                          node.Describe(kMinDimension_m, QK::kLength)));
  return v;
}

// A coordinate along the sting (a station, an offset): |x| at most 1000 m.
double Coordinate(const JsonNode& node) {
  const double v = node.Quantity(QK::kLength);
  if (std::fabs(v) > kMaxDimension_m)
    node.Fail(fmt::format("{} is implausibly far from the sting (at most {} either way)",
                          node.Describe(v, QK::kLength),
                          node.Describe(kMaxDimension_m, QK::kLength)));
  return v;
}

// The wall must be thicker than a millionth of the radius: thinner ones are
// not stings, and their flexibility would be ill-conditioned.
constexpr double kMinWallFraction = 1e-6;

Section ReadSection(const JsonNode& node,
                    const std::map<std::string, Material>& materials) {
  node.ExpectObject({"length", "r_start", "r_end", "r_hole", "material", "name"});
  Section s;
  s.length_m = Dimension(node.At("length"));
  s.r_start_m = Dimension(node.At("r_start"));
  s.r_end_m = Dimension(node.At("r_end"));
  if (auto h = node.Find("r_hole")) {
    s.r_hole_m = h->NonNegativeQuantity(QK::kLength);
    if (!(s.r_hole_m < s.r_start_m))
      h->Fail(fmt::format("{} is not smaller than r_start {}",
                          node.Describe(s.r_hole_m, QK::kLength),
                          node.Describe(s.r_start_m, QK::kLength)));
    if (!(s.r_hole_m < s.r_end_m))
      h->Fail(fmt::format("{} is not smaller than r_end {}",
                          node.Describe(s.r_hole_m, QK::kLength),
                          node.Describe(s.r_end_m, QK::kLength)));
    const double r_min = std::min(s.r_start_m, s.r_end_m);
    if (r_min - s.r_hole_m < kMinWallFraction * r_min)
      h->Fail(fmt::format("{} leaves a wall thinner than {:g} of the radius {}",
                          node.Describe(s.r_hole_m, QK::kLength), kMinWallFraction,
                          node.Describe(r_min, QK::kLength)));
  }
  if (auto n = node.Find("name")) n->String();
  const JsonNode mat = node.At("material");
  const std::string name = mat.String();
  const auto it = materials.find(name);
  if (it == materials.end()) {
    std::string known;
    for (const auto& [k, v] : materials) known += (known.empty() ? "" : ", ") + k;
    mat.Fail(fmt::format("unknown material '{}' (known: {})", EchoInput(name), EchoInput(known, 400)));
  }
  s.material = it->second;
  return s;
}

std::vector<Joint> ReadJoints(const JsonNode& node, double length) {
  std::vector<Joint> joints;
  std::set<double> stations;
  for (const JsonNode& e : node.Elements()) {
    e.ExpectObject({"x", "k_theta", "k_z", "name"});
    Joint j;
    const JsonNode xn = e.At("x");
    j.x_m = Coordinate(xn);
    if (j.x_m < 0.0 || j.x_m > length * (1 + 1e-12))
      xn.Fail(fmt::format("a joint must lie on the sting, 0 to {}; found {}",
                          e.Describe(length, QK::kLength),
                          e.Describe(j.x_m, QK::kLength)));
    if (auto k = e.Find("k_theta"))
      j.k_theta_Nm_per_rad = k->PositiveQuantity(QK::kRotationalStiffness);
    if (auto k = e.Find("k_z"))
      j.k_z_N_per_m = k->PositiveQuantity(QK::kTranslationalStiffness);
    if (!e.Has("k_theta") && !e.Has("k_z"))
      e.Fail("a joint needs k_theta, k_z or both (omit the joint for a rigid one)");
    if (auto n = e.Find("name")) n->String();
    // The nearest earlier joint at or above x - tol, by a search of the
    // ordered set (a pass over every earlier joint would make 1e5 joints
    // cost 1e10 comparisons).
    const double tol = 1e-9 * length;
    if (const auto near = stations.lower_bound(j.x_m - tol);
        near != stations.end() && *near <= j.x_m + tol)
      xn.Fail(fmt::format("two joints at {}", e.Describe(j.x_m, QK::kLength)));
    stations.insert(j.x_m);
    joints.push_back(j);
  }
  return joints;
}

void CheckStation(const JsonNode& node, double x, double length,
                  const char* what) {
  if (x > length * (1 + 1e-12))
    node.Fail(fmt::format("{} at {} stands beyond the root at {}", what,
                          node.Describe(x, QK::kLength),
                          node.Describe(length, QK::kLength)));
}

// The name of an element of a named list: its non-empty "name", or
// `fallback` when it gives none; a name already in `taken` (a `singular` of
// the list of `plural`) is refused, and the name is added to it.
std::string UniqueName(const JsonNode& e, std::string fallback, const char* singular,
                       const char* plural, std::set<std::string>* taken) {
  std::string name = std::move(fallback);
  if (auto n = e.Find("name")) {
    name = n->String();
    if (name.empty()) n->Fail("a name must not be empty");
  }
  if (!taken->insert(name).second) {
    if (e.Has("name")) e.At("name").Fail(fmt::format("two {} are named '{}'", plural, EchoInput(name)));
    e.Fail(fmt::format("the default name '{}' of this {} is already taken: give it a name", name,
                       singular));
  }
  return name;
}

// A list of named objects with the keys `keys`: each read by read(element,
// name) once its keys are checked and its name (UniqueName, `fallback(i)`
// when it gives none) is settled.
template <class T, class Fallback, class Read>
std::vector<T> ReadNamedList(const JsonNode& node, std::initializer_list<std::string_view> keys,
                             const char* singular, const char* plural, Fallback fallback,
                             Read read) {
  std::vector<T> out;
  std::set<std::string> names;
  const auto elements = node.Elements();
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const JsonNode& e = elements[i];
    e.ExpectObject(keys);
    std::string name = UniqueName(e, fallback(i), singular, plural, &names);
    out.push_back(read(e, std::move(name)));
  }
  return out;
}

Mass ReadMass(const JsonNode& e, std::string name, double length) {
  Mass m;
  m.name = std::move(name);
  const JsonNode xn = e.At("x");
  m.x_m = Coordinate(xn);
  CheckStation(xn, m.x_m, length, "the mass station");
  if (e.Has("weight") && e.Has("mass"))
    e.At("mass").Fail("give either weight or mass, not both");
  if (auto w = e.Find("weight"))
    m.mass_kg = w->PositiveQuantity(QK::kForce) / kStandardGravity;
  else if (auto ms = e.Find("mass"))
    m.mass_kg = ms->PositiveQuantity(QK::kMass);
  else
    e.At("weight");
  if (auto cg = e.Find("cg")) {
    const auto xz = cg->Elements();
    if (xz.size() != 2) cg->Fail("cg must be [dx, dz]");
    m.cg_dx_m = Coordinate(xz[0]);
    m.cg_dz_m = Coordinate(xz[1]);
    CheckStation(xz[0], m.x_m + m.cg_dx_m, length, "the mass centre");
  }
  if (e.Has("Iy") && e.Has("Iy_cg"))
    e.At("Iy_cg").Fail("give either Iy (about the station) or Iy_cg, not both");
  if (auto iy = e.Find("Iy_cg")) {
    m.inertia_cg_kgm2 = iy->NonNegativeQuantity(QK::kMassInertia);
  } else if (auto iys = e.Find("Iy")) {
    const double about_station = iys->NonNegativeQuantity(QK::kMassInertia);
    const double offset = m.mass_kg * (m.cg_dx_m * m.cg_dx_m + m.cg_dz_m * m.cg_dz_m);
    if (about_station < offset * (1 - 1e-12))
      iys->Fail(fmt::format(
          "Iy about the station, {}, is less than m (dx^2 + dz^2) = {}: the "
          "inertia about the mass centre would be negative",
          iys->Describe(about_station, QK::kMassInertia),
          iys->Describe(offset, QK::kMassInertia)));
    m.inertia_cg_kgm2 = std::max(0.0, about_station - offset);
  }
  return m;
}

std::vector<Mass> ReadMasses(const JsonNode& node, double length) {
  return ReadNamedList<Mass>(
      node, {"name", "x", "weight", "mass", "Iy", "Iy_cg", "cg"}, "mass", "masses",
      [](std::size_t i) { return i == 0 ? std::string("model") : fmt::format("mass {}", i + 1); },
      [&](const JsonNode& e, std::string name) { return ReadMass(e, std::move(name), length); });
}

LoadCase ReadLoadCase(const JsonNode& e, std::string name, double length) {
  LoadCase c;
  c.name = std::move(name);
  if (auto sw = e.Find("self_weight")) c.self_weight = sw->Bool();
  // Point loads: a station on the sting and a value each.
  auto point_loads = [&](const char* key, const char* value_key, QK kind, const char* what, auto& out) {
    if (auto list = e.Find(key))
      for (const JsonNode& f : list->Elements()) {
        f.ExpectObject({"x", value_key});
        const JsonNode xn = f.At("x");
        const double x = Coordinate(xn);
        CheckStation(xn, x, length, what);
        out.push_back({x, f.At(value_key).Quantity(kind)});
      }
  };
  point_loads("forces", "fz", QK::kForce, "the force", c.forces);
  point_loads("moments", "my", QK::kMoment, "the moment", c.moments);
  return c;
}

std::vector<LoadCase> ReadLoadCases(const JsonNode& node, double length) {
  return ReadNamedList<LoadCase>(
      node, {"name", "self_weight", "forces", "moments"}, "load case", "load cases",
      [](std::size_t i) { return fmt::format("case {}", i + 1); },
      [&](const JsonNode& e, std::string name) { return ReadLoadCase(e, std::move(name), length); });
}

std::vector<double> ReadLumping(const std::optional<JsonNode>& node,
                                double length) {
  std::vector<double> b;
  long segments = kDefaultLumpSegments;
  if (node) {
    node->ExpectObject({"segments", "boundaries"});
    if (node->Has("segments") && node->Has("boundaries"))
      node->At("boundaries").Fail("give either segments or boundaries, not both");
    if (auto bn = node->Find("boundaries")) {
      const auto elements = bn->Elements();
      if (elements.size() < 2)
        bn->Fail("boundaries need at least two values, 0 and the sting length");
      if (static_cast<long>(elements.size()) > kMaxLumpSegments + 1)
        bn->Fail(fmt::format("at most {} segments", kMaxLumpSegments));
      const double tol = 1e-9 * length;
      for (std::size_t i = 0; i < elements.size(); ++i) {
        const double x = Coordinate(elements[i]);
        if (i == 0 && std::fabs(x) > tol)
          elements[i].Fail(fmt::format("the first boundary must be 0, found {}",
                                       elements[i].Describe(x, QK::kLength)));
        if (i + 1 == elements.size() && std::fabs(x - length) > tol)
          elements[i].Fail(fmt::format(
              "the last boundary must be the sting length {}, found {}",
              elements[i].Describe(length, QK::kLength),
              elements[i].Describe(x, QK::kLength)));
        if (x < -tol || x > length + tol)
          elements[i].Fail(fmt::format("{} lies outside the sting, 0 to {}",
                                       elements[i].Describe(x, QK::kLength),
                                       elements[i].Describe(length, QK::kLength)));
        if (i > 0 && !(x > b.back() + tol))
          elements[i].Fail(fmt::format(
              "boundaries must increase: {} follows {}",
              elements[i].Describe(x, QK::kLength),
              elements[i].Describe(b.back(), QK::kLength)));
        b.push_back(x);
      }
      b.front() = 0.0;
      b.back() = length;
      return b;
    }
    if (auto sn = node->Find("segments")) {
      segments = sn->Integer(0, kMaxLumpSegments);
      if (segments == 0) return b;  // a massless sting: only the masses are lumps
    }
  }
  for (long i = 0; i <= segments; ++i)
    b.push_back(length * static_cast<double>(i) / static_cast<double>(segments));
  b.back() = length;
  return b;
}

}  // namespace

const std::string& StandardMaterialsText() {
  static const std::string text(kEmbeddedStandardMaterials);
  return text;
}

std::vector<Material> ReadMaterialLibrary(const nlohmann::json& json,
                                          const std::string& file) {
  return ReadLibrary(JsonNode(json, file, "", UnitSystem::kUS));
}

Problem ReadProblemFile(const std::string& path) { return ReadJsonFileWithDigest(path, &ReadProblem); }

// "output_units": a preset or system ("US-ksi"), or {"system"?, "length"?,
// "force"?, "moment"?, "stress"?, "pressure"?, "mass"?} with units as
// strings. The file's system when absent.
DisplayUnits ReadOutputUnits(const std::optional<JsonNode>& node, UnitSystem file) {
  if (!node) return DisplayOf(file);
  std::string spec;
  if (node->value().is_string()) {
    spec = node->String();
  } else {
    if (!node->value().is_object()) node->Fail("expected a string such as \"US-ksi\" or an object of units");
    node->ExpectObject({"system", "length", "force", "moment", "stress", "pressure", "mass"});
    if (auto s = node->Find("system")) {
      spec = s->String();
      if (spec.find_first_of(",=") != std::string::npos)
        s->Fail("expected a system or a preset (US, SI, US-ksi, SI-mm); give the units by kind as keys");
      try {
        (void)ParseDisplayUnits(spec, file);
      } catch (const std::invalid_argument& e) {
        s->Fail(e.what());
      }
    }
    for (const char* kind : {"length", "force", "moment", "stress", "pressure", "mass"})
      if (auto u = node->Find(kind)) {
        const std::string unit = u->String();
        if (unit.find_first_of(",=") != std::string::npos) u->Fail("expected one unit");
        try {
          (void)ParseDisplayUnits(std::string(kind) + "=" + unit, file);
        } catch (const std::invalid_argument& e) {
          u->Fail(e.what());
        }
        spec += (spec.empty() ? "" : ",") + std::string(kind) + "=" + unit;
      }
    if (spec.empty()) node->Fail("no units chosen");
  }
  try {
    return ParseDisplayUnits(spec, file);
  } catch (const std::invalid_argument& e) {
    node->Fail(e.what());
  }
}

Problem ReadProblem(const nlohmann::json& json, const std::string& file) {
  JsonNode root(json, file, "", UnitSystem::kSI);
  root.ExpectObject({"$schema", "name", "description", "units", "materials", "sting",
                     "joints", "masses", "load_cases", "lumping",
                     "safety_factor", "aerodynamics", "simulation", "optimize", "identify",
                     "output_units"});
  Problem p;
  p.file = file;
  p.units = ReadUnits(root);
  root.set_units(p.units);
  p.display = ReadOutputUnits(root.Find("output_units"), p.units);
  if (auto n = root.Find("name")) p.name = n->String();
  if (auto d = root.Find("description")) d->String();
  // An editor's pointer to the JSON Schema: accepted, not used.
  if (auto d = root.Find("$schema")) d->String();
  const auto materials = ReadMaterials(root, file);

  const JsonNode sting = root.At("sting");
  sting.ExpectObject({"sections", "pitch_center", "joints"});
  std::vector<std::string> section_names;
  for (const JsonNode& s : sting.At("sections").Elements(true)) {
    p.sections.push_back(ReadSection(s, materials));
    section_names.push_back(s.Has("name") ? s.At("name").String() : "");
  }
  const double L = p.Length();
  if (auto pc = sting.Find("pitch_center")) p.pitch_center_m = Coordinate(*pc);
  if (sting.Has("joints") && root.Has("joints"))
    root.At("joints").Fail("joints are given both here and in /sting/joints");
  if (auto j = sting.Find("joints")) p.joints = ReadJoints(*j, L);
  if (auto j = root.Find("joints")) p.joints = ReadJoints(*j, L);
  if (auto m = root.Find("masses")) p.masses = ReadMasses(*m, L);
  if (auto c = root.Find("load_cases")) p.load_cases = ReadLoadCases(*c, L);
  p.lump_boundaries_m = ReadLumping(root.Find("lumping"), L);
  if (p.lump_boundaries_m.empty() &&
      std::none_of(p.masses.begin(), p.masses.end(),
                   [L](const Mass& m) { return m.x_m < L * (1 - 1e-12); }))
    root.At("lumping").At("segments").Fail(
        "a massless sting (0 segments) needs a mass off the root to have any lump");
  if (auto a = root.Find("aerodynamics")) p.aerodynamics = ReadAerodynamics(*a, p);
  if (auto s = root.Find("simulation")) p.simulation = ReadSimulation(*s, p);
  if (p.aerodynamics && p.simulation)
    CheckRunHistories(root.At("aerodynamics"), *p.aerodynamics, p.simulation->t_start_s,
                      p.simulation->t_end_s);
  if (auto sf = root.Find("safety_factor")) {
    p.safety_factor = sf->Number();
    if (!(p.safety_factor > 0.0))
      sf->Fail(fmt::format("the safety factor must be positive, found {}",
                           p.safety_factor));
  }
  if (auto o = root.Find("optimize")) p.optimize = ReadOptimize(*o, p, materials, section_names);
  if (auto i = root.Find("identify")) p.identify = ReadIdentify(*i, p);
  return p;
}

}  // namespace sting
