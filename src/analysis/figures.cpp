#include "ird/analysis/figures.hpp"
#include "ird/io/xml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace ird::analysis {

namespace {

const char* const kColor[2] = {"#4e79a7", "#f28e2b"};  // independent, joint
const char* const kConditionName[2] = {"independent", "joint"};

std::string fmt(double x, int precision = 3) {
  if (!std::isfinite(x)) return "n/a";
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

std::string stars(double p) { return p < 0.001 ? "***" : p < 0.01 ? "**" : "*"; }

// A "nice" axis (steps of 1, 2 or 5 × 10^k) over [lo, hi], always including 0 for bars.
struct Axis {
  double lo = 0, hi = 1, step = 0.2;
};
Axis nice_axis(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) hi = lo + (lo == 0 ? 1 : std::abs(lo) * 0.1);
  double step = std::pow(10.0, std::floor(std::log10((hi - lo) / 4)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if ((hi - lo) / (f * step) <= 5) {
      step *= f;
      break;
    }
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, step};
}

// One plotting area inside an SVG: data coordinates to pixels, axes, bars, lines, text.
struct Panel {
  std::ostringstream& os;
  double x0, y0, w, h;  // pixel box of the plotting area
  Axis y;
  double xlo = 0, xhi = 1;
  double px(double x) const { return x0 + (x - xlo) / (xhi - xlo) * w; }
  double py(double v) const { return y0 + h - (v - y.lo) / (y.hi - y.lo) * h; }
  void frame(const std::string& title, const std::string& ylabel) {
    os << "<text x='" << x0 + w / 2 << "' y='" << y0 - 14 << "' text-anchor='middle' font-size='13' font-weight='bold'>"
       << xml_escape(title) << "</text>\n";
    for (double v = y.lo; v <= y.hi + y.step * 1e-6; v += y.step) {
      const double yy = py(v);
      os << "<line x1='" << x0 << "' x2='" << x0 + w << "' y1='" << yy << "' y2='" << yy << "' stroke='#e3e3e3'/>"
         << "<text x='" << x0 - 5 << "' y='" << yy + 4 << "' text-anchor='end'>"
         << fmt(std::abs(v) < y.step * 1e-9 ? 0 : v, 4) << "</text>\n";
    }
    os << "<line x1='" << x0 << "' x2='" << x0 << "' y1='" << y0 << "' y2='" << y0 + h << "' stroke='black'/>"
       << "<line x1='" << x0 << "' x2='" << x0 + w << "' y1='" << py(std::max(y.lo, 0.0)) << "' y2='"
       << py(std::max(y.lo, 0.0)) << "' stroke='black'/>\n";
    os << "<text transform='translate(" << x0 - 38 << "," << y0 + h / 2 << ") rotate(-90)' text-anchor='middle'>"
       << xml_escape(ylabel) << "</text>\n";
  }
  void whisker(double cx, double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return;
    os << "<line x1='" << cx << "' x2='" << cx << "' y1='" << py(lo) << "' y2='" << py(hi) << "' stroke='black'/>"
       << "<line x1='" << cx - 4 << "' x2='" << cx + 4 << "' y1='" << py(lo) << "' y2='" << py(lo)
       << "' stroke='black'/>"
       << "<line x1='" << cx - 4 << "' x2='" << cx + 4 << "' y1='" << py(hi) << "' y2='" << py(hi)
       << "' stroke='black'/>\n";
  }
  void bar(double cx, double bw, const Summary& s, int k) {
    if (!std::isfinite(s.mean)) return;
    const double base = py(std::clamp(0.0, y.lo, y.hi)), top = py(s.mean);
    os << "<rect x='" << cx - bw / 2 << "' y='" << std::min(base, top) << "' width='" << bw << "' height='"
       << std::abs(base - top) << "' fill='" << kColor[k] << "'><title>" << kConditionName[k] << ": " << fmt(s.mean)
       << " ± " << fmt(s.sem) << " (n = " << s.n << ")</title></rect>\n";
    if (std::isfinite(s.sem)) whisker(cx, s.mean - s.sem, s.mean + s.sem);
  }
  // A bracket over two bars with the significance stars.
  void bracket(double xa, double xb, double v, const std::string& label) {
    const double yy = py(v);
    os << "<path d='M" << xa << "," << yy + 6 << " V" << yy << " H" << xb << " V" << yy + 6
       << "' fill='none' stroke='black'/><text x='" << (xa + xb) / 2 << "' y='" << yy - 3
       << "' text-anchor='middle' font-size='14'>" << label << "</text>\n";
  }
};

std::string open_svg(double width, double height) {
  std::ostringstream os;
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height << "' viewBox='0 0 "
     << width << " " << height << "' font-family='sans-serif' font-size='11'>\n"
     << "<rect width='100%' height='100%' fill='white'/>\n";
  return os.str();
}

std::string legend(double x, double y) {
  std::ostringstream os;
  for (int k = 0; k < 2; ++k)
    os << "<rect x='" << x + 110 * k << "' y='" << y - 10 << "' width='12' height='12' fill='" << kColor[k]
       << "'/><text x='" << x + 110 * k + 17 << "' y='" << y << "'>" << kConditionName[k] << "</text>\n";
  return os.str();
}

// Upper end of mean + SEM over summaries (for the axis).
double top_of(const std::vector<Summary>& ss) {
  double hi = 0;
  for (const auto& s : ss)
    if (std::isfinite(s.mean)) hi = std::max(hi, s.mean + (std::isfinite(s.sem) ? s.sem : 0));
  return hi;
}
double bottom_of(const std::vector<Summary>& ss) {
  double lo = 0;
  for (const auto& s : ss)
    if (std::isfinite(s.mean)) lo = std::min(lo, s.mean - (std::isfinite(s.sem) ? s.sem : 0));
  return lo;
}

const Effect* condition_effect(const MeasureAnalysis& m) {
  for (const Effect& e : m.anova)
    if (e.name == "condition") return &e;
  return nullptr;
}

bool as_number(const std::string& s, double& x) {
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(x);
}

// conditions.svg: the paper's main-study layout.
Figure conditions_figure(const StudyAnalysis& a) {
  // Panels: time, runs, the three regrets grouped, ease of use.
  const std::vector<std::vector<int>> panels{{0}, {1}, {2, 3, 4}, {5}};
  const char* titles[] = {"time", "runs", "regret", "ease of use"};
  const char* ylabels[] = {"seconds", "planner runs", "regret (test environments)", "rating (1-7)"};
  const char* group_names[] = {"", "", "nominal", "IRD-augmented", "risk-averse", ""};
  const double ph = 230, top = 70, group_w = 90;
  std::ostringstream os;
  double x = 70, width = 70;
  for (const auto& p : panels) width += group_w * p.size() + 90;
  os << open_svg(width, top + ph + 60);
  os << "<text x='" << width / 2 << "' y='20' text-anchor='middle' font-size='15'>" << xml_escape(a.source) << ": "
     << a.participants.size()
     << " participants (mean ± SEM; * p &lt; .05, ** p &lt; .01, *** p &lt; .001, condition effect)"
     << "</text>\n"
     << legend(width / 2 - 100, 42);
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const auto& p = panels[pi];
    std::vector<Summary> ss;
    for (int m : p)
      for (int k = 0; k < 2; ++k) ss.push_back(a.measures[m].overall.condition[k]);
    Panel panel{os, x, top, group_w * p.size(), ph, nice_axis(bottom_of(ss), top_of(ss) * 1.18)};
    if (pi == 3) panel.y = {0, 7, 1};
    panel.frame(titles[pi], ylabels[pi]);
    for (std::size_t g = 0; g < p.size(); ++g) {
      const MeasureAnalysis& m = a.measures[p[g]];
      const double cx = x + group_w * (g + 0.5);
      for (int k = 0; k < 2; ++k) panel.bar(cx + (k ? 17 : -17), 30, m.overall.condition[k], k);
      if (*group_names[p[g]])
        os << "<text x='" << cx << "' y='" << top + ph + 16 << "' text-anchor='middle'>" << group_names[p[g]]
           << "</text>\n";
      const Effect* e = condition_effect(m);
      if (e && e->ok && e->p < a.alpha_level) {
        const double v = top_of({m.overall.condition[0], m.overall.condition[1]});
        panel.bracket(cx - 17, cx + 17, v + (panel.y.hi - panel.y.lo) * 0.05, stars(e->p));
      }
    }
    x += group_w * p.size() + 90;
  }
  os << "</svg>\n";
  return {"conditions.svg",
          "Per condition: time, planner runs, regret (nominal, IRD-augmented, risk-averse) and ease of use; bars are "
          "means, "
          "whiskers ±1 SEM, stars mark a significant condition effect of the mixed ANOVA.",
          os.str()};
}

// cells.svg: bars per cell of the between design (the 2×2 feasible-set × intersection layout).
Figure cells_figure(const StudyAnalysis& a) {
  const std::size_t cells = a.measures[0].cells.size();
  const double group_w = std::max(70.0, 26.0 * 2 + 20), pw = group_w * cells, ph = 200;
  const int cols = 3;
  const double cell_w = pw + 110, cell_h = ph + 110;
  const double width = cols * cell_w + 40, height = 70 + 2 * cell_h;
  std::ostringstream os;
  os << open_svg(width, height);
  std::string factors;
  for (const auto& f : a.factors) factors += (factors.empty() ? "" : " × ") + f.name;
  os << "<text x='" << width / 2 << "' y='20' text-anchor='middle' font-size='15'>per cell of " << xml_escape(factors)
     << " (mean ± SEM)</text>\n"
     << legend(width / 2 - 100, 42);
  for (std::size_t m = 0; m < a.measures.size(); ++m) {
    const MeasureAnalysis& ma = a.measures[m];
    std::vector<Summary> ss;
    for (const auto& c : ma.cells)
      for (int k = 0; k < 2; ++k) ss.push_back(c.condition[k]);
    const double x0 = 80 + (m % cols) * cell_w, y0 = 90 + (m / cols) * cell_h;
    Panel panel{os, x0, y0, pw, ph, nice_axis(bottom_of(ss), top_of(ss) * 1.05)};
    panel.frame(study_measures()[m].label, study_measures()[m].name);
    for (std::size_t c = 0; c < ma.cells.size(); ++c) {
      const double cx = x0 + group_w * (c + 0.5);
      for (int k = 0; k < 2; ++k) panel.bar(cx + (k ? 13 : -13), 24, ma.cells[c].condition[k], k);
      int line = 0;
      for (const auto& [f, l] : ma.cells[c].level)
        os << "<text x='" << cx << "' y='" << y0 + ph + 14 + 12 * line++ << "' text-anchor='middle' font-size='10'>"
           << xml_escape(f) << "=" << xml_escape(l) << "</text>\n";
    }
  }
  os << "</svg>\n";
  return {"cells.svg", "Per cell of the between-subject design: each measure's mean ± SEM per condition.", os.str()};
}

// sweep_<factor>.svg: a line per condition over a numeric factor's levels.
Figure sweep_figure(const StudyAnalysis& a, int f) {
  const Factor& factor = a.factors[f];
  std::vector<double> xs;
  for (const auto& l : factor.levels) {
    double v = 0;
    as_number(l, v);
    xs.push_back(v);
  }
  const double pw = 220, ph = 170, cell_w = pw + 100, cell_h = ph + 90;
  const int cols = 3;
  const double width = cols * cell_w + 40, height = 70 + 2 * cell_h;
  std::ostringstream os;
  os << open_svg(width, height);
  os << "<text x='" << width / 2 << "' y='20' text-anchor='middle' font-size='15'>measures over "
     << xml_escape(factor.name) << " (mean ± SEM)</text>\n"
     << legend(width / 2 - 100, 42);
  for (std::size_t m = 0; m < a.measures.size(); ++m) {
    // Summaries per level and condition, over every participant with that level.
    std::vector<std::array<Summary, 2>> per(factor.levels.size());
    std::vector<Summary> ss;
    for (std::size_t l = 0; l < factor.levels.size(); ++l)
      for (int k = 0; k < 2; ++k) {
        std::vector<double> v;
        for (const auto& p : a.participants)
          if (p.levels[f] == static_cast<int>(l) && std::isfinite(p.values[m][k])) v.push_back(p.values[m][k]);
        per[l][k] = summarize(v);
        ss.push_back(per[l][k]);
      }
    const double x0 = 80 + (m % cols) * cell_w, y0 = 90 + (m / cols) * cell_h;
    Panel panel{os, x0, y0, pw, ph, nice_axis(bottom_of(ss), top_of(ss) * 1.05)};
    const double span = xs.back() - xs.front();
    panel.xlo = xs.front() - 0.08 * span;
    panel.xhi = xs.back() + 0.08 * span;
    panel.frame(study_measures()[m].label, study_measures()[m].name);
    for (std::size_t l = 0; l < xs.size(); ++l)
      os << "<text x='" << panel.px(xs[l]) << "' y='" << y0 + ph + 14 << "' text-anchor='middle'>"
         << xml_escape(factor.levels[l]) << "</text>\n";
    os << "<text x='" << x0 + pw / 2 << "' y='" << y0 + ph + 30 << "' text-anchor='middle'>" << xml_escape(factor.name)
       << "</text>\n";
    for (int k = 0; k < 2; ++k) {
      std::string d;
      for (std::size_t l = 0; l < xs.size(); ++l) {
        if (!std::isfinite(per[l][k].mean)) continue;
        const double cx = panel.px(xs[l]) + (k ? 3 : -3);  // a small offset keeps whiskers apart
        d += (d.empty() ? "M" : " L") + fmt(cx, 6) + "," + fmt(panel.py(per[l][k].mean), 6);
        if (std::isfinite(per[l][k].sem))
          panel.whisker(cx, per[l][k].mean - per[l][k].sem, per[l][k].mean + per[l][k].sem);
        os << "<circle cx='" << cx << "' cy='" << panel.py(per[l][k].mean) << "' r='3' fill='" << kColor[k]
           << "'><title>" << kConditionName[k] << ", " << xml_escape(factor.name) << " = "
           << xml_escape(factor.levels[l]) << ": " << fmt(per[l][k].mean) << " ± " << fmt(per[l][k].sem)
           << " (n = " << per[l][k].n << ")</title></circle>\n";
      }
      os << "<path d='" << d << "' fill='none' stroke='" << kColor[k] << "' stroke-width='2'/>\n";
    }
  }
  os << "</svg>\n";
  return {"sweep_" + factor.name + ".svg",
          "Each measure over " + factor.name + ": a line per condition, whiskers ±1 SEM.", os.str()};
}

// scatter_<column>.svg: a measure against a factor column with the least-squares line.
Figure scatter_figure(const RegressionResult& r) {
  const double width = 460, height = 340, x0 = 70, y0 = 50, pw = 360, ph = 230;
  std::ostringstream os;
  os << open_svg(width, height);
  os << "<text x='" << width / 2 << "' y='22' text-anchor='middle' font-size='14'>" << xml_escape(r.measure) << " ("
     << xml_escape(r.condition) << ") against " << xml_escape(r.on) << "</text>\n";
  const auto [xmin, xmax] = std::minmax_element(r.x.begin(), r.x.end());
  const auto [ymin, ymax] = std::minmax_element(r.y.begin(), r.y.end());
  Axis xa = nice_axis(*xmin, *xmax);
  Panel panel{os, x0, y0, pw, ph, nice_axis(std::min(0.0, *ymin), *ymax)};
  panel.xlo = xa.lo;
  panel.xhi = xa.hi;
  panel.frame("", r.measure);
  for (double v = xa.lo; v <= xa.hi + xa.step * 1e-6; v += xa.step)
    os << "<text x='" << panel.px(v) << "' y='" << y0 + ph + 15 << "' text-anchor='middle'>" << fmt(v, 4)
       << "</text>\n";
  os << "<text x='" << x0 + pw / 2 << "' y='" << y0 + ph + 32 << "' text-anchor='middle'>" << xml_escape(r.on)
     << "</text>\n";
  const int k = r.condition == "joint";
  for (std::size_t i = 0; i < r.x.size(); ++i)
    os << "<circle cx='" << panel.px(r.x[i]) << "' cy='" << panel.py(r.y[i]) << "' r='3.5' fill='" << kColor[k]
       << "' fill-opacity='0.75'/>\n";
  if (std::isfinite(r.fit.slope)) {
    os << "<line x1='" << panel.px(xa.lo) << "' y1='" << panel.py(r.fit.intercept + r.fit.slope * xa.lo) << "' x2='"
       << panel.px(xa.hi) << "' y2='" << panel.py(r.fit.intercept + r.fit.slope * xa.hi)
       << "' stroke='black' stroke-width='1.5'/>\n";
    os << "<text x='" << x0 + pw - 4 << "' y='" << y0 + 12 << "' text-anchor='end'>slope " << fmt(r.fit.slope)
       << ", R² " << fmt(r.fit.r2) << (r.fit.ok ? ", p = " + fmt(r.fit.p, 2) : "") << "</text>\n";
  }
  os << "</svg>\n";
  return {"scatter_" + r.on + ".svg",
          "Time in the " + r.condition + " condition against " + r.on +
              (r.measure == "seconds_per_environment" ? ", one point per participant and environment"
                                                      : ", one point per participant") +
              ", with the regression line.",
          os.str()};
}

}  // namespace

std::vector<Figure> study_figures(const StudyAnalysis& a) {
  std::vector<Figure> figures{conditions_figure(a)};
  if (!a.factors.empty() && !a.measures[0].cells.empty()) figures.push_back(cells_figure(a));
  for (std::size_t f = 0; f < a.factors.size(); ++f) {
    bool numeric = true;
    double x = 0;
    for (const auto& l : a.factors[f].levels) numeric = numeric && as_number(l, x);
    if (numeric) figures.push_back(sweep_figure(a, static_cast<int>(f)));
  }
  for (const auto& r : a.regressions)
    if (r.x.size() >= 2) figures.push_back(scatter_figure(r));
  return figures;
}

}  // namespace ird::analysis
