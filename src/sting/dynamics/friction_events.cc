#include "sting/dynamics/friction_events.h"

#include <algorithm>
#include <cmath>

#include "sting/dynamics/transient.h"

namespace sting {

int ModeAtRest(double reaction, double capacity) {
  return std::fabs(reaction) <= capacity ? 0 : SlipDirection(reaction);
}

int SlipDirection(double reaction) { return reaction > 0 ? -1 : 1; }

bool EventFired(int mode, double g) { return mode != 0 ? g <= 0.0 : g < 0.0; }

FrictionEvent EarliestEvent(double ta, double tb, const std::vector<int>& candidates,
                            const std::function<bool(int k, double t)>& fired) {
  FrictionEvent event{tb, -1};
  for (int k : candidates) {
    double lo = ta, hi = event.t;
    // Is it before the earliest so far?
    if (hi < tb && !fired(k, hi)) continue;
    for (int it = 0; it < 60 && hi - lo > 1e-11 * std::max(1.0, std::fabs(hi)); ++it) {
      const double mid = 0.5 * (lo + hi);
      (fired(k, mid) ? hi : lo) = mid;
    }
    if (hi < event.t || event.dof < 0) event = {hi, k};
  }
  return event;
}

Eigen::VectorXd HeldRates(const Eigen::MatrixXd& held_rows, const Eigen::VectorXd& rate) {
  const Eigen::MatrixXd Z = NullSpace(held_rows);
  return Z * (Z.transpose() * rate);
}

}  // namespace sting
