#include "ird/analysis/study_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ird/io/csv.hpp"
#include "ird/io/json_reader.hpp"
#include "ird/io/text_file.hpp"

namespace ird::analysis {

namespace {

const char* const kLikert[6] = {"q1", "q2", "q3", "q4", "q5", "q6"};
const char* const kRegretStates[] = {"pending", "running", "done", "failed"};

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// The per-environment and per-feature columns of the studio's export, and its optional ones
// (the participant's free-text comment): the studio's, not factors, and not required.
// Simulated studies add each environment's feasible-set size (feasible_fraction_<env>) and the
// intersection's (intersection_fraction): numbers of the training set, not factors (H3, H4
// regress on them).
bool studio_prefixed(const std::string& c) {
  return starts_with(c, "seconds_") || starts_with(c, "runs_") || starts_with(c, "reversals_") ||
         starts_with(c, "feasible_fraction_") || c == "comment" || c == "intersection_fraction";
}

// Levenshtein distance, to suggest the column a misspelt one was meant to be.
int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::optional<double> parse_number(const std::string& text, const std::string& where) {
  if (text.empty()) return std::nullopt;
  double x = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x))
    throw InputError(where + ": expected a number (or an empty field), got \"" + text + "\"");
  return x;
}

// Checks shared by both readers, on records already typed.
void check_records(StudyExport& e) {
  std::map<std::pair<std::string, std::string>, std::string> seen;
  std::map<std::string, const StudyRecord*> first_row;
  // Risk-averse regret is optional as a whole (a simulated study may not plan it), never per row.
  const StudyRecord* with_risk = nullptr;
  for (const StudyRecord& r : e.records)
    if (r.regret_state == "done" && r.regret_risk_averse && !with_risk) with_risk = &r;
  for (const StudyRecord& r : e.records) {
    const std::string at = e.source + ": " + r.row;
    if (r.participant.empty())
      throw InputError(at + ", column participant: expected a participant id, got an empty field");
    if (r.condition != "independent" && r.condition != "joint")
      throw InputError(at + ", column condition: expected \"independent\" or \"joint\", got \"" + r.condition + "\"");
    auto [it, fresh] = seen.emplace(std::make_pair(r.participant, r.condition), r.row);
    if (!fresh)
      throw InputError(at + ", column participant: participant \"" + r.participant +
                       "\" is listed twice for condition " + r.condition + " (first in " + it->second + ")");
    if (!r.regret_state.empty() &&
        std::find(std::begin(kRegretStates), std::end(kRegretStates), r.regret_state) == std::end(kRegretStates))
      throw InputError(at + ", column regret_state: expected pending, running, done, failed or empty, got \"" +
                       r.regret_state + "\"");
    if (r.regret_state == "done") {
      if (!r.regret_nominal) throw InputError(at + ", column regret_nominal: empty although regret_state is done");
      if (!r.regret_risk_averse && with_risk)
        throw InputError(at + ", column regret_risk_averse: empty although regret_state is done (" + with_risk->row +
                         " has one; leave it empty in every row when risk-averse regret was not measured)");
      if (r.condition == "joint" && !r.regret_augmented)
        throw InputError(at + ", column regret_augmented: empty although regret_state is done (joint)");
    }
    for (const auto& name : e.factor_names) {
      const std::string& level = r.factors.at(name);
      if (level.empty())
        throw InputError(at + ", column " + name + ": expected a level of factor " + name + ", got an empty field");
      auto f = first_row.find(r.participant);
      if (f != first_row.end() && f->second->factors.at(name) != level)
        throw InputError(at + ", column " + name + ": participant \"" + r.participant + "\" has " + name + " = \"" +
                         level + "\" here but \"" + f->second->factors.at(name) + "\" in " + f->second->row +
                         " (a between-subject factor is one level per participant)");
    }
    first_row.emplace(r.participant, &r);
  }
}

// Bounded, and failing at a NUL byte: `ird analyze /dev/zero` read forever (issue 15).
std::string read_text(const std::string& path) { return read_text_file(path, "a study export file"); }

}  // namespace

const std::vector<std::string>& studio_export_columns() {
  static const std::vector<std::string> columns{"study",
                                                "participant",
                                                "participant_index",
                                                "stage",
                                                "condition",
                                                "position",
                                                "started_at",
                                                "submitted_at",
                                                "total_seconds",
                                                "unattributed_seconds",
                                                "runs_total",
                                                "slider_events",
                                                "reversals_total",
                                                "regret_state",
                                                "regret_nominal",
                                                "regret_augmented",
                                                "regret_risk_averse",
                                                "sampler_status",
                                                "q1",
                                                "q2",
                                                "q3",
                                                "q4",
                                                "q5",
                                                "q6",
                                                "proxies"};
  return columns;
}

StudyExport parse_study_csv(const std::string& text, const std::string& where) {
  StudyExport e;
  e.source = where;
  auto records = parse_csv(text, where);
  // A trailing empty line is no record.
  while (!records.empty() && records.back().size() == 1 && records.back()[0].empty()) records.pop_back();
  if (records.empty()) throw InputError(where + ": empty file, expected a CSV study export with a header row");

  // 1. Header: every fixed column of the studio's export; any other names a factor.
  const std::vector<std::string>& head = records[0];
  std::map<std::string, int> column;
  for (std::size_t c = 0; c < head.size(); ++c) {
    if (head[c].empty()) throw InputError(where + ": row 1, column " + std::to_string(c + 1) + ": empty column name");
    if (!column.emplace(head[c], static_cast<int>(c)).second)
      throw InputError(where + ": row 1: column " + head[c] + " appears twice");
  }
  const auto& fixed = studio_export_columns();
  for (const std::string& name : fixed)
    if (!column.count(name)) {
      std::string hint;
      for (const std::string& h : head)
        if (!std::count(fixed.begin(), fixed.end(), h) && edit_distance(h, name) <= 2)
          hint = " (is \"" + h + "\" a misspelling of it?)";
      throw InputError(where + ": row 1: missing column " + name + hint +
                       "; expected the studio's export columns (docs/studio.md, \"Export\")");
    }
  for (const std::string& h : head)
    if (!std::count(fixed.begin(), fixed.end(), h) && !studio_prefixed(h)) e.factor_names.push_back(h);

  // 2. One typed record per data row.
  for (std::size_t r = 1; r < records.size(); ++r) {
    const auto& cells = records[r];
    const std::string row = "row " + std::to_string(r + 1);
    if (cells.size() != head.size())
      throw InputError(where + ": " + row + ": " + std::to_string(cells.size()) + " fields, expected " +
                       std::to_string(head.size()) + " (one per header column)");
    auto cell = [&](const std::string& name) -> const std::string& { return cells[column.at(name)]; };
    auto number = [&](const std::string& name) {
      return parse_number(cell(name), where + ": " + row + ", column " + name);
    };
    // Every numeric column of the studio's is checked, used or not: a bad one means a bad file.
    for (const std::string& h : head)
      if (h == "participant_index" || h == "position" || h == "unattributed_seconds" || h == "slider_events" ||
          h == "reversals_total" || (studio_prefixed(h) && h != "comment"))
        number(h);
    StudyRecord rec;
    rec.row = row;
    rec.participant = cell("participant");
    rec.condition = cell("condition");
    rec.stage = cell("stage");
    rec.regret_state = cell("regret_state");
    rec.total_seconds = number("total_seconds");
    rec.runs_total = number("runs_total");
    rec.regret_nominal = number("regret_nominal");
    rec.regret_augmented = number("regret_augmented");
    rec.regret_risk_averse = number("regret_risk_averse");
    std::array<int, 6> q{};
    int answered = 0;
    for (int i = 0; i < 6; ++i) {
      auto v = number(kLikert[i]);
      if (!v) continue;
      if (*v != std::floor(*v) || *v < 1 || *v > 7)
        throw InputError(where + ": " + row + ", column " + kLikert[i] + ": expected an integer 1..7, got \"" +
                         cell(kLikert[i]) + "\"");
      q[i] = static_cast<int>(*v);
      ++answered;
    }
    if (answered == 6)
      rec.likert = q;
    else if (answered > 0)
      for (int i = 0; i < 6; ++i)
        if (cell(kLikert[i]).empty())
          throw InputError(where + ": " + row + ", column " + kLikert[i] +
                           ": empty although other answers of the row are given (all six or none)");
    for (const auto& f : e.factor_names) rec.factors[f] = cell(f);
    for (const std::string& h : head)
      for (auto [prefix, into] : {std::pair{"seconds_", &rec.seconds}, std::pair{"feasible_fraction_", &rec.feasible}})
        if (starts_with(h, prefix))
          if (auto v = number(h)) (*into)[h.substr(std::string(prefix).size())] = *v;
    if (column.count("intersection_fraction")) rec.intersection = number("intersection_fraction");
    e.records.push_back(std::move(rec));
  }
  check_records(e);
  return e;
}

StudyExport parse_study_json(const json& doc, const std::string& where) {
  StudyExport e;
  e.source = where;
  if (!doc.is_object()) throw InputError(where + ": expected a JSON object (ird.study_export)");
  if (!doc.contains("format") || doc["format"] != "ird.study_export")
    throw InputError(where + ": format: expected \"ird.study_export\"");
  if (!doc.contains("rows")) throw InputError(where + ": rows: missing (expected an array of export rows)");
  const json& rows = require_array(doc["rows"], where + ": rows");
  static const std::set<std::string> known{"study",
                                           "participant",
                                           "participant_index",
                                           "stage",
                                           "condition",
                                           "position",
                                           "started_at",
                                           "submitted_at",
                                           "total_seconds",
                                           "seconds",
                                           "unattributed_seconds",
                                           "runs_total",
                                           "runs",
                                           "slider_events",
                                           "reversals_total",
                                           "reversals",
                                           "regret",
                                           "likert",
                                           "proxies",
                                           "comment",
                                           "feasible_fraction",
                                           "intersection_fraction"};
  // Factors: the fields beyond the studio's, in order of first appearance.
  for (const json& row : rows)
    if (row.is_object())
      for (const auto& [key, value] : row.items())
        if (!known.count(key) && !std::count(e.factor_names.begin(), e.factor_names.end(), key))
          e.factor_names.push_back(key);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row = "rows[" + std::to_string(i) + "]";
    const std::string at = where + ": " + row;
    const json& j = rows[i];
    if (!j.is_object()) throw InputError(at + ": expected an object");
    for (const char* key : {"participant", "condition", "total_seconds", "runs_total", "regret", "likert"})
      if (!j.contains(key)) throw InputError(at + ": missing field " + std::string(key));
    auto text = [&](const std::string& key) {
      if (!j.contains(key) || j[key].is_null()) return std::string();
      if (!j[key].is_string()) throw InputError(at + "." + key + ": expected a string");
      return j[key].get<std::string>();
    };
    auto number = [&](const json& v, const std::string& path) -> std::optional<double> {
      if (v.is_null()) return std::nullopt;
      if (!v.is_number()) throw InputError(path + ": expected a number or null, got " + std::string(v.type_name()));
      return require_number(v, path);
    };
    StudyRecord rec;
    rec.row = row;
    rec.participant = text("participant");
    rec.condition = text("condition");
    rec.stage = text("stage");
    rec.total_seconds = number(j["total_seconds"], at + ".total_seconds");
    rec.runs_total = number(j["runs_total"], at + ".runs_total");
    const json& regret = j["regret"];
    if (!regret.is_null()) {
      if (!regret.is_object()) throw InputError(at + ".regret: expected an object or null");
      if (!regret.contains("state") || !regret["state"].is_string())
        throw InputError(at + ".regret.state: expected a string");
      rec.regret_state = regret["state"].get<std::string>();
      auto field = [&](const char* key) {
        return regret.contains(key) ? number(regret[key], at + ".regret." + key) : std::nullopt;
      };
      rec.regret_nominal = field("nominal");
      rec.regret_augmented = field("augmented");
      rec.regret_risk_averse = field("risk_averse");
    }
    const json& likert = j["likert"];
    if (!likert.is_null()) {
      if (!likert.is_object()) throw InputError(at + ".likert: expected an object {q1..q6} or null");
      std::array<int, 6> q{};
      for (int k = 0; k < 6; ++k) {
        const std::string path = at + ".likert." + kLikert[k];
        if (!likert.contains(kLikert[k])) throw InputError(path + ": missing (all six answers or none)");
        const json& v = likert[kLikert[k]];
        if (!v.is_number_integer() || v.get<long>() < 1 || v.get<long>() > 7)
          throw InputError(path + ": expected an integer 1..7, got " + v.dump());
        q[k] = v.get<int>();
      }
      rec.likert = q;
    }
    // Per-environment numbers: {env: number or null}.
    for (auto [key, into] : {std::pair{"seconds", &rec.seconds}, std::pair{"feasible_fraction", &rec.feasible}}) {
      if (!j.contains(key) || j[key].is_null()) continue;
      if (!j[key].is_object()) throw InputError(at + "." + key + ": expected an object {environment: number} or null");
      for (const auto& [env, v] : j[key].items())
        if (auto x = number(v, at + "." + key + "." + env)) (*into)[env] = *x;
    }
    if (j.contains("intersection_fraction"))
      rec.intersection = number(j["intersection_fraction"], at + ".intersection_fraction");
    for (const auto& f : e.factor_names) {
      std::string level;
      if (j.contains(f)) {
        const json& v = j[f];
        if (v.is_string())
          level = v.get<std::string>();
        else if (v.is_number())
          level = v.dump();
        else if (!v.is_null())
          throw InputError(at + "." + f + ": expected a factor level (a string or a number)");
      }
      rec.factors[f] = level;
    }
    e.records.push_back(std::move(rec));
  }
  check_records(e);
  return e;
}

StudyExport read_study_csv(const std::string& path) { return parse_study_csv(read_text(path), path); }

StudyExport read_study_json(const std::string& path) { return parse_study_json(read_json_file(path), path); }

}  // namespace ird::analysis
