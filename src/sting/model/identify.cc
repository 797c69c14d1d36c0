#include "sting/model/identify.h"

namespace sting {
namespace {

constexpr EnumName<IdentifyKind> kIdentifyKindNames[] = {
    {IdentifyKind::kFcof, "fcof"},
    {IdentifyKind::kFcom, "fcom"},
    {IdentifyKind::kCoulombForce, "coulomb_force"},
    {IdentifyKind::kCoulombMoment, "coulomb_moment"},
    {IdentifyKind::kViscousRatio, "viscous_ratio"},
    {IdentifyKind::kRayleighMass, "rayleigh_mass"},
    {IdentifyKind::kRayleighStiffness, "rayleigh_stiffness"},
    {IdentifyKind::kStiffnessScale, "stiffness_scale"},
    {IdentifyKind::kJointKTheta, "joint_k_theta"},
    {IdentifyKind::kJointKz, "joint_k_z"},
    {IdentifyKind::kTimeShift, "time_shift"},
    {IdentifyKind::kOffset, "offset"},
};
}  // namespace

bool IsDamping(IdentifyKind kind) {
  switch (kind) {
    case IdentifyKind::kFcof:
    case IdentifyKind::kFcom:
    case IdentifyKind::kCoulombForce:
    case IdentifyKind::kCoulombMoment:
    case IdentifyKind::kViscousRatio:
    case IdentifyKind::kRayleighMass:
    case IdentifyKind::kRayleighStiffness:
      return true;
    default:
      return false;
  }
}

bool IsStiffness(IdentifyKind kind) {
  return kind == IdentifyKind::kStiffnessScale || kind == IdentifyKind::kJointKTheta ||
         kind == IdentifyKind::kJointKz;
}

std::string ToString(TraceQuantity quantity) { return NameOf(kTraceQuantityNames, quantity); }

std::string ToString(IdentifyKind kind) { return NameOf(kIdentifyKindNames, kind); }

std::string ToString(DampingLaw law) { return NameOf(kDampingLawNames, law); }

}  // namespace sting
