#include "study_csv.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "ird/io/csv.hpp"
#include "ird/io/text_file.hpp"
#include "ird/studies/study_measures.hpp"

namespace ird {

namespace fs = std::filesystem;

namespace {

std::string factor_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// Mean of the non-empty numeric entries of a column, and their count.
std::pair<double, int> column_mean(const std::vector<std::vector<std::string>>& rows, int col,
                                   const std::vector<int>& which) {
  double sum = 0;
  int n = 0;
  for (int r : which) {
    const std::string& s = rows[r][col];
    if (s.empty()) continue;
    sum += std::stod(s);
    ++n;
  }
  return {n ? sum / n : std::nan(""), n};
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << x;
  return os.str();
}

}  // namespace

std::string merged_csv(const std::vector<StudyCell>& cells, DesignerModel m, JointNormaliser n,
                       const fs::path& cells_dir, const std::vector<std::string>& factor_names,
                       const std::vector<std::string>& features, std::ostream& report) {
  std::vector<std::string> env_union;
  std::vector<std::pair<const StudyCell*, std::vector<std::vector<std::string>>>> parts;
  for (const StudyCell& cell : cells) {
    if (cell.model != m) continue;
    const fs::path file = cells_dir / (cell.id + "-" + joint_normaliser_name(n) + ".csv");
    parts.push_back({&cell, parse_csv(read_text_file(file.string(), "a cell's CSV"), file.string())});
    for (const auto& e : cell.training_summary.at("environments"))
      if (!std::count(env_union.begin(), env_union.end(), e.get<std::string>()))
        env_union.push_back(e.get<std::string>());
  }
  std::vector<std::string> head = parse_csv(export_csv({}, env_union, features), "header")[0];
  // After the factors, the training set's numbers: each environment's feasible-set size and
  // the intersection's (what `ird analyze` regresses time on: H3, H4).
  std::string out = csv_line([&] {
    auto h = head;
    h.insert(h.end(), factor_names.begin(), factor_names.end());
    for (const auto& e : env_union) h.push_back("feasible_fraction_" + e);
    h.push_back("intersection_fraction");
    return h;
  }());
  const std::string label =
      std::string(designer_model_name(m)) + " designer, joint normaliser " + joint_normaliser_name(n);
  report << "\n## " << label
         << "\n\n| cell | condition | n | seconds | runs | slider events | reversals | regret nominal | "
            "regret augmented | regret risk-averse |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& part : parts) {
    const StudyCell* cell = part.first;
    const auto& rows = part.second;
    const auto& h = rows.at(0);
    std::map<std::string, int> col;
    for (std::size_t i = 0; i < h.size(); ++i) col[h[i]] = static_cast<int>(i);
    for (std::size_t r = 1; r < rows.size(); ++r) {
      std::vector<std::string> line;
      for (const auto& name : head) line.push_back(col.count(name) ? rows[r][col[name]] : "");
      for (const auto& f : factor_names) line.push_back(factor_text(cell->factors.at(f)));
      const json& set = cell->training_summary;
      for (const auto& e : env_union) {
        std::string fraction;
        const json& names = set.at("environments");
        for (std::size_t i = 0; i < names.size(); ++i)
          if (names[i].get<std::string>() == e) fraction = set.at("feasible")[i].dump();
        line.push_back(fraction);
      }
      line.push_back(set.at("intersection").dump());
      out += csv_line(line);
    }
    for (const char* cond : {"independent", "joint"}) {
      std::vector<int> which;
      for (std::size_t r = 1; r < rows.size(); ++r)
        if (rows[r][col["condition"]] == cond) which.push_back(static_cast<int>(r));
      auto mean = [&](const char* name, int digits) {
        return fixed(column_mean(rows, col[name], which).first, digits);
      };
      report << "| " << cell->id << " | " << cond << " | " << which.size() << " | " << mean("total_seconds", 1) << " | "
             << mean("runs_total", 1) << " | " << mean("slider_events", 1) << " | " << mean("reversals_total", 1)
             << " | " << mean("regret_nominal", 3) << " | " << mean("regret_augmented", 3) << " | "
             << mean("regret_risk_averse", 3) << " |\n";
    }
  }
  return out;
}

}  // namespace ird
