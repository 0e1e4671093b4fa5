#include "study_command.hpp"

#include <charconv>
#include <filesystem>
#include <iostream>

#include "ird/studies/study_runner.hpp"
#include "mpi_ranks.hpp"

namespace ird::cli {

Command add_study(CLI::App& app) {
  struct State {
    std::string config, out_dir;
    int threads = -1;
    bool quiet = false;
  };
  auto s = std::make_shared<State>();
  app.add_option("-c,--config", s->config, "Study file (ird.study; docs/formats.md)")->required();
  app.add_option("--out-dir", s->out_dir,
                 "Folder for the cells, the CSVs, study.json and report.md (resumes a killed run)")
      ->required();
  app.add_option("--threads", s->threads, "Threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app.add_flag("--quiet", s->quiet, "No progress on stderr");
  return [s] {
    // A file where the folder should be is refused before any work.
    for (std::filesystem::path p(s->out_dir); !p.empty(); p = p.parent_path()) {
      if (std::filesystem::exists(p) && !std::filesystem::is_directory(p))
        throw InputError("study: --out-dir: " + p.string() + " is a file, expected a directory");
      if (p == p.parent_path()) break;
    }
    StudyConfig c = read_study_config(s->config);
    const Ranks& cluster = ranks();
    StudySummary r = run_study(c, s->out_dir, Execution{s->threads < 0 ? 0 : s->threads, !s->quiet && cluster.root()},
                               {{"--config", s->config}}, cluster);
    if (!cluster.root()) return;  // rank 0 reports
    int resumed = 0;
    for (const auto& cell : r.cells) resumed += cell.resumed ? 1 : 0;
    std::cerr << "study " << study_kind_name(c.kind) << ": " << r.cells.size() << " cells (" << resumed
              << " resumed) in " << r.wall_seconds << " s"
              << (cluster.size() > 1 ? " on " + std::to_string(cluster.size()) + " ranks" : std::string())
              << "; report " << r.report_file << "\n";
    for (const auto& f : r.csv_files) std::cout << f << "\n";
  };
}

}  // namespace ird::cli
