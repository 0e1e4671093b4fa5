#include "ird/analysis/analysis.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>

namespace ird::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kConditions[2] = {"independent", "joint"};

// Likert items after reversal: Q2, Q5, Q6 are worded negatively, so 8 − x.
std::array<double, 6> scored_items(const std::array<int, 6>& q) {
  std::array<double, 6> s{};
  for (int i = 0; i < 6; ++i) s[i] = (i == 1 || i == 4 || i == 5) ? 8 - q[i] : q[i];
  return s;
}

bool as_number(const std::string& s, double& x) {
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(x);
}

// Why a participant's row of one condition cannot be analysed ("" when it can).
std::string incomplete(const StudyRecord& r) {
  std::vector<std::string> why;
  if (!r.total_seconds)
    why.push_back(r.condition + " not submitted (stage " + (r.stage.empty() ? "?" : r.stage) + ")");
  else if (r.regret_state != "done")
    why.push_back(r.condition + " regret not scored (regret_state " +
                  (r.regret_state.empty() ? "empty" : r.regret_state) + ")");
  if (!r.runs_total) why.push_back(r.condition + " runs_total empty");
  std::string s;
  for (const auto& w : why) s += (s.empty() ? "" : "; ") + w;
  return s;
}

double measure_value(int m, const StudyRecord& r) {
  switch (m) {
    case 0:
      return *r.total_seconds;
    case 1:
      return *r.runs_total;
    case 2:
      return *r.regret_nominal;
    // IRD-augmented: joint's augmented posterior against independent's (already IRD) nominal.
    case 3:
      return r.condition == "joint" ? *r.regret_augmented : *r.regret_nominal;
    case 4:  // empty in every row of a study that did not plan risk-averse
      return r.regret_risk_averse ? *r.regret_risk_averse : kNaN;
    default: {
      if (!r.likert) return kNaN;  // no questionnaire: left out of ease_of_use only
      return ease_of_use(*r.likert);
    }
  }
}

CellSummary summarize_cell(const std::vector<const Participant*>& ps, int m) {
  CellSummary c;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> v;
    for (const Participant* p : ps) v.push_back(p->values[m][k]);
    c.condition[k] = summarize(v);
  }
  const double joint = c.condition[1].mean, ind = c.condition[0].mean;
  c.relative_change = (c.condition[1].n > 0 && joint != 0) ? (joint - ind) / joint : kNaN;
  return c;
}

}  // namespace

const std::vector<MeasureInfo>& study_measures() {
  static const std::vector<MeasureInfo> m{{"total_seconds", "time (s)"},
                                          {"runs_total", "runs"},
                                          {"regret_nominal", "regret, nominal"},
                                          {"regret_augmented", "regret, IRD-augmented"},
                                          {"regret_risk_averse", "regret, risk-averse"},
                                          {"ease_of_use", "ease of use (1-7)"}};
  return m;
}

double ease_of_use(const std::array<int, 6>& answers) {
  double sum = 0;
  for (double v : scored_items(answers)) sum += v;
  return sum / 6;
}

void AnalysisOptions::check(const StudyExport& data) const {
  if (!factors_given) return;
  for (const std::string& f : factors)
    if (!std::count(data.factor_names.begin(), data.factor_names.end(), f)) {
      std::string known;
      for (const auto& n : data.factor_names) known += (known.empty() ? "" : ", ") + n;
      throw InputError("factors: \"" + f + "\" is not a factor column of " + data.source +
                       " (its factor columns: " + (known.empty() ? "none" : known) + ")");
    }
}

StudyAnalysis analyze_study(const StudyExport& data, const AnalysisOptions& options) {
  options.check(data);
  StudyAnalysis a;
  a.source = data.source;
  const int nm = static_cast<int>(study_measures().size());

  // 1. Group the rows by participant (first appearance order); keep complete participants.
  std::vector<std::string> order, unrated;
  std::map<std::string, std::array<const StudyRecord*, 2>> rows;
  for (const StudyRecord& r : data.records) {
    if (!rows.count(r.participant)) order.push_back(r.participant);
    rows[r.participant][r.condition == "joint"] = &r;
  }
  for (const std::string& id : order) {
    const auto& pair = rows[id];
    std::string why;
    for (int k = 0; k < 2; ++k) {
      std::string w = pair[k] ? incomplete(*pair[k]) : std::string("no ") + kConditions[k] + " row";
      if (!w.empty()) why += (why.empty() ? "" : "; ") + w;
    }
    if (!why.empty()) {
      a.excluded.emplace_back(id, why);
      continue;
    }
    Participant p;
    p.id = id;
    p.factors = pair[0]->factors;
    p.values.resize(nm);
    for (int m = 0; m < nm; ++m)
      for (int k = 0; k < 2; ++k) p.values[m][k] = measure_value(m, *pair[k]);
    for (const auto& [env, fraction] : pair[0]->feasible)
      if (auto it = pair[0]->seconds.find(env); it != pair[0]->seconds.end())
        p.feasible_seconds.push_back({fraction, it->second});
    p.intersection = pair[1]->intersection ? pair[1]->intersection : pair[0]->intersection;
    p.rated = pair[0]->likert && pair[1]->likert;
    if (p.rated)
      for (int k = 0; k < 2; ++k) p.likert[k] = *pair[k]->likert;
    else
      unrated.push_back(id);
    a.participants.push_back(std::move(p));
  }

  if (!unrated.empty()) {
    // The first ten by name (a simulated study has hundreds; `included` lists everyone).
    std::string ids;
    for (std::size_t i = 0; i < std::min<std::size_t>(unrated.size(), 10); ++i) ids += (i ? ", " : "") + unrated[i];
    if (unrated.size() > 10) ids += " and " + std::to_string(unrated.size() - 10) + " more";
    a.notes.push_back(std::to_string(unrated.size()) +
                      " participant(s) did not answer the questionnaire and are left out of "
                      "ease_of_use and Cronbach's alpha only: " +
                      ids);
  }

  // 2. Between factors: levels of the complete participants, numeric order when all are numbers.
  for (const std::string& name : data.factor_names) {
    if (options.factors_given && !std::count(options.factors.begin(), options.factors.end(), name)) {
      a.notes.push_back("column " + name + " is not a factor of this analysis (--factors)");
      continue;
    }
    Factor f{name, {}};
    for (const auto& p : a.participants)
      if (!std::count(f.levels.begin(), f.levels.end(), p.factors.at(name))) f.levels.push_back(p.factors.at(name));
    bool numeric = true;
    double x = 0;
    for (const auto& l : f.levels) numeric = numeric && as_number(l, x);
    if (numeric)
      std::stable_sort(f.levels.begin(), f.levels.end(), [](const std::string& u, const std::string& v) {
        double a1 = 0, b1 = 0;
        as_number(u, a1);
        as_number(v, b1);
        return a1 < b1;
      });
    if (f.levels.size() < 2) {
      a.notes.push_back("column " + name + " has " +
                        (f.levels.empty() ? "no level" : "one level (" + f.levels[0] + ")") +
                        " among the complete participants, so it is no factor of the design");
      continue;
    }
    a.factors.push_back(f);
  }
  const int nf = static_cast<int>(a.factors.size());
  for (auto& p : a.participants)
    for (const Factor& f : a.factors)
      p.levels.push_back(
          static_cast<int>(std::find(f.levels.begin(), f.levels.end(), p.factors.at(f.name)) - f.levels.begin()));
  // Between cells: every combination of levels, mixed radix with the last factor fastest.
  int between_cells = 1;
  for (const Factor& f : a.factors) between_cells *= static_cast<int>(f.levels.size());
  auto cell_of = [&](const std::vector<int>& l) {
    int c = 0;
    for (int f = 0; f < nf; ++f) c = c * static_cast<int>(a.factors[f].levels.size()) + l[f];
    return c;
  };
  auto levels_of = [&](int c) {
    std::vector<int> l(nf);
    for (int f = nf - 1; f >= 0; --f) {
      const int L = static_cast<int>(a.factors[f].levels.size());
      l[f] = c % L;
      c /= L;
    }
    return l;
  };
  auto level_map = [&](const std::vector<int>& l) {
    std::map<std::string, std::string> m;
    for (int f = 0; f < nf; ++f) m[a.factors[f].name] = a.factors[f].levels[l[f]];
    return m;
  };

  // 3. Per measure: summaries, mixed ANOVA, Tukey over condition × cells, planned contrasts.
  const int ease = nm - 1, risk = 4;
  for (int m = 0; m < nm; ++m) {
    // Everyone scored; for ease of use, those who answered the questionnaire; for risk-averse
    // regret, everyone when the study measured it (then every row has it), else no one.
    std::vector<const Participant*> ps;
    for (const auto& p : a.participants)
      if ((m != ease || p.rated) && (m != risk || !std::isnan(p.values[m][0]))) ps.push_back(&p);
    std::vector<std::vector<int>> ps_levels;
    for (const Participant* p : ps) ps_levels.push_back(p->levels);
    MeasureAnalysis ma;
    ma.measure = study_measures()[m].name;
    ma.overall = summarize_cell(ps, m);
    if (nf > 0)
      for (int c = 0; c < between_cells; ++c) {
        std::vector<const Participant*> in;
        for (const Participant* p : ps)
          if (cell_of(p->levels) == c) in.push_back(p);
        if (in.empty()) continue;
        CellSummary s = summarize_cell(in, m);
        s.level = level_map(levels_of(c));
        ma.cells.push_back(s);
      }
    std::vector<double> first, second;
    for (const Participant* p : ps) {
      first.push_back(p->values[m][0]);
      second.push_back(p->values[m][1]);
    }
    ma.anova = mixed_anova(first, second, a.factors, ps_levels);
    // Tukey: group = condition × between cell, condition first.
    std::vector<double> y;
    std::vector<int> group;
    for (const Participant* p : ps)
      for (int k = 0; k < 2; ++k) {
        y.push_back(p->values[m][k]);
        group.push_back(k * between_cells + cell_of(p->levels));
      }
    for (int g = 0; g < 2 * between_cells; ++g) {
      PosthocCell pc{level_map(levels_of(g % between_cells))};
      pc.level["condition"] = kConditions[g / between_cells];
      ma.posthoc_cells.push_back(pc);
    }
    ma.posthoc = tukey_hsd(y, group, 2 * between_cells);
    ma.contrasts.emplace_back(std::map<std::string, std::string>{}, paired_t(first, second));
    for (int f = 0; f < nf; ++f)
      for (std::size_t l = 0; l < a.factors[f].levels.size(); ++l) {
        std::vector<double> u, v;
        for (const Participant* p : ps)
          if (p->levels[f] == static_cast<int>(l)) {
            u.push_back(p->values[m][0]);
            v.push_back(p->values[m][1]);
          }
        ma.contrasts.emplace_back(std::map<std::string, std::string>{{a.factors[f].name, a.factors[f].levels[l]}},
                                  paired_t(u, v));
      }
    // Ease of use without a single answer: say why in the questionnaire's words.
    if ((m == ease || m == risk) && ps.empty() && !a.participants.empty()) {
      const std::string why = m == ease ? "no participant answered the questionnaire"
                                        : "no risk-averse regret in this export (the study did not plan it)";
      for (Effect& e : ma.anova) e.why = why;
      ma.posthoc.why = why;
      for (auto& c : ma.contrasts) c.second.why = why;
    }
    a.measures.push_back(std::move(ma));
  }

  // 4. Cronbach's α of the six (reversed) items: per condition and pooled over both.
  std::vector<const Participant*> rated;
  for (const auto& p : a.participants)
    if (p.rated) rated.push_back(&p);
  const int nr = static_cast<int>(rated.size());
  Matrix pooled(2 * nr, 6);
  for (int k = 0; k < 2; ++k) {
    Matrix items(nr, 6);
    for (int i = 0; i < nr; ++i) {
      const auto s = scored_items(rated[i]->likert[k]);
      for (int j = 0; j < 6; ++j) items(i, j) = pooled(k * nr + i, j) = s[j];
    }
    a.cronbach[kConditions[k]] = cronbach_alpha(items);
  }
  a.cronbach["pooled"] = cronbach_alpha(pooled);

  // 5. The paper's regressions (H3, H4) where their columns are present. H3: time per
  //    environment (independent) on the environment's feasible-set size, one point per
  //    participant × environment, as the paper fits it (F(1, 568)); H4: the joint condition's
  //    time on the intersection's size, one point per participant. Where the export has no such
  //    numbers (the studio's), a numeric factor column feasible_size / intersection_size is
  //    used instead, one point per participant.
  auto not_testable = [](RegressionResult& r, int n, const std::string& why) {
    r.fit = Regression{};
    r.fit.n = n;
    r.fit.slope = r.fit.intercept = r.fit.r2 = r.fit.F = r.fit.p = r.fit.df2 = kNaN;
    r.fit.why = why;
    r.x.clear();
    r.y.clear();
  };
  const int np = static_cast<int>(a.participants.size());
  auto numbers_for_all = [&](auto has) {
    int with = 0;
    for (const auto& p : a.participants) with += has(p) ? 1 : 0;
    return np > 0 && with == np ? 1 : with == 0 ? 0 : -1;  // all, none, some
  };
  const int h3 = numbers_for_all([](const Participant& p) { return !p.feasible_seconds.empty(); });
  const int h4 = numbers_for_all([](const Participant& p) { return p.intersection.has_value(); });
  if (h3 != 0) {
    RegressionResult r{"seconds_per_environment", "feasible_fraction", kConditions[0], {}, {}, {}};
    for (const auto& p : a.participants)
      for (const auto& [x, y] : p.feasible_seconds) r.x.push_back(x), r.y.push_back(y);
    if (h3 < 0)
      not_testable(r, np, "feasible_fraction_<env> is given for some participants only");
    else
      r.fit = linear_regression(r.x, r.y);
    a.regressions.push_back(std::move(r));
  }
  if (h4 != 0) {
    RegressionResult r{"total_seconds", "intersection_fraction", kConditions[1], {}, {}, {}};
    for (const auto& p : a.participants)
      if (p.intersection) r.x.push_back(*p.intersection), r.y.push_back(p.values[0][1]);
    if (h4 < 0)
      not_testable(r, np, "intersection_fraction is given for some participants only");
    else
      r.fit = linear_regression(r.x, r.y);
    a.regressions.push_back(std::move(r));
  }
  const std::pair<const char*, int> kRegressions[] = {{"feasible_size", 0}, {"intersection_size", 1}};
  for (const auto& [column, k] : kRegressions) {
    if ((k == 0 ? h3 : h4) != 0) continue;  // fitted on the training set's numbers above
    if (!std::count(data.factor_names.begin(), data.factor_names.end(), column)) continue;
    RegressionResult r{"total_seconds", column, kConditions[k], {}, {}, {}};
    std::string bad;
    for (const auto& p : a.participants) {
      double x = 0;
      if (!as_number(p.factors.at(column), x)) bad = p.factors.at(column);
      r.x.push_back(x);
      r.y.push_back(p.values[0][k]);
    }
    if (!bad.empty())
      not_testable(r, np,
                   std::string(column) + " is not numeric (level \"" + bad + "\"), so there is no regression on it");
    else
      r.fit = linear_regression(r.x, r.y);
    a.regressions.push_back(std::move(r));
  }
  return a;
}

namespace {

json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json summary_json(const Summary& s) {
  return {{"n", s.n}, {"mean", num(s.mean)}, {"sd", num(s.sd)}, {"sem", num(s.sem)}};
}

json cell_json(const CellSummary& c) {
  json j = json::object();
  if (!c.level.empty()) j["level"] = c.level;
  j["independent"] = summary_json(c.condition[0]);
  j["joint"] = summary_json(c.condition[1]);
  j["relative_change"] = num(c.relative_change);
  return j;
}

// {"status": "ok", numbers...} or {"status": "not_testable", "why": ...}.
void status(json& j, bool ok, const std::string& why) {
  j["status"] = ok ? "ok" : "not_testable";
  if (!ok) j["why"] = why;
}

}  // namespace

json analysis_json(const StudyAnalysis& a, const std::vector<std::string>& figures) {
  json j;
  j["format"] = "ird.analysis";
  j["source"] = a.source;
  j["participants"] = a.participants.size();
  json included = json::array();
  for (const auto& p : a.participants) included.push_back(p.id);
  j["included"] = included;
  json excluded = json::array();
  for (const auto& [id, why] : a.excluded) excluded.push_back({{"participant", id}, {"why", why}});
  j["excluded"] = excluded;
  json between = json::array();
  for (const Factor& f : a.factors) between.push_back({{"name", f.name}, {"levels", f.levels}});
  j["design"] = {{"within", {{"condition", {"independent", "joint"}}}}, {"between", between}};
  j["notes"] = a.notes;

  json measures = json::object(), anova = json::array(), posthoc = json::array(), contrasts = json::array();
  for (const MeasureAnalysis& m : a.measures) {
    json mj = cell_json(m.overall);
    if (!m.cells.empty()) {
      json cells = json::array();
      for (const auto& c : m.cells) cells.push_back(cell_json(c));
      mj["cells"] = cells;
    }
    measures[m.measure] = mj;
    for (const Effect& e : m.anova) {
      json ej = {{"measure", m.measure}, {"effect", e.name}};
      status(ej, e.ok, e.why);
      if (e.ok) {
        ej["F"] = e.F;
        ej["df1"] = e.df1;
        ej["df2"] = e.df2;
        ej["p"] = e.p;
        ej["eta2_partial"] = e.eta2_partial;
      }
      anova.push_back(ej);
    }
    if (!m.posthoc.ok) {
      json pj = {{"measure", m.measure}};
      status(pj, false, m.posthoc.why);
      posthoc.push_back(pj);
    }
    for (const Comparison& c : m.posthoc.pairs) {
      json pj = {{"measure", m.measure},
                 {"status", "ok"},
                 {"a", m.posthoc_cells[c.a].level},
                 {"b", m.posthoc_cells[c.b].level},
                 {"diff", c.diff},
                 {"q", c.q},
                 {"groups", m.posthoc.groups},
                 {"df", m.posthoc.df},
                 {"p_adjusted", c.p_adjusted}};
      posthoc.push_back(pj);
    }
    for (const auto& [level, t] : m.contrasts) {
      json cj = {{"measure", m.measure}, {"level", level}, {"n", t.n}};
      status(cj, t.ok, t.why);
      if (std::isfinite(t.mean_diff)) cj["mean_diff"] = t.mean_diff;
      if (t.ok) {
        cj["t"] = t.t;
        cj["df"] = t.df;
        cj["p"] = t.p;
      }
      contrasts.push_back(cj);
    }
  }
  j["measures"] = measures;
  j["anova"] = anova;
  j["posthoc"] = posthoc;
  j["contrasts"] = contrasts;

  json alpha = json::object(), n = json::object(), why = json::object();
  for (const char* k : {"independent", "joint", "pooled"}) {
    const Alpha& al = a.cronbach.at(k);
    alpha[k] = al.ok ? json(al.alpha) : json(nullptr);
    n[k] = al.n;
    if (!al.ok) why[k] = al.why;
  }
  j["likert"] = {{"items", {"q1", "8-q2", "q3", "q4", "8-q5", "8-q6"}}, {"cronbach_alpha", alpha}, {"n", n}};
  if (!why.empty()) j["likert"]["not_testable"] = why;

  json regressions = json::array();
  for (const RegressionResult& r : a.regressions) {
    json rj = {{"measure", r.measure}, {"on", r.on}, {"condition", r.condition}, {"n", r.fit.n}};
    status(rj, r.fit.ok, r.fit.why);
    for (const auto& [key, value] : {std::pair{"slope", r.fit.slope}, {"intercept", r.fit.intercept}, {"r2", r.fit.r2}})
      if (std::isfinite(value)) rj[key] = value;
    if (r.fit.ok) {
      rj["F"] = r.fit.F;
      rj["df1"] = r.fit.df1;
      rj["df2"] = r.fit.df2;
      rj["p"] = r.fit.p;
    }
    regressions.push_back(rj);
  }
  j["regressions"] = regressions;
  j["figures"] = figures;
  return j;
}

}  // namespace ird::analysis
