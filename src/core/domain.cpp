#include "ird/core/domain.hpp"

namespace ird {

namespace {
constexpr PlanStatus kStatuses[] = {PlanStatus::kOptimal, PlanStatus::kLocallyOptimal, PlanStatus::kNotConverged,
                                    PlanStatus::kInfeasible};
}  // namespace

const char* plan_status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOptimal:
      return "optimal";
    case PlanStatus::kLocallyOptimal:
      return "locally_optimal";
    case PlanStatus::kNotConverged:
      return "not_converged";
    case PlanStatus::kInfeasible:
      return "infeasible";
  }
  return "?";
}

PlanStatus parse_plan_status(const std::string& name, const std::string& where) {
  for (PlanStatus s : kStatuses)
    if (name == plan_status_name(s)) return s;
  throw InputError(where + ": expected \"optimal\", \"locally_optimal\", \"not_converged\" or \"infeasible\", got \"" +
                   name + "\"");
}

void PlanCounts::add(PlanStatus s, int n) {
  switch (s) {
    case PlanStatus::kOptimal:
      optimal += n;
      break;
    case PlanStatus::kLocallyOptimal:
      locally_optimal += n;
      break;
    case PlanStatus::kNotConverged:
      not_converged += n;
      break;
    case PlanStatus::kInfeasible:
      infeasible += n;
      break;
  }
}

PlanCounts& PlanCounts::operator+=(const PlanCounts& o) {
  optimal += o.optimal;
  locally_optimal += o.locally_optimal;
  not_converged += o.not_converged;
  infeasible += o.infeasible;
  return *this;
}

json PlanCounts::to_json() const {
  return {{"optimal", optimal},
          {"locally_optimal", locally_optimal},
          {"not_converged", not_converged},
          {"infeasible", infeasible}};
}

std::string PlanCounts::brief() const {
  if (all_converged()) return "";
  std::string s = std::to_string(not_converged + infeasible) + " of " + std::to_string(total()) + " plans:";
  if (not_converged) s += " " + std::to_string(not_converged) + " not converged";
  if (not_converged && infeasible) s += ",";
  if (infeasible) s += " " + std::to_string(infeasible) + " infeasible";
  return s;
}

}  // namespace ird
