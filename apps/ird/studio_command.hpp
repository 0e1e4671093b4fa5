// `ird studio`: the web app (docs/studio.md).
#pragma once

#include "commands.hpp"

namespace ird::cli {

Command add_studio(CLI::App& app);

}  // namespace ird::cli
