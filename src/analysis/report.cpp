#include "ird/analysis/report.hpp"
#include "ird/io/xml.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ird::analysis {

namespace {

std::string fmt(double x, int precision = 4) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

// p as papers print it: "< .0001" below that, else three decimals.
std::string fmt_p(double p) {
  if (!std::isfinite(p)) return "–";
  if (p < 1e-4) return "&lt; .0001";
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.4f" : "%.3f", p);
  const std::string s = buf;
  return s[0] == '0' ? s.substr(1) : s;
}

std::string level_text(const std::map<std::string, std::string>& level) {
  if (level.empty()) return "all";
  std::string s;
  for (const auto& [f, l] : level) s += (s.empty() ? "" : ", ") + f + " = " + l;
  return s;
}

std::string mean_sem(const Summary& s) {
  if (s.n == 0) return "–";
  return fmt(s.mean) + (std::isfinite(s.sem) ? " ± " + fmt(s.sem, 3) : "") + " <span class=n>(" + std::to_string(s.n) +
         ")</span>";
}

}  // namespace

std::string report_html(const StudyAnalysis& a, const std::vector<Figure>& figures) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>Study analysis: " << xml_escape(a.source)
     << "</title>\n<style>\n"
        "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#111}\n"
        "table{border-collapse:collapse;margin:.5em 0 1.5em}th,td{border-bottom:1px solid #ccc;padding:3px 8px;"
        "text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}.n{color:#666;font-size:90%}\n"
        ".sig{font-weight:bold}figure{margin:1em 0;break-inside:avoid}figure svg{max-width:100%;height:auto}\n"
        "figcaption{font-size:90%;color:#333}h2{border-bottom:2px solid #333;margin-top:1.5em}\n"
        "@media "
        "print{body{max-width:none;margin:0}h2{break-after:avoid}table{break-inside:auto}tr{break-inside:avoid}}\n"
        "</style></head><body>\n";
  os << "<h1>Study analysis</h1>\n<p>Export <code>" << xml_escape(a.source) << "</code>: <b>" << a.participants.size()
     << "</b> complete participants";
  if (!a.factors.empty()) {
    os << "; between-subject factors ";
    for (std::size_t f = 0; f < a.factors.size(); ++f) {
      os << (f ? ", " : "") << "<code>" << xml_escape(a.factors[f].name) << "</code> (";
      for (std::size_t l = 0; l < a.factors[f].levels.size(); ++l)
        os << (l ? ", " : "") << xml_escape(a.factors[f].levels[l]);
      os << ")";
    }
  }
  os << ". Condition (independent / joint) is within subjects. Significance level " << a.alpha_level
     << ". Methods: <code>docs/analysis.md</code> of ird.</p>\n";
  if (!a.excluded.empty()) {
    os << "<h2>Excluded participants</h2>\n<table><tr><th class=l>participant</th><th class=l>why</th></tr>\n";
    for (const auto& [id, why] : a.excluded)
      os << "<tr><td class=l>" << xml_escape(id) << "</td><td class=l>" << xml_escape(why) << "</td></tr>\n";
    os << "</table>\n";
  }
  for (const auto& note : a.notes) os << "<p class=n>Note: " << xml_escape(note) << ".</p>\n";

  // Summaries.
  os << "<h2>Measures per condition</h2>\n<p class=n>mean ± SEM (n); relative change = (joint − independent) / "
        "joint.</p>\n"
        "<table><tr><th class=l>measure</th><th class=l>cell</th><th>independent</th><th>joint</th><th>relative "
        "change</th></tr>\n";
  for (const auto& m : a.measures) {
    auto row = [&](const CellSummary& c) {
      os << "<tr><td class=l>" << xml_escape(m.measure) << "</td><td class=l>" << xml_escape(level_text(c.level))
         << "</td><td>" << mean_sem(c.condition[0]) << "</td><td>" << mean_sem(c.condition[1]) << "</td><td>"
         << fmt(c.relative_change, 3) << "</td></tr>\n";
    };
    row(m.overall);
    for (const auto& c : m.cells) row(c);
  }
  os << "</table>\n";

  // ANOVA.
  os << "<h2>Mixed ANOVA</h2>\n<p class=n>Condition within subjects, participant as random effect, between-subject "
        "factors crossed (Type III sums of squares).</p>\n<table><tr><th class=l>measure</th><th class=l>effect</th>"
        "<th>F</th><th>df</th><th>p</th><th>partial η²</th></tr>\n";
  for (const auto& m : a.measures)
    for (const auto& e : m.anova) {
      os << "<tr" << (e.ok && e.p < a.alpha_level ? " class=sig" : "") << "><td class=l>" << xml_escape(m.measure)
         << "</td><td class=l>" << xml_escape(e.name) << "</td>";
      if (e.ok)
        os << "<td>" << fmt(e.F) << "</td><td>(" << fmt(e.df1) << ", " << fmt(e.df2) << ")</td><td>" << fmt_p(e.p)
           << "</td><td>" << fmt(e.eta2_partial, 3) << "</td>";
      else
        os << "<td class=l colspan=4>not testable: " << xml_escape(e.why) << "</td>";
      os << "</tr>\n";
    }
  os << "</table>\n";

  // Planned contrasts.
  os << "<h2>Planned contrasts: independent vs joint</h2>\n<p class=n>Paired t of independent − joint per level of "
        "each between-subject factor.</p>\n<table><tr><th class=l>measure</th><th class=l>level</th><th>n</th>"
        "<th>mean difference</th><th>t</th><th>df</th><th>p</th></tr>\n";
  for (const auto& m : a.measures)
    for (const auto& [level, t] : m.contrasts) {
      os << "<tr" << (t.ok && t.p < a.alpha_level ? " class=sig" : "") << "><td class=l>" << xml_escape(m.measure)
         << "</td><td class=l>" << xml_escape(level_text(level)) << "</td><td>" << t.n << "</td><td>"
         << fmt(t.mean_diff) << "</td>";
      if (t.ok)
        os << "<td>" << fmt(t.t) << "</td><td>" << fmt(t.df) << "</td><td>" << fmt_p(t.p) << "</td>";
      else
        os << "<td class=l colspan=3>not testable: " << xml_escape(t.why) << "</td>";
      os << "</tr>\n";
    }
  os << "</table>\n";

  // Tukey.
  os << "<h2>Tukey HSD over the cells</h2>\n<p class=n>Every pair of cells condition × between levels; q is the "
        "studentized range, p adjusted for all pairs.</p>\n<table><tr><th class=l>measure</th><th class=l>a</th>"
        "<th class=l>b</th><th>a − b</th><th>q</th><th>p adjusted</th></tr>\n";
  for (const auto& m : a.measures) {
    if (!m.posthoc.ok) {
      os << "<tr><td class=l>" << xml_escape(m.measure)
         << "</td><td class=l colspan=5>not testable: " << xml_escape(m.posthoc.why) << "</td></tr>\n";
      continue;
    }
    for (const auto& c : m.posthoc.pairs)
      os << "<tr" << (c.p_adjusted < a.alpha_level ? " class=sig" : "") << "><td class=l>" << xml_escape(m.measure)
         << "</td><td class=l>" << xml_escape(level_text(m.posthoc_cells[c.a].level)) << "</td><td class=l>"
         << xml_escape(level_text(m.posthoc_cells[c.b].level)) << "</td><td>" << fmt(c.diff) << "</td><td>" << fmt(c.q)
         << "</td><td>" << fmt_p(c.p_adjusted) << "</td></tr>\n";
  }
  os << "</table>\n";

  // Likert and regressions.
  os << "<h2>Ease-of-use scale</h2>\n<p class=n>Mean of Q1–Q6 with Q2, Q5, Q6 reversed (8 − x); Cronbach's α of the "
        "six "
        "items.</p>\n<table><tr><th class=l>responses</th><th>n</th><th>α</th></tr>\n";
  for (const char* k : {"independent", "joint", "pooled"}) {
    const Alpha& al = a.cronbach.at(k);
    os << "<tr><td class=l>" << k << "</td><td>" << al.n << "</td><td>"
       << (al.ok ? fmt(al.alpha, 3) : "not testable: " + xml_escape(al.why)) << "</td></tr>\n";
  }
  os << "</table>\n";
  if (!a.regressions.empty()) {
    os << "<h2>Regressions</h2>\n<table><tr><th class=l>measure</th><th class=l>on</th><th "
          "class=l>condition</th><th>n</th>"
          "<th>slope</th><th>intercept</th><th>R²</th><th>F</th><th>p</th></tr>\n";
    for (const auto& r : a.regressions) {
      os << "<tr><td class=l>" << xml_escape(r.measure) << "</td><td class=l>" << xml_escape(r.on)
         << "</td><td class=l>" << xml_escape(r.condition) << "</td><td>" << r.fit.n << "</td>";
      if (r.fit.ok)
        os << "<td>" << fmt(r.fit.slope) << "</td><td>" << fmt(r.fit.intercept) << "</td><td>" << fmt(r.fit.r2, 3)
           << "</td><td>F(1, " << fmt(r.fit.df2) << ") = " << fmt(r.fit.F) << "</td><td>" << fmt_p(r.fit.p) << "</td>";
      else
        os << "<td class=l colspan=5>not testable: " << xml_escape(r.fit.why) << "</td>";
      os << "</tr>\n";
    }
    os << "</table>\n";
  }

  // Figures, inline.
  os << "<h2>Figures</h2>\n";
  for (const auto& f : figures) {
    const auto start = f.svg.find("<svg");
    os << "<figure>" << f.svg.substr(start == std::string::npos ? 0 : start) << "<figcaption><code>"
       << xml_escape(f.file) << "</code>: " << xml_escape(f.caption) << "</figcaption></figure>\n";
  }
  os << "</body></html>\n";
  return os.str();
}

}  // namespace ird::analysis
