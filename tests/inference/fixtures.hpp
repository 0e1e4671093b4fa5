// A tiny two-feature grid problem whose posterior can be computed exactly on a fine θ grid.
#pragma once

#include "ird/inference/posterior.hpp"
#include "ird/io/world_file.hpp"

namespace ird::test {

inline World two_feature_world() {
  return parse_world(json::parse(R"({
    "format": "ird.environments",
    "domain": {"kind": "grid", "terrains": [{"name": "road", "letter": "r"}, {"name": "grass", "letter": "g"}],
               "random": {"rows": 5, "cols": 5, "min_present": 1, "max_present": 2, "patches": 4}},
    "environments": [
      {"name": "a", "rows": ["rrrrr", "rgggr", "rgggr", "rgggr", "rrrrr"], "start": [0, 0], "goal": [4, 4]},
      {"name": "b", "rows": ["rgrgr", "ggrgg", "rrgrr", "ggrgg", "rgrgr"], "start": [0, 0], "goal": [4, 3]}
    ]})"), "two-feature world");
}

}  // namespace ird::test
