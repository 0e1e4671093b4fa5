// Small worlds written inline, shared by tests.
#pragma once

#include <string>

#include "ird/io/world_file.hpp"

namespace ird::test {

/// A grid world with the default five terrains ("rgswl") from rows given inline.
inline World grid_world(const std::string& environments_json) {
  return parse_world(json::parse(R"({"format": "ird.environments", "domain": {"kind": "grid"},
                                     "environments": )" +
                                 environments_json + "}"),
                     "inline world");
}

}  // namespace ird::test
