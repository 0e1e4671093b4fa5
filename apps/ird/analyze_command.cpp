#include "analyze_command.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "ird/analysis/analysis.hpp"
#include "ird/analysis/figures.hpp"
#include "ird/analysis/report.hpp"
#include "ird/core/common.hpp"
#include "ird/io/json_reader.hpp"
#include "ird/io/output_files.hpp"

namespace ird::cli {

namespace {

// A number for the headline: "n/a" where there is none (a cell without data), never "nan".
std::string number(double x) {
  if (!std::isfinite(x)) return "n/a";
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

}  // namespace

Command add_analyze(CLI::App& app) {
  struct State {
    std::string csv, json, out_dir;
    std::vector<std::string> factors;
  };
  auto s = std::make_shared<State>();
  app.add_option("export", s->csv, "The studio's CSV study export (GET /api/admin/studies/<id>/export?format=csv)");
  app.add_option("--json", s->json, "Read the studio's JSON export (ird.study_export) instead of a CSV");
  app.add_option("--factors", s->factors,
                 "Factor columns that are between-subject factors (comma-separated; default: every column "
                 "not in the studio's export; \"\" for none)")
      ->delimiter(',')
      ->expected(0, -1);
  app.add_option("--out-dir", s->out_dir, "Folder for analysis.json, the SVG figures and report.html")->required();
  return [s, &app] {
    if (s->csv.empty() == s->json.empty())
      throw InputError("analyze: expected one study export: a CSV file, or --json FILE (got " +
                       std::string(s->csv.empty() ? "neither" : "both") + ")");
    // 1. The outputs: checked before the work (a directory where a file must go fails at
    //    once), written together at the end, so a failure leaves the folder as it was.
    const std::string dir = s->out_dir.empty() || s->out_dir.back() == '/' ? s->out_dir : s->out_dir + "/";
    if (dir.empty()) throw InputError("analyze: --out-dir: expected a folder name");
    OutputFiles out({{"export", s->csv}, {"--json", s->json}});
    out.expect(dir + "analysis.json", "--out-dir");
    out.expect(dir + "report.html", "--out-dir");
    // 2. Read and analyse.
    const analysis::StudyExport data =
        s->csv.empty() ? analysis::read_study_json(s->json) : analysis::read_study_csv(s->csv);
    analysis::AnalysisOptions options;
    options.factors_given = app.count("--factors") > 0;
    for (const auto& f : s->factors)
      if (!f.empty()) options.factors.push_back(f);
    const analysis::StudyAnalysis a = analysis::analyze_study(data, options);
    const std::vector<analysis::Figure> figures = analysis::study_figures(a);
    std::vector<std::string> names;
    for (const auto& f : figures) names.push_back(f.file);
    out.add(dir + "analysis.json", analysis::analysis_json(a, names).dump(2) + "\n", "--out-dir");
    for (const auto& f : figures) out.add(dir + f.file, f.svg, "--out-dir");
    out.add(dir + "report.html", analysis::report_html(a, figures), "--out-dir");
    out.commit();

    // 3. The headline on stdout: who counted, and the condition effect per measure.
    std::cout << "ird analyze: " << a.participants.size() << " complete participants, " << a.excluded.size()
              << " excluded";
    for (const auto& f : a.factors) std::cout << "; factor " << f.name << " (" << f.levels.size() << " levels)";
    std::cout << "\n";
    for (const auto& [id, why] : a.excluded) std::cout << "  excluded " << id << ": " << why << "\n";
    for (const auto& note : a.notes) std::cout << "  note: " << note << "\n";
    for (const auto& m : a.measures)
      for (const auto& e : m.anova)
        if (e.name == "condition") {
          std::cout << "  " << m.measure << ": independent " << number(m.overall.condition[0].mean) << ", joint "
                    << number(m.overall.condition[1].mean) << "; condition ";
          if (e.ok)
            std::cout << "F(" << number(e.df1) << ", " << number(e.df2) << ") = " << number(e.F)
                      << ", p = " << number(e.p) << "\n";
          else
            std::cout << "not testable: " << e.why << "\n";
        }
    std::cout << "wrote " << s->out_dir << "/analysis.json, report.html";
    for (const auto& f : figures) std::cout << ", " << f.file;
    std::cout << "\n";
  };
}

}  // namespace ird::cli
