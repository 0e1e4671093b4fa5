// Internal: what every Ipopt call of the arm planner shares.
#pragma once

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <mutex>

namespace ird::arm::detail {

/// MUMPS, Ipopt's linear solver in Debian, is not thread-safe (coin-or/Ipopt#733): one solve
/// at a time per process, under this mutex (also for creating and initialising applications).
std::mutex& ipopt_mutex();

/// An Ipopt application that prints nothing; callers add options and Initialize() it.
Ipopt::SmartPtr<Ipopt::IpoptApplication> quiet_ipopt();

/// A TNLP that counts Ipopt's iterations (both of the planner's Ipopt problems report them).
class CountingTnlp : public Ipopt::TNLP {
 public:
  int iterations = 0;
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    return true;
  }
};

}  // namespace ird::arm::detail
