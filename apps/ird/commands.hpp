// The `ird` subcommands. Each registers its flags on a CLI11 subcommand and returns the
// function that runs it; the functions throw ird::InputError on bad input (exit code 2).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace ird::cli {

using Command = std::function<void()>;

Command add_generate(CLI::App& app);
Command add_plan(CLI::App& app);
Command add_tables(CLI::App& app);
Command add_design(CLI::App& app);
Command add_infer(CLI::App& app);
Command add_evaluate(CLI::App& app);
Command add_feasible(CLI::App& app);
Command add_demo(CLI::App& app);

}  // namespace ird::cli
