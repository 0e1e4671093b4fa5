// Study exports written inline, in the studio's CSV columns (docs/studio.md, "Export"), for
// the reader, analysis and CLI tests.
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ird::analysis::testing {

/// One participant × condition row; empty strings are "not available".
struct Row {
  std::string participant, condition;
  std::string total_seconds = "100", runs_total = "5";
  std::string regret_state = "done", nominal = "0.5", augmented = "", risk_averse = "0.4";
  std::vector<std::string> likert{"5", "3", "5", "4", "2", "3"};
  std::map<std::string, std::string> factors;
  std::string stage = "done";
};

inline std::string header(const std::vector<std::string>& factors, const std::vector<std::string>& envs = {"a", "b"}) {
  std::string h = "study,participant,participant_index,stage,condition,position,started_at,submitted_at,total_seconds";
  for (const auto& e : envs) h += ",seconds_" + e;
  h += ",unattributed_seconds,runs_total";
  for (const auto& e : envs) h += ",runs_" + e;
  h += ",slider_events,reversals_total,reversals_road,regret_state,regret_nominal,regret_augmented,regret_risk_averse,"
       "sampler_status,q1,q2,q3,q4,q5,q6,proxies";
  for (const auto& f : factors) h += "," + f;
  return h + "\r\n";
}

/// The CSV of `rows` with `factors` as extra columns (in that order), CRLF line ends.
inline std::string csv(const std::vector<Row>& rows, const std::vector<std::string>& factors = {}) {
  std::string out = header(factors);
  int index = 0;
  std::map<std::string, int> idx;
  for (const Row& r : rows) {
    if (!idx.count(r.participant)) idx[r.participant] = index++;
    std::ostringstream os;
    const bool joint = r.condition == "joint";
    os << "s1," << r.participant << "," << idx[r.participant] << "," << r.stage << "," << r.condition << ","
       << (joint ? 2 : 1) << ",2026-12-13T14:00:00.000Z,2026-12-13T14:05:00.000Z," << r.total_seconds << ","
       << (joint ? "" : "40") << "," << (joint ? "" : "50") << ",10," << r.runs_total << "," << (joint ? "" : "2")
       << "," << (joint ? "" : "3") << ",12,4,1," << r.regret_state << "," << r.nominal << "," << r.augmented << ","
       << r.risk_averse << "," << (r.regret_state == "done" ? "ok" : "");
    for (const auto& q : r.likert) os << "," << q;
    os << ",\"{\"\"format\"\": \"\"ird.proxies\"\"}\"";
    for (const auto& f : factors) os << "," << (r.factors.count(f) ? r.factors.at(f) : "");
    out += os.str() + "\r\n";
  }
  return out;
}

/// A participant's two rows with the given measures (joint's augmented regret set).
inline std::vector<Row> participant(const std::string& id, double t_ind, double t_joint, double regret_ind,
                                    double regret_joint, double regret_aug,
                                    const std::map<std::string, std::string>& factors = {}) {
  auto num = [](double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
  };
  Row a, b;
  a.participant = b.participant = id;
  a.condition = "independent";
  b.condition = "joint";
  a.total_seconds = num(t_ind);
  b.total_seconds = num(t_joint);
  a.nominal = num(regret_ind);
  b.nominal = num(regret_joint);
  b.augmented = num(regret_aug);
  a.risk_averse = num(regret_ind * 0.9);
  b.risk_averse = num(regret_aug * 0.9);
  a.factors = b.factors = factors;
  b.likert = {"3", "5", "2", "3", "5", "6"};
  return {a, b};
}

}  // namespace ird::analysis::testing
