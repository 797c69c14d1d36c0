// Ipopt behind a loadable module. The program and the libraries do not
// link Ipopt, whose libraries (MUMPS, SCOTCH, LAPACK, the Fortran runtime)
// would cost every command some 3 ms of start-up; the module
// `sting_ipopt.so` (ipopt_module.cc, linked with Ipopt) is loaded the first
// time an optimisation asks for Ipopt. What crosses between the two is this
// header alone: plain data and std::function, no Ipopt type.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sting {

// The problem in the unit box [0, 1]^n: minimise f(u) subject to
// g_j(u) <= 0 (= 0 where `equality`). Each function fills its array and
// returns false when the evaluation failed (Ipopt then stops).
struct IpoptNlp {
  int n = 0;
  std::vector<char> equality;  // one per constraint
  std::vector<double> start;   // n
  std::function<bool(const double* u, double* f)> objective;
  std::function<bool(const double* u, double* gradient)> objective_gradient;  // n
  std::function<bool(const double* u, double* g)> constraints;               // m
  std::function<bool(const double* u, double* jacobian)> constraint_jacobian;  // m x n, row by row
  double tolerance = 1e-8;
  int max_iterations = 3000;
};

struct IpoptOutcome {
  std::string status;     // Ipopt's ApplicationReturnStatus by name
  bool converged = false; // Solve_Succeeded or Solved_To_Acceptable_Level
  std::vector<double> u, multipliers;  // empty when Ipopt gave no solution
};

// The module's entry points, by these names: the solve, and the sizes of
// the two structures as the module was compiled, which must equal this
// program's (IpoptInterfaceSize) for the module to be used. The names
// carry the interface's version: change it with the structures.
inline constexpr const char* kIpoptEntryPoint = "sting_ipopt_solve_v1";
inline constexpr const char* kIpoptSizesEntryPoint = "sting_ipopt_sizes_v1";
using IpoptSolveFunction = void(const IpoptNlp& nlp, IpoptOutcome* outcome);
using IpoptInterfaceSizes = unsigned long();
inline unsigned long IpoptInterfaceSize() { return sizeof(IpoptNlp) * 1000 + sizeof(IpoptOutcome); }

}  // namespace sting
