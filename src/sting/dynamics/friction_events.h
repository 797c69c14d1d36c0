// The stick-slip logic of the transient that needs no model: the friction
// mode a DOF takes, when an event fires, the earliest event of a step, and
// the rates of a reduced model that a stop holds. TransientModel::Simulate
// (transient_run.cc) drives them; each is tested alone
// (tests/dynamics/friction_events_test.cc).
//
// A DOF k with friction (the report's Eq. 34, FCOF/FCOM: a force of
// capacity F_k opposing the motion) is in one of three modes: slipping
// forward (+1) or backward (-1), its friction force -mode F_k; or held (0),
// its acceleration zero and its friction whatever holds it, the reaction
// r_k = (M a - f)_k that the equations need, while |r_k| <= F_k. The run
// integrates within a fixed set of modes and stops at the first event:
//   - a slipping DOF stops when its velocity reverses, g = mode v_k <= 0;
//   - a held DOF breaks away when g = F_k - |r_k| < 0;
// located by bisection in the step's dense output.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace sting {

// The mode of a DOF at rest: held (0) where the friction can supply the
// holding force (|reaction| <= capacity), else slipping against it.
int ModeAtRest(double reaction, double capacity);

// The direction a DOF breaks away in: against the holding force it needed,
// -sign(reaction) (+1 for a zero reaction).
int SlipDirection(double reaction);

// Whether the event of a DOF in `mode` has fired at the value g of its
// event function (above): g <= 0 for a slipping DOF (a velocity reaching 0
// is a stop), g < 0 for a held one (a reaction exactly at the capacity
// still holds).
bool EventFired(int mode, double g);

// The earliest event in (ta, tb] among `candidates` (the DOFs whose event
// fired by tb), each located by bisection of fired(k, t) to 1e-11 of
// max(1, |t|) (at most 60 halvings); a located time bounds the search of
// the candidates after it, and a candidate that has not fired by then is
// skipped. `dof` is -1 when there are no candidates (then t = tb).
struct FrictionEvent {
  double t = 0.0;
  int dof = -1;
};
FrictionEvent EarliestEvent(double ta, double tb, const std::vector<int>& candidates,
                            const std::function<bool(int k, double t)>& fired);

// The rates of a reduced model (modal coordinates, mass-normalised modes)
// once the DOFs whose rows of the modes are `held_rows` are held: the
// orthogonal projection of `rate` on the null space of those rows, the
// smallest change in kinetic energy that zeroes their velocities.
Eigen::VectorXd HeldRates(const Eigen::MatrixXd& held_rows, const Eigen::VectorXd& rate);

}  // namespace sting
