// The sting as a beam: section properties along x and a quadrature
// discretisation of [0, L] that the statics, Rayleigh and influence
// computations integrate on.
//
// Section properties (report Section 2.2, Fig. 2): on a cylinder or linear
// frustum with outer radius r(x) = r_start + (r_end - r_start)(x - x0)/length
// and a constant hole r_h,
//   A(x) = pi (r^2 - r_h^2),  I(x) = pi/4 (r^4 - r_h^4),  c(x) = r(x),
//   mass per length mu = rho A,  rotary inertia per length rho I.
// EI is a quartic in x on a frustum, so M/EI is a rational function whose
// poles lie where r(x) = r_h (or r = 0 for a solid frustum), outside the
// section. Gauss-Legendre converges geometrically at a rate set by the
// distance to that pole relative to the interval length (Trefethen, ATAP,
// Thm 19.3); the discretisation therefore grades each tapered interval so that
// every piece is no longer than its distance to the nearest pole, which makes
// a 16-point rule accurate to round-off (ellipse parameter >= 3 + sqrt 8).
#pragma once

#include <vector>

#include "sting/model/problem.h"

namespace sting {

struct SectionProperties {
  double outer_radius_m = 0.0;
  double area_m2 = 0.0;
  double second_moment_m4 = 0.0;
  double bending_stiffness_Nm2 = 0.0;  // EI
  double mass_per_length_kg_per_m = 0.0;
  double rotary_inertia_per_length_kgm = 0.0;  // rho I
};

class BeamModel {
 public:
  // Precondition: a validated problem (positive lengths, r_hole < radii).
  explicit BeamModel(const Problem& problem);

  double length() const { return length_; }
  int section_count() const { return static_cast<int>(sections_.size()); }
  const Section& section(int k) const { return sections_[k]; }
  // Model-side start of section k; section_start(section_count()) == L.
  double section_start(int k) const { return starts_[k]; }
  // Index of the section holding x; at a section boundary, the section on the
  // root side (x == L gives the last section). x must lie in [0, L].
  int SectionAt(double x) const;
  SectionProperties PropertiesAt(int section, double x) const;
  // Allowable stress of a section: yield / safety factor (the material's own
  // factor wins over the problem's).
  double AllowableStress(int section) const;
  const std::vector<Joint>& joints() const { return joints_; }
  // The joint at x (within 1e-12 L), or nullptr.
  const Joint* JointAt(double x) const;
  // Whether a joint at the root has both springs, so that a station there
  // translates and rotates (otherwise the clamp holds it).
  bool RootIsElastic() const;

 private:
  std::vector<Section> sections_;
  std::vector<double> starts_;
  std::vector<Joint> joints_;
  double length_ = 0.0;
  double safety_factor_ = 1.0;
};

// One quadrature piece [a, b] inside a single section.
struct Piece {
  double a = 0.0, b = 0.0;
  int section = 0;
  std::vector<double> x;         // nodes
  std::vector<double> weight;    // quadrature weights on [a, b]
  std::vector<double> inv_EI;    // 1 / EI at the nodes
  std::vector<double> mass_per_length;
};

// A partition of [0, L] at every breakpoint (section ends, the given
// stations, joints) into graded pieces, ordered from the tip to the root.
struct Discretization {
  std::vector<double> breakpoints;  // sorted, unique, from 0 to L
  std::vector<Piece> pieces;
  // For each breakpoint, the index of the first piece starting there
  // (pieces.size() for the root breakpoint L).
  std::vector<int> first_piece;
  int order = 16;
};

// Points outside [0, L] are ignored; points within 1e-12 L of each other
// merge, a section end or joint keeping its own value.
Discretization Discretize(const BeamModel& model,
                          const std::vector<double>& points, int order = 16);

// Index of the breakpoint equal to x (within 1e-12 L), or -1.
int FindBreakpoint(const Discretization& d, double x, double length);
// The breakpoint within 1e-12 L of x, or x itself.
double SnapToBreakpoint(const Discretization& d, double x, double length);

}  // namespace sting
