#include "bimanual/control/qp/qp_problem.hpp"

namespace bimanual::qp {

const char* toString(Status status) noexcept {
  switch (status) {
    case Status::kOptimal:
      return "optimal";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

}  // namespace bimanual::qp
