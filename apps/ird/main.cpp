// `ird`: independent reward design from the command line. Steps compose through JSON files.
#include <iostream>
#include <map>

#include "analyze_command.hpp"
#include "commands.hpp"
#include "defaults_command.hpp"
#include "ird/config.hpp"
#include "ird/core/common.hpp"
#include "ird/core/data_dir.hpp"
#include "ird/domains/builtin.hpp"
#include "mpi_ranks.hpp"
#include "studio_command.hpp"
#include "study_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "ird: independent reward design. Run `ird demo` for the paper's grid study; "
      "`ird <command> --help` for each step."};
  // The version, and what a bug report needs: whether Ipopt is in, where the bundled data is.
  app.set_version_flag("--version", [] {
    std::string data;
    try {
      data = ird::data_dir();
    } catch (const ird::InputError& e) {
      data = std::string("not found (") + e.what() + ")";
    }
    return std::string("ird " IRD_VERSION "\nIpopt: ") + (IRD_HAVE_IPOPT ? "yes" : "no (the arm's nlp method is off)") +
           "\nMPI: " + (IRD_HAVE_MPI ? "yes (tables and study split across the ranks of an mpirun)" : "no") +
           "\nbundled data: " + data;
  });
  app.require_subcommand(1);
  // Flag errors read like every other error; subcommands inherit this when added.
  app.failure_message(
      [](const CLI::App* a, const CLI::Error& e) { return "ird: error: " + CLI::FailureMessage::simple(a, e); });
  std::map<CLI::App*, ird::cli::Command> commands;
  using Adder = ird::cli::Command (*)(CLI::App&);
  const std::pair<const char*, std::pair<const char*, Adder>> table[] = {
      {"generate", {"Draw random environments (a test set, or a training set by rejection)", ird::cli::add_generate}},
      {"plan", {"Plan with given weights in every environment of a world", ird::cli::add_plan}},
      {"tables", {"Build proxy feature tables (the Monte Carlo sample for Z)", ird::cli::add_tables}},
      {"design", {"Simulated designer: pick proxies for true weights", ird::cli::add_design}},
      {"infer", {"Sample the posterior over true weights from designed proxies", ird::cli::add_infer}},
      {"evaluate", {"Regret of posteriors and weights on test environments", ird::cli::add_evaluate}},
      {"feasible", {"Feasible-set sizes of the true weights in a world", ird::cli::add_feasible}},
      {"demo", {"The paper's grid study end to end on bundled defaults", ird::cli::add_demo}},
      {"defaults", {"Every setting's name, default, range and doc (JSON, or --markdown)", ird::cli::add_defaults}},
      {"analyze", {"A study export's statistics, figures and report (docs/analysis.md)", ird::cli::add_analyze}},
      {"study", {"The paper's studies (main and sensitivity) with simulated designers", ird::cli::add_study}},
      {"studio", {"The web app: design proxies with sliders, combine them, run user studies", ird::cli::add_studio}},
  };
  for (const auto& [name, entry] : table) {
    CLI::App* sub = app.add_subcommand(name, entry.first);
    commands[sub] = entry.second(*sub);
  }
  // CLI11 reports a misspelt command only as "A subcommand is required"; name it instead.
  auto known = [&table](const std::string& word) {
    for (const auto& entry : table)
      if (word == entry.first) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::cerr << "ird: error: unknown command \"" << argv[1] << "\" (expected one of:";
    for (const auto& entry : table) std::cerr << " " << entry.first;
    std::cerr << ")\nRun with --help for more information.\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // a bad flag is bad input
  }
  ird::register_builtin_domains();
  // A rank that fails stops every rank of an mpirun (stop_ranks), so none waits for it.
  auto failed = [](int code) {
    ird::cli::stop_ranks(true, code);
    return code;
  };
  try {
    ird::cli::start_ranks(&argc, &argv);
    for (auto& [sub, run] : commands)
      if (sub->parsed()) run();
  } catch (const ird::InputError& e) {
    std::cerr << "ird: error: " << e.what() << "\n";
    return failed(2);
  } catch (const ird::SystemError& e) {
    std::cerr << "ird: system error: " << e.what() << "\n";
    return failed(3);  // the input was fine; the system failed (a full disk, a closed pipe)
  } catch (const std::exception& e) {
    std::cerr << "ird: internal error: " << e.what() << "\n";
    return failed(1);
  }
  ird::cli::stop_ranks();
  return 0;
}
