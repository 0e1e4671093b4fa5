#include "ird/io/plot.hpp"
#include "ird/io/xml.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ird {

namespace {

const char* kPalette[] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#b07aa1", "#edc948"};

std::string fmt(double x, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

}  // namespace

std::string regret_svg(const RegretReport& report, const std::string& title) {
  const int n = static_cast<int>(report.policies.size());
  const double width = 120.0 * n + 120, height = 380, left = 70, bottom = 300, top = 50;
  Vector mean = report.mean(), sd = report.sd();
  // Whiskers span ±1 sd, clipped to the observed range (regret is often ≥ 0 by construction).
  // Infeasible plans have no regret (NaN): left out, as in the mean; a policy without any
  // feasible plan draws an empty bar at 0.
  Vector lo(n), hi(n);
  for (int p = 0; p < n; ++p) {
    double col_min = INFINITY, col_max = -INFINITY;
    for (Eigen::Index t = 0; t < report.regret.rows(); ++t)
      if (std::isfinite(report.regret(t, p)))
        col_min = std::min(col_min, report.regret(t, p)), col_max = std::max(col_max, report.regret(t, p));
    if (!std::isfinite(mean[p])) mean[p] = 0, sd[p] = 0, col_min = col_max = 0;
    if (!std::isfinite(sd[p])) sd[p] = 0;
    lo[p] = std::max(mean[p] - sd[p], col_min);
    hi[p] = std::min(mean[p] + sd[p], col_max);
  }
  // Axis from a "nice" step (1, 2 or 5 × 10^k) covering [min(0, lo), hi].
  double raw_min = std::min(0.0, n ? lo.minCoeff() : 0.0), raw_max = std::max(1e-9, n ? hi.maxCoeff() : 1.0);
  if (raw_min > -1e-9 * raw_max) raw_min = 0;  // rounding noise of an exact planner's zero regret
  double step = std::pow(10.0, std::floor(std::log10((raw_max - raw_min) / 4)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if ((raw_max - raw_min) / (f * step) <= 5) {
      step *= f;
      break;
    }
  const double ymin = std::floor(raw_min / step) * step, ymax = std::ceil(raw_max / step) * step;
  const int ticks = static_cast<int>(std::lround((ymax - ymin) / step));
  auto y = [&](double v) { return bottom - (v - ymin) / (ymax - ymin) * (bottom - top); };
  std::ostringstream os;
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
     << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  os << "<text x='" << width / 2 << "' y='24' text-anchor='middle' font-size='15'>" << xml_escape(title) << "</text>\n";
  // Axis with a tick per step.
  os << "<line x1='" << left << "' y1='" << top << "' x2='" << left << "' y2='" << bottom << "' stroke='black'/>\n";
  for (int t = 0; t <= ticks; ++t) {
    double v = ymin + step * t;
    os << "<line x1='" << left - 4 << "' x2='" << width - 20 << "' y1='" << y(v) << "' y2='" << y(v)
       << "' stroke='#ddd'/><text x='" << left - 8 << "' y='" << y(v) + 4 << "' text-anchor='end'>" << fmt(v)
       << "</text>\n";
  }
  os << "<text transform='translate(18," << (top + bottom) / 2 << ") rotate(-90)' text-anchor='middle'>"
     << "regret (mean, ±1 sd)</text>\n";
  // Bars with whiskers and labels.
  for (int p = 0; p < n; ++p) {
    double x = left + 30 + 120.0 * p, w = 70;
    os << "<rect x='" << x << "' y='" << std::min(y(mean[p]), y(0)) << "' width='" << w << "' height='"
       << std::abs(y(0) - y(mean[p])) << "' fill='" << kPalette[p % 7] << "'><title>" << xml_escape(report.policies[p])
       << ": " << fmt(mean[p]) << " ± " << fmt(sd[p]) << "</title></rect>\n";
    double cx = x + w / 2;
    os << "<line x1='" << cx << "' x2='" << cx << "' y1='" << y(lo[p]) << "' y2='" << y(hi[p])
       << "' stroke='black'/>\n";
    os << "<text x='" << cx << "' y='" << y(mean[p]) - 6 << "' text-anchor='middle'>" << fmt(mean[p]) << "</text>\n";
    // Wrap long policy names at the comma.
    std::string name = report.policies[p], second;
    auto comma = name.find(", ");
    if (comma != std::string::npos) second = name.substr(comma + 2), name = name.substr(0, comma);
    os << "<text x='" << cx << "' y='" << bottom + 18 << "' text-anchor='middle'>" << xml_escape(name) << "</text>\n";
    if (!second.empty())
      os << "<text x='" << cx << "' y='" << bottom + 33 << "' text-anchor='middle'>" << xml_escape(second)
         << "</text>\n";
  }
  os << "</svg>\n";
  return os.str();
}

std::string posterior_svg(const std::vector<std::string>& features, const std::vector<NamedDraws>& posteriors,
                          const Vector& truth, const Box& box, const std::string& title) {
  const int k = static_cast<int>(features.size()), bins = 30;
  const double pw = 220, ph = 150, gap = 30, top = 60;
  const double width = k * (pw + gap) + gap, height = top + ph + 70;
  std::ostringstream os;
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
     << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' fill='white'/>\n";
  os << "<text x='" << width / 2 << "' y='22' text-anchor='middle' font-size='15'>" << xml_escape(title) << "</text>\n";
  // Legend.
  for (std::size_t q = 0; q < posteriors.size(); ++q)
    os << "<rect x='" << gap + 200.0 * q << "' y='32' width='12' height='12' fill='" << kPalette[q % 7]
       << "' opacity='0.6'/><text x='" << gap + 200.0 * q + 16 << "' y='42'>" << xml_escape(posteriors[q].label)
       << "</text>\n";
  os << "<line x1='" << gap + 200.0 * posteriors.size() << "' x2='" << gap + 200.0 * posteriors.size() + 14
     << "' y1='38' y2='38' stroke='black' stroke-width='2'/><text x='" << gap + 200.0 * posteriors.size() + 18
     << "' y='42'>true weight</text>\n";
  for (int d = 0; d < k; ++d) {
    const double x0 = gap + d * (pw + gap), lo = box.lower[d], hi = box.upper[d];
    // Histograms as densities, so posteriors with different draw counts compare.
    std::vector<std::vector<double>> dens(posteriors.size(), std::vector<double>(bins, 0));
    double dmax = 1e-12;
    for (std::size_t q = 0; q < posteriors.size(); ++q) {
      const FeatureMatrix& m = *posteriors[q].draws;
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        int b = static_cast<int>((m(i, d) - lo) / (hi - lo) * bins);
        dens[q][std::clamp(b, 0, bins - 1)] += 1.0 / static_cast<double>(m.rows());
      }
      for (double v : dens[q]) dmax = std::max(dmax, v);
    }
    os << "<rect x='" << x0 << "' y='" << top << "' width='" << pw << "' height='" << ph
       << "' fill='none' stroke='#999'/>\n";
    for (std::size_t q = 0; q < posteriors.size(); ++q)
      for (int b = 0; b < bins; ++b) {
        double h = dens[q][b] / dmax * (ph - 5);
        os << "<rect x='" << x0 + b * pw / bins << "' y='" << top + ph - h << "' width='" << pw / bins << "' height='"
           << h << "' fill='" << kPalette[q % 7] << "' opacity='0.55'/>\n";
      }
    if (d < truth.size() && std::isfinite(truth[d])) {
      double tx = x0 + (truth[d] - lo) / (hi - lo) * pw;
      os << "<line x1='" << tx << "' x2='" << tx << "' y1='" << top << "' y2='" << top + ph
         << "' stroke='black' stroke-width='2'/>\n";
    }
    os << "<text x='" << x0 << "' y='" << top + ph + 14 << "'>" << fmt(lo) << "</text><text x='" << x0 + pw << "' y='"
       << top + ph + 14 << "' text-anchor='end'>" << fmt(hi) << "</text>\n";
    os << "<text x='" << x0 + pw / 2 << "' y='" << top + ph + 34 << "' text-anchor='middle' font-size='13'>"
       << xml_escape(features[d]) << "</text>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace ird
