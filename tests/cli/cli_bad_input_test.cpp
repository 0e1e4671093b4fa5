// End-to-end tests of the `ird` command line's bad input: files, numbers, environments, flags,
// tables and proxies of every kind must end with exit code 2 and a message on stderr naming the
// file and the JSON field (or the flag), never a crash or a hang.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <map>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.hpp"
#include "ird/arm/collision.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/core/common.hpp"

namespace fs = std::filesystem;

namespace {

using namespace ird::testing;

// --- malformed files -------------------------------------------------------------------------

TEST_F(Cli, TruncatedJsonNamesFileAndPosition) {
  std::string full = world(environment("a", {"rrrr", "rrrr"}));
  write("truncated.json", full.substr(0, full.size() / 2));
  expect_input_error("plan -w truncated.json --weights weights.json", {"truncated.json", "malformed JSON at byte"});
}

TEST_F(Cli, MissingFileIsNamed) {
  expect_input_error("plan -w missing.json --weights weights.json", {"missing.json", "cannot open"});
  expect_input_error("plan -w world.json --weights nope.json", {"nope.json", "cannot open"});
}

TEST_F(Cli, ArrayWhereObjectExpected) {
  write("array.json", "[" + environment("a", {"rrrr", "rrrr"}) + "]");
  expect_input_error("plan -w array.json --weights weights.json", {"array.json", "expected a JSON object", "array"});
  write("warray.json", "[-0.1, -0.2, -0.3, -0.4, -0.5]");
  expect_input_error("plan -w world.json --weights warray.json", {"warray.json", "expected a JSON object"});
}

TEST_F(Cli, EnvironmentWithoutStart) {
  write("w.json", world(R"({"name": "a", "rows": ["rrrr", "rrrr"], "goal": [1, 3]})"));
  expect_input_error("plan -w w.json --weights weights.json",
                     {"w.json: environments[0].start", "missing required field"});
}

TEST_F(Cli, UnknownFieldIsRejected) {
  write("w.json",
        world(R"({"name": "a", "rows": ["rrrr", "rrrr"], "start": [0, 0], "strat": [0, 0], "goal": [1, 3]})"));
  expect_input_error("plan -w w.json --weights weights.json", {"w.json: environments[0].strat", "unknown field"});
  // The typo alone: the real field is then missing.
  write("w2.json", world(R"({"name": "a", "rows": ["rrrr", "rrrr"], "strat": [0, 0], "goal": [1, 3]})"));
  expect_input_error("plan -w w2.json --weights weights.json", {"w2.json: environments[0].start", "missing"});
  // And at the top level of a weights file.
  write("wt.json", R"({"format": "ird.weights", "weights": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) +
                       R"(, "comment": "x"})");
  expect_input_error("plan -w world.json --weights wt.json", {"wt.json: comment", "unknown field"});
}

TEST_F(Cli, WrongTypeNamesField) {
  write("w.json", world(R"({"name": "a", "rows": "rrrr", "start": [0, 0], "goal": [0, 3]})"));
  expect_input_error("plan -w w.json --weights weights.json", {"w.json: environments[0].rows", "expected an array"});
  write("w2.json", world(R"({"name": 7, "rows": ["rrrr"], "start": [0, 0], "goal": [0, 3]})"));
  expect_input_error("plan -w w2.json --weights weights.json", {"w2.json: environments[0].name", "expected a string"});
  write("w3.json", world(R"({"name": "a", "rows": ["rrrr"], "start": "0,0", "goal": [0, 3]})"));
  expect_input_error("plan -w w3.json --weights weights.json", {"w3.json: environments[0].start", "[row, col]"});
  write("w4.json", world(R"({"name": "a", "rows": ["rrrr"], "start": [0, 0.5], "goal": [0, 3]})"));
  expect_input_error("plan -w w4.json --weights weights.json", {"w4.json: environments[0].start", "integers"});
  write(
      "ws.json",
      R"({"format": "ird.weights", "weights": {"road": "-0.1", "grass": -0.2, "sand": -0.3, "water": -0.4, "lava": -0.5}})");
  expect_input_error("plan -w world.json --weights ws.json", {"ws.json: weights.road", "expected a number"});
}

TEST_F(Cli, WrongFormatTag) {
  write("wf.json", R"({"format": "ird.proxies", "weights": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  expect_input_error("plan -w world.json --weights wf.json", {"wf.json: format", "ird.weights"});
}

// --- dimensions ------------------------------------------------------------------------------

TEST_F(Cli, WeightsMissingFeature) {
  write("w.json",
        R"({"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.2, "sand": -0.3, "water": -0.4}})");
  expect_input_error("plan -w world.json --weights w.json", {"w.json: weights.lava", "missing"});
}

TEST_F(Cli, WeightsExtraFeature) {
  write(
      "w.json",
      R"({"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.2, "sand": -0.3, "water": -0.4, "lava": -0.5, "ice": -0.5}})");
  expect_input_error("plan -w world.json --weights w.json", {"w.json: weights.ice", "unknown field"});
}

TEST_F(Cli, WeightsArrayOfWrongLength) {
  write("short.json", R"({"format": "ird.weights", "weights": [-0.1, -0.2, -0.3]})");
  expect_input_error("plan -w world.json --weights short.json", {"short.json: weights", "expected 5 numbers, got 3"});
  write("long.json", R"({"format": "ird.weights", "weights": [-0.1, -0.2, -0.3, -0.4, -0.5, -0.6]})");
  expect_input_error("plan -w world.json --weights long.json", {"long.json: weights", "expected 5 numbers, got 6"});
}

// --- numbers ---------------------------------------------------------------------------------

TEST_F(Cli, NonFiniteWeight) {
  write(
      "inf.json",
      R"({"format": "ird.weights", "weights": {"road": 1e999, "grass": -0.2, "sand": -0.3, "water": -0.4, "lava": -0.5}})");
  expect_input_error("plan -w world.json --weights inf.json", {"inf.json: weights.road", "finite"});
  write(
      "ninf.json",
      R"({"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.2, "sand": -1e999, "water": -0.4, "lava": -0.5}})");
  expect_input_error("plan -w world.json --weights ninf.json", {"ninf.json: weights.sand", "finite"});
  write("ainf.json", R"({"format": "ird.weights", "weights": [-0.1, -0.2, -0.3, 1e400, -0.5]})");
  expect_input_error("plan -w world.json --weights ainf.json", {"ainf.json: weights[3]", "finite"});
}

TEST_F(Cli, NonFiniteNumberInWorld) {
  write("w.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rrrr", "rrrr"}, "[0, 1e999]")));
  expect_input_error("plan -w w.json --weights weights.json", {"w.json: environments[1].start[1]", "finite"});
}

TEST_F(Cli, WeightsOutsideTheProxyBox) {
  write("pos.json", weights(-0.1, 0.5, -0.3, -0.4, -0.5));
  expect_input_error("plan -w world.json --weights pos.json",
                     {"pos.json: weights", "outside the proxy space", "[-1, -0.05]"});
  write("neg.json", weights(-0.1, -0.2, -0.3, -0.4, -2));
  expect_input_error("plan -w world.json --weights neg.json", {"neg.json: weights", "outside the proxy space"});
  write("zero.json", weights(-0.1, -0.2, 0.0, -0.4, -0.5));  // just above the box: steps must cost
  expect_input_error("plan -w world.json --weights zero.json", {"zero.json: weights", "outside the proxy space"});
  // The same check guards designed truths.
  expect_input_error("design -w world.json --truth pos.json", {"pos.json: weights", "outside the proxy space"});
}

// --- environments ----------------------------------------------------------------------------

TEST_F(Cli, StartOrGoalOutsideTheGrid) {
  write("s.json", world(environment("a", {"rrrr", "rrrr"}, "[2, 0]", "[1, 3]")));
  expect_input_error("plan -w s.json --weights weights.json",
                     {"s.json: environments[0].start", "outside the 2x4 grid"});
  write("g.json", world(environment("a", {"rrrr", "rrrr"}, "[0, 0]", "[1, -1]")));
  expect_input_error("plan -w g.json --weights weights.json", {"g.json: environments[0].goal", "outside"});
  write("g4.json", world(environment("a", {"rrrr", "rrrr"}, "[0, 0]", "[0, 4]")));
  expect_input_error("plan -w g4.json --weights weights.json", {"g4.json: environments[0].goal", "outside"});
}

TEST_F(Cli, HugeCoordinateIsNotWrappedIntoTheGrid) {
  // 2^32 + 3 would wrap to 3 in a 32-bit int, a cell inside the grid.
  write("g.json", world(environment("a", {"rrrr", "rrrr"}, "[0, 0]", "[1, 4294967299]")));
  expect_input_error("plan -w g.json --weights weights.json",
                     {"g.json: environments[0].goal", "4294967299", "outside"});
}

TEST_F(Cli, GoalOnAWall) {
  write("w.json", world(environment("a", {"rrrr", "rrr#"}, "[0, 0]", "[1, 3]")));
  expect_input_error("plan -w w.json --weights weights.json", {"w.json: environments[0].goal", "wall"});
  write("s.json", world(environment("a", {"#rrr", "rrrr"}, "[0, 0]", "[1, 3]")));
  expect_input_error("plan -w s.json --weights weights.json", {"s.json: environments[0].start", "wall"});
}

TEST_F(Cli, UnreachableGoal) {
  // Walls enclose the goal's corner (diagonals may not cut a wall's corner).
  write("w.json", world(environment("ok", {"rrrr", "rrrr"}) + ", " +
                        environment("closed", {"rrrrr", "rr###", "rr#rr"}, "[0, 0]", "[2, 4]")));
  expect_input_error("plan -w w.json --weights weights.json", {"w.json: environments[1].goal", "unreachable"});
  expect_input_error("tables -w w.json -m 5 -o t.json", {"w.json: environments[1].goal", "unreachable"});
  EXPECT_FALSE(fs::exists(path("t.json")));
}

TEST_F(Cli, UnknownTerrainLetter) {
  write("w.json", world(environment("a", {"rrrr", "rrxr"})));
  expect_input_error("plan -w w.json --weights weights.json",
                     {"w.json: environments[0].rows[1]", "unknown terrain letter 'x'", "column 2"});
}

TEST_F(Cli, RowsOfUnequalLength) {
  write("w.json", world(environment("a", {"rrrr", "rrr"}, "[0, 0]", "[1, 2]")));
  expect_input_error("plan -w w.json --weights weights.json",
                     {"w.json: environments[0].rows[1]", "expected 4 letters, got 3"});
  write("e.json", world(environment("a", {"", ""}, "[0, 0]", "[1, 0]")));
  expect_input_error("plan -w e.json --weights weights.json", {"e.json: environments[0].rows[0]", "at least one"});
  write("n.json", world(R"({"name": "a", "rows": [], "start": [0, 0], "goal": [1, 3]})"));
  expect_input_error("plan -w n.json --weights weights.json", {"n.json: environments[0].rows", "at least one row"});
}

TEST_F(Cli, DuplicatedEnvironmentNames) {
  write("w.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rrrr", "rrrr"}) + ", " +
                        environment("a", {"gggg", "rrrr"})));
  expect_input_error("plan -w w.json --weights weights.json", {"w.json: environments[2].name", "\"a\"", "twice"});
}

TEST_F(Cli, EmptyWorldAndBadDomain) {
  write("empty.json", world(""));
  expect_input_error("plan -w empty.json --weights weights.json", {"empty.json: environments", "at least one"});
  write("dom.json", R"({"format": "ird.environments", "domain": {"kind": "hexgrid"}, "environments": []})");
  expect_input_error("plan -w dom.json --weights weights.json",
                     {"dom.json: domain.kind", "unknown domain \"hexgrid\""});
}

// --- flags -----------------------------------------------------------------------------------

TEST_F(Cli, UnknownFlag) { expect_input_error("plan -w world.json --weights weights.json --bogus", {"--bogus"}); }

TEST_F(Cli, NonNumericSeed) {
  expect_input_error("generate -n 2 --seed abc", {"--seed", "abc"});
  EXPECT_EQ(run("generate -n 2 --seed 7").code, 0);
}

TEST_F(Cli, NegativeOrOverflowingSeed) {
  // An unsigned seed must not silently wrap or saturate.
  expect_input_error("generate -n 2 --seed -5", {"--seed", "-5"});
  expect_input_error("generate -n 2 --seed 99999999999999999999999", {"--seed"});
}

TEST_F(Cli, NegativeThreads) {
  expect_input_error("tables -w world.json -m 5 -o t.json --threads -1", {"--threads", "-1"});
  expect_input_error("tables -w world.json -m 5 -o t.json --threads many", {"--threads"});
  EXPECT_FALSE(fs::exists(path("t.json")));
}

TEST_F(Cli, BogusMode) {
  expect_input_error("design -w world.json --truth weights.json --mode bogus", {"--mode", "bogus"});
}

TEST_F(Cli, MissingRequiredWorld) {
  expect_input_error("plan --weights weights.json", {"--world"});
  expect_input_error("tables -m 5 -o t.json", {"--world"});
  expect_input_error("infer -d proxies.json", {"--world"});
}

TEST_F(Cli, OutOfRangeNumericFlags) {
  expect_input_error("infer -w world.json -d p.json --beta 0", {"--beta"});
  expect_input_error("design -w world.json --truth weights.json --joint-beta -1", {"--joint-beta"});
  expect_input_error("infer -w world.json -d p.json --samples 3", {"--samples"});
  expect_input_error("generate -n 0", {"--count"});
}

TEST_F(Cli, FlagRangesAreTheFieldListsAndReadAsTheJsonErrors) {
  // The same setting out of range on the command line and in an experiment file: exit 2 both
  // times, and the same range text after the flag or the JSON path.
  const std::string range = "expected an integer in [1, 1024], got 2000";
  Result flag = run("infer -w world.json -d p.json --chains 2000");
  EXPECT_EQ(flag.code, 2);
  EXPECT_NE(flag.err.find("--chains: " + range), std::string::npos) << flag.err;
  fs::copy_file(kTrain5, path("train5.json"));
  write("exp.json", R"({"format": "ird.experiment", "training": "train5.json",
    "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95},
    "sampler": {"chains": 2000}})");
  Result file = run("demo --config exp.json --out-dir out");
  EXPECT_EQ(file.code, 2);
  EXPECT_NE(file.err.find("exp.json: sampler.chains: " + range), std::string::npos) << file.err;
  // A number field and a nested one: the flag is the JSON path with '-' for '_' and '.'.
  struct Case {
    std::string flag_args, flag, json_field, path, value, range;
  };
  const Case cases[] = {
      {"evaluate -w world.json --truth weights.json --weights weights.json -n 1", "--risk-averse-quantile",
       R"("risk_averse": {"quantile": 1.5})", "risk_averse.quantile", "1.5", "expected a number in [0, 1], got 1.5"},
      {"design -w world.json --truth weights.json", "--candidates", R"("designer": {"candidates": 0})",
       "designer.candidates", "0", "expected an integer in [1, 10000000], got 0"},
      {"design -w world.json --truth weights.json", "--joint-beta", R"("designer": {"joint_beta": -1})",
       "designer.joint_beta", "-1", "expected a number >= 0, got -1"},
  };
  int compared = 0;
  for (const Case& c : cases) {
    Result by_flag = run(c.flag_args + " " + c.flag + " " + c.value);
    EXPECT_EQ(by_flag.code, 2) << c.flag;
    EXPECT_NE(by_flag.err.find(c.flag + ": " + c.range), std::string::npos) << by_flag.err;
    write("exp2.json", R"({"format": "ird.experiment", "training": "train5.json",
      "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}, )" +
                           c.json_field + "}");
    Result by_file = run("demo --config exp2.json --out-dir out");
    EXPECT_EQ(by_file.code, 2) << c.path;
    EXPECT_NE(by_file.err.find("exp2.json: " + c.path + ": " + c.range), std::string::npos) << by_file.err;
    ++compared;
  }
  EXPECT_EQ(compared, 3);
  // Fields that only files could set before are flags now, with their ranges.
  expect_input_error("infer -w world.json -d p.json --max-rhat 0.5", {"--max-rhat: expected a number >= 1, got 0.5"});
  expect_input_error("infer -w world.json -d p.json --min-acceptance 1",
                     {"--min-acceptance: expected a number in [0, 1), got 1"});
  expect_input_error("infer -w world.json -d p.json --initial-scale 0",
                     {"--initial-scale: expected a number > 0, got 0"});
  // The table size is -m, --proxies in every command, as in files; a file name given to it (the
  // designed-proxies file was infer's --proxies) says where the file goes.
  for (const char* command : {"infer -w world.json -d p.json", "feasible -w world.json --truth weights.json",
                              "tables -w world.json -o t.json"}) {
    expect_input_error(std::string(command) + " --proxies 0", {"--proxies", "an integer in [1, 10000000], got 0"});
    expect_input_error(std::string(command) + " --proxies p.json", {"--proxies", "got p.json", "-d, --design"});
  }
  // Help text shows the range.
  Result help = run("infer --help");
  EXPECT_NE(help.out.find("an integer in [1, 1024]"), std::string::npos) << help.out;
}

TEST_F(Cli, NotANumberInDoubleFlags) {
  // CLI::Range lets NaN through (every comparison with NaN is false); each double flag must not.
  expect_input_error(
      "evaluate -w world.json --truth weights.json --weights weights.json -n 1 --risk-averse-quantile nan",
      {"--risk-averse-quantile", "nan"});
  expect_input_error(
      "evaluate -w world.json --truth weights.json --weights weights.json -n 1 --risk-averse-quantile inf",
      {"--risk-averse-quantile", "inf"});
  expect_input_error(
      "evaluate -w world.json --truth weights.json --weights weights.json -n 1 --risk-averse-quantile 1.5",
      {"--risk-averse-quantile", "[0, 1]"});
  for (const char* flag : {"--min-feasible", "--max-feasible", "--min-intersection", "--max-intersection"})
    expect_input_error(std::string("generate --training --truth weights.json ") + flag + " nan", {flag, "nan"});
  expect_input_error("infer -w world.json -d p.json --beta nan", {"--beta", "nan"});
  expect_input_error("design -w world.json --truth weights.json --beta -inf", {"--beta", "-inf"});
  expect_input_error("design -w world.json --truth weights.json --joint-beta nan", {"--joint-beta", "nan"});
}

TEST_F(Cli, FlagErrorsReadLikeOtherErrors) {
  for (const char* args : {"plan -w world.json --weights weights.json --bogus", "generate -n 2 --seed abc",
                           "plan --weights weights.json"}) {
    Result r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("ird: error: ", 0), 0u) << args << ": " << r.err;
  }
}

TEST_F(Cli, SamplerDrawsThatWouldNotFitInMemory) {
  // 1024 chains x 100000 kept draws x 5 weights x 8 bytes = 4 GB: refused before any work
  // (p.json does not even exist), naming the flag.
  expect_input_error("infer -w world.json -d p.json --chains 1024 --samples 100000", {"infer: --samples", "50000000"});
  expect_input_error("infer -w world.json -d p.json --chains 500 --samples 100001", {"--samples"});
}

TEST_F(Cli, BetaSoLargeThatTheLikelihoodOverflows) {
  write("p.json",
        R"({"format": "ird.proxies", "mode": "joint", "proxy": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  expect_input_error("infer -w world.json -d p.json -m 20 --beta 1e308 --samples 8 --warmup 8 --chains 1 -o post.json",
                     {"beta", "1e+308", "not finite"});
  EXPECT_FALSE(fs::exists(path("post.json")));
  EXPECT_EQ(run("infer -w world.json -d p.json -m 20 --beta 1e3 --samples 8 --warmup 8 --chains 1 -o post.json").code,
            0);
}

TEST_F(Cli, MissingOrUnknownSubcommand) {
  expect_input_error("", {"subcommand"});
  expect_input_error("frobnicate -w world.json", {"frobnicate", "plan"});
}

TEST_F(Cli, ContradictoryTrainingBoundsFailFast) {
  expect_input_error("generate --training --truth weights.json --min-feasible 0.9 --max-feasible 0.1",
                     {"--min-feasible", "--max-feasible"});
  expect_input_error("generate --training -n 3", {"--truth"});
  expect_input_error("generate --training --truth weights.json --search everything", {"--search", "everything"});
  // A pooled search whose candidate sets could not all be tried in reasonable time.
  expect_input_error("generate --training --truth weights.json --search pool -n 6 --max-attempts 1000",
                     {"max_attempts 1000", "lower max_attempts or count"});
  // A cache folder that is a file: named, and no output written.
  write("not-a-folder", "x");
  expect_input_error("generate --training --truth weights.json -n 3 --proxies 50 --cache-dir not-a-folder -o set.json",
                     {"not-a-folder", "not a directory"});
  EXPECT_FALSE(fs::exists(path("set.json")));
}

// A search that cannot meet its bounds says how close it came, and exits 2 with nothing written.
TEST_F(Cli, AFailedTrainingSearchSaysHowCloseItCame) {
  for (const char* search : {"sets", "pool"}) {
    const auto r = run(std::string("generate --training --truth weights.json -n 3 --proxies 200 --search ") + search +
                       " --min-intersection 0.0001 --max-intersection 0.0001 --max-attempts 6 -o set.json");
    EXPECT_EQ(r.code, 2) << search;
    EXPECT_NE(r.err.find("environments planned"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the least intersection above max_intersection 0.0001 was"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("set.json"))) << search;
  }
}

// --- tables ----------------------------------------------------------------------------------

TEST_F(Cli, TablesFromAnotherWorldAreRejected) {
  ASSERT_EQ(run("tables -w world.json -m 20 -o tables.json").code, 0);
  write("proxies.json",
        R"({"format": "ird.proxies", "mode": "joint", "proxy": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  // Same names, one cell changed: the fingerprint no longer matches.
  write("other.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rgrr", "rrsr"})));
  expect_input_error("infer -w other.json -t tables.json -d proxies.json --samples 8 --warmup 8",
                     {"tables.json: tables[1].fingerprint", "rebuild"});
  expect_input_error("feasible -w other.json -t tables.json --truth weights.json",
                     {"tables.json: tables[1].fingerprint"});
  // A different number of environments.
  write("one.json", world(environment("a", {"rrrr", "rrrr"})));
  expect_input_error("feasible -w one.json -t tables.json --truth weights.json",
                     {"tables.json: tables", "expected 1 tables"});
  // The world the tables were built for is accepted.
  EXPECT_EQ(run("feasible -w world.json -t tables.json --truth weights.json").code, 0);
}

TEST_F(Cli, BinaryTablesThatAreDamagedOrForeignAreRejected) {
  ASSERT_EQ(run("tables -w world.json -m 20 -o tables.npz").code, 0);
  const std::string good = read("tables.npz");
  ASSERT_EQ(good.substr(0, 4), std::string("PK\x03\x04", 4));  // chosen by the extension: a zip archive
  EXPECT_EQ(run("feasible -w world.json -t tables.npz --truth weights.json").code, 0);
  // Truncated, corrupted (a flipped byte in proxies.npy's data), for another world, a JSON file
  // named .npz.
  write("truncated.npz", good.substr(0, good.size() / 2));
  expect_input_error("feasible -w world.json -t truncated.npz --truth weights.json",
                     {"truncated.npz", "not a readable .npz"});
  std::string flipped = good;
  const std::size_t at = good.find("proxies.npy") + 200;
  flipped[at] = static_cast<char>(flipped[at] ^ 0x01);
  write("flipped.npz", flipped);
  expect_input_error("feasible -w world.json -t flipped.npz --truth weights.json",
                     {"flipped.npz", "proxies.npy", "CRC"});
  write("other.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rgrr", "rrsr"})));
  expect_input_error("feasible -w other.json -t tables.npz --truth weights.json",
                     {"tables.npz (header.json): tables[1].fingerprint", "rebuild"});
  write("json.npz", read("weights.json"));
  expect_input_error("feasible -w world.json -t json.npz --truth weights.json", {"json.npz", "not a readable .npz"});
}

TEST_F(Cli, TablesFileWithWrongFormat) {
  expect_input_error("feasible -w world.json -t weights.json --truth weights.json",
                     {"weights.json: format", "ird.proxy_tables"});
}

// --- proxies ---------------------------------------------------------------------------------

class CliProxies : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    ASSERT_EQ(run("tables -w world.json -m 20 -o tables.json").code, 0);
  }
  std::string proxies(const std::string& mode, const std::vector<std::string>& envs) {
    std::string per;
    for (const auto& e : envs)
      per += (per.empty() ? "\"" : ", \"") + e + "\": " + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5);
    return R"({"format": "ird.proxies", "mode": ")" + mode + R"(", "proxies": {)" + per + "}}";
  }
  std::string infer(const std::string& proxies_file) {
    return "infer -w world.json -t tables.json -d " + proxies_file + " --samples 8 --warmup 8 --chains 1";
  }
};

TEST_F(CliProxies, ValidProxiesAreAccepted) {
  write("p.json", proxies("independent", {"a", "b"}));
  Result r = run(infer("p.json"));
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(CliProxies, UnknownMode) {
  write("p.json", proxies("sideways", {"a", "b"}));
  expect_input_error(infer("p.json"), {"p.json: mode", "\"independent\" or \"joint\"", "sideways"});
}

TEST_F(CliProxies, ModeDoesNotMatchContent) {
  // Marked joint but written per environment: the joint proxy is missing.
  write("p.json", proxies("joint", {"a", "b"}));
  expect_input_error(infer("p.json"), {"p.json: proxy", "missing"});
  // Marked independent but written as one joint proxy.
  write("q.json", R"({"format": "ird.proxies", "mode": "independent", "proxy": )" +
                      weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  expect_input_error(infer("q.json"), {"q.json: proxies", "missing"});
}

TEST_F(CliProxies, MissingEnvironment) {
  write("p.json", proxies("independent", {"a"}));
  expect_input_error(infer("p.json"), {"p.json: proxies.b", "missing"});
}

TEST_F(CliProxies, ExtraEnvironment) {
  write("p.json", proxies("independent", {"a", "b", "c"}));
  expect_input_error(infer("p.json"), {"p.json: proxies.c", "unknown field"});
}

TEST_F(CliProxies, ProxyOutsideTheBox) {
  write("p.json",
        R"({"format": "ird.proxies", "mode": "joint", "proxy": )" + weights_body(-0.1, -0.2, -0.3, -0.4, 0.5) + "}");
  expect_input_error(infer("p.json"), {"p.json: proxy", "outside the proxy space"});
}

}  // namespace
