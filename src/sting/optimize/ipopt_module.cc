// The loadable module `sting_ipopt.so`: Ipopt's TNLP over an IpoptNlp
// (ipopt_adapter.h). Built and linked with Ipopt alone; the optimiser
// loads it when an optimisation asks for Ipopt.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <sstream>
#include <string>

#include "sting/optimize/ipopt_adapter.h"

namespace sting {
namespace {

class AdapterTnlp : public Ipopt::TNLP {
 public:
  explicit AdapterTnlp(const IpoptNlp& nlp) : nlp_(nlp) {}
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.n;
    m = static_cast<Ipopt::Index>(nlp_.equality.size());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) x_l[i] = 0.0, x_u[i] = 1.0;
    for (Ipopt::Index j = 0; j < m; ++j) {
      g_l[j] = nlp_.equality[static_cast<std::size_t>(j)] ? 0.0 : -1e19;
      g_u[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    std::copy(nlp_.start.begin(), nlp_.start.begin() + n, x);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return nlp_.objective(x, &f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return nlp_.objective_gradient(x, g);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    return nlp_.constraints(x, g);
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* values) override {
    if (!values) {
      for (Ipopt::Index j = 0; j < m; ++j)
        for (Ipopt::Index i = 0; i < n; ++i) row[j * n + i] = j, col[j * n + i] = i;
      return true;
    }
    return nlp_.constraint_jacobian(x, values);
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    u_.assign(x, x + n);
    lambda_.assign(lambda, lambda + m);
  }
  std::vector<double> u_, lambda_;

 private:
  const IpoptNlp& nlp_;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_Status_" + std::to_string(static_cast<int>(s));
  }
}

}  // namespace
}  // namespace sting

extern "C" __attribute__((visibility("default"))) unsigned long sting_ipopt_sizes_v1() {
  return sting::IpoptInterfaceSize();
}

extern "C" __attribute__((visibility("default"))) void sting_ipopt_solve_v1(const sting::IpoptNlp& nlp,
                                                                            sting::IpoptOutcome* outcome) {
  Ipopt::SmartPtr<sting::AdapterTnlp> tnlp = new sting::AdapterTnlp(nlp);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  // No options file: the block's settings alone (an ipopt.opt in the
  // working folder would otherwise be read). The options are set after
  // the initialisation, which resets them.
  std::istringstream no_options;
  Ipopt::ApplicationReturnStatus status = app->Initialize(no_options);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", nlp.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_tol", std::max(nlp.tolerance, 1e-8));
  app->Options()->SetIntegerValue("max_iter", std::max(1, nlp.max_iterations));
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  outcome->status = sting::StatusName(status);
  outcome->converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  outcome->u = tnlp->u_;
  outcome->multipliers = tnlp->lambda_;
}
