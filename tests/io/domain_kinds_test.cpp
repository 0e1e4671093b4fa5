// The registry of domain kinds that lets core read world files without knowing any domain
// (ird/io/world_file.hpp; the built-in kinds come from ird::domains, registered by the test main).
#include <gtest/gtest.h>

#include <algorithm>

#include "ird/io/world_file.hpp"

namespace ird {
namespace {

json world_of_kind(const std::string& kind) {
  return json::parse(R"({"format": "ird.environments", "domain": {"kind": ")" + kind +
                     R"("}, "environments": [{"name": "a", "rows": ["rrrr", "rrrr"], "start": [0, 0],
                        "goal": [1, 3]}]})");
}

TEST(DomainKinds, TheBuiltInKindsAreRegistered) {
  const std::vector<std::string> kinds = domain_kinds();
  EXPECT_TRUE(std::is_sorted(kinds.begin(), kinds.end()));
  for (const char* kind : {"arm", "grid"}) EXPECT_NE(std::find(kinds.begin(), kinds.end(), kind), kinds.end()) << kind;
  EXPECT_EQ(parse_world(world_of_kind("grid"), "w.json").domain->kind(), "grid");
}

TEST(DomainKinds, AnUnknownKindNamesTheFieldAndTheRegisteredKinds) {
  try {
    (void)parse_world(world_of_kind("hexgrid"), "w.json");
    ADD_FAILURE() << "an unknown kind was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("w.json: domain.kind"), std::string::npos) << what;
    EXPECT_NE(what.find("unknown domain \"hexgrid\""), std::string::npos) << what;
    EXPECT_NE(what.find("\"arm\", "), std::string::npos) << what;
    EXPECT_NE(what.find("\"grid\""), std::string::npos) << what;
  }
}

int calls = 0;

TEST(DomainKinds, AProgramCanRegisterItsOwnKind) {
  // A kind of the program's own: here one that builds the grid domain and counts its calls.
  register_domain_kind("counted-grid", [](const json&, const std::string& where) {
    ++calls;
    return make_domain(json{{"kind", "grid"}}, where);
  });
  const int before = calls;
  World w = parse_world(world_of_kind("counted-grid"), "w.json");
  EXPECT_EQ(calls, before + 1);
  EXPECT_EQ(w.domain->kind(), "grid");
  EXPECT_EQ(w.environments.size(), 1u);
  const std::vector<std::string> kinds = domain_kinds();
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "counted-grid"), kinds.end());
}

}  // namespace
}  // namespace ird
