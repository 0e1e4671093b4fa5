// End-to-end tests of the `ird` command line: bad input of every kind must end with exit code 2
// and a message on stderr naming the file and the JSON field (or the flag), never a crash, a
// hang or a half-written output file; and the happy paths must work and be reproducible.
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

#include "ird/arm/collision.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/core/common.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;  ///< exit code; -1 when the process did not exit normally
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << p;
}

// World and weights files in the formats of include/ird/io/world_file.hpp and formats.hpp.
std::string environment(const std::string& name, const std::vector<std::string>& rows,
                        const std::string& start = "[0, 0]", const std::string& goal = "[1, 3]") {
  std::string r;
  for (const auto& row : rows) r += (r.empty() ? "\"" : ", \"") + row + "\"";
  return R"({"name": ")" + name + R"(", "rows": [)" + r + R"(], "start": )" + start + R"(, "goal": )" + goal + "}";
}

std::string world(const std::string& environments) {
  return R"({"format": "ird.environments", "domain": {"kind": "grid"}, "environments": [)" + environments + "]}";
}

std::string weights_body(double road, double grass, double sand, double water, double lava) {
  std::ostringstream os;
  os.precision(17);
  os << R"({"road": )" << road << R"(, "grass": )" << grass << R"(, "sand": )" << sand << R"(, "water": )" << water
     << R"(, "lava": )" << lava << "}";
  return os.str();
}

std::string weights(double road = -0.1, double grass = -0.35, double sand = -0.5, double water = -0.7,
                    double lava = -0.95) {
  return R"({"format": "ird.weights", "weights": )" + weights_body(road, grass, sand, water, lava) + "}";
}

const std::string kTrain5 = std::string(IRD_DATA_DIR) + "/examples/grid/train5.json";

// Each test runs the binary in its own fresh directory, so file names in messages are short
// and tests may run in parallel.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ird-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + info->name());
    fs::remove_all(dir_);
    ASSERT_TRUE(fs::create_directories(dir_));
    // The valid files most tests start from.
    write("world.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rgrr", "rrlr"})));
    write("weights.json", weights());
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);  // kept on failure, for a look
  }

  fs::path path(const std::string& name) const { return dir_ / name; }
  void write(const std::string& name, const std::string& text) { spit(path(name), text); }
  std::string read(const std::string& name) const { return slurp(path(name)); }

  /// Runs `ird <args>` in the test directory; a hang is cut off by `timeout` (exit 124).
  Result run(const std::string& args) const {
    std::string cmd = "cd '" + dir_.string() + "' && timeout -k 10 300 '" + std::string(IRD_CLI) + "' " + args +
                      " >stdout.txt 2>stderr.txt";
    int status = std::system(cmd.c_str());
    Result r;
    if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    r.out = read("stdout.txt");
    r.err = read("stderr.txt");
    return r;
  }

  /// Bad input: exit code 2, one clear message naming each of `expected`, no crash.
  void expect_input_error(const std::string& args, const std::vector<std::string>& expected) {
    SCOPED_TRACE("ird " + args);
    Result r = run(args);
    EXPECT_EQ(r.code, 2) << "stderr: " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
    for (const auto& e : expected)
      EXPECT_NE(r.err.find(e), std::string::npos) << "expected \"" << e << "\" in stderr: " << r.err;
  }

  fs::path dir_;
};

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
  expect_input_error("infer -p proxies.json", {"--world"});
}

TEST_F(Cli, OutOfRangeNumericFlags) {
  expect_input_error("infer -w world.json -p p.json --beta 0", {"--beta"});
  expect_input_error("design -w world.json --truth weights.json --joint-beta -1", {"--joint-beta"});
  expect_input_error("infer -w world.json -p p.json --samples 3", {"--samples"});
  expect_input_error("generate -n 0", {"--count"});
}

TEST_F(Cli, FlagRangesAreTheFieldListsAndReadAsTheJsonErrors) {
  // The same setting out of range on the command line and in an experiment file: exit 2 both
  // times, and the same range text after the flag or the JSON path.
  const std::string range = "expected an integer in [1, 1024], got 2000";
  Result flag = run("infer -w world.json -p p.json --chains 2000");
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
  expect_input_error("infer -w world.json -p p.json --max-rhat 0.5", {"--max-rhat: expected a number >= 1, got 0.5"});
  expect_input_error("infer -w world.json -p p.json --min-acceptance 1",
                     {"--min-acceptance: expected a number in [0, 1), got 1"});
  expect_input_error("infer -w world.json -p p.json --initial-scale 0",
                     {"--initial-scale: expected a number > 0, got 0"});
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
  expect_input_error("infer -w world.json -p p.json --beta nan", {"--beta", "nan"});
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
  expect_input_error("infer -w world.json -p p.json --chains 1024 --samples 100000", {"infer: --samples", "50000000"});
  expect_input_error("infer -w world.json -p p.json --chains 500 --samples 100001", {"--samples"});
}

TEST_F(Cli, BetaSoLargeThatTheLikelihoodOverflows) {
  write("p.json",
        R"({"format": "ird.proxies", "mode": "joint", "proxy": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  expect_input_error("infer -w world.json -p p.json -m 20 --beta 1e308 --samples 8 --warmup 8 --chains 1 -o post.json",
                     {"beta", "1e+308", "not finite"});
  EXPECT_FALSE(fs::exists(path("post.json")));
  EXPECT_EQ(run("infer -w world.json -p p.json -m 20 --beta 1e3 --samples 8 --warmup 8 --chains 1 -o post.json").code,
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
}

// --- tables ----------------------------------------------------------------------------------

TEST_F(Cli, TablesFromAnotherWorldAreRejected) {
  ASSERT_EQ(run("tables -w world.json -m 20 -o tables.json").code, 0);
  write("proxies.json",
        R"({"format": "ird.proxies", "mode": "joint", "proxy": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  // Same names, one cell changed: the fingerprint no longer matches.
  write("other.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rgrr", "rrsr"})));
  expect_input_error("infer -w other.json -t tables.json -p proxies.json --samples 8 --warmup 8",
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
    return "infer -w world.json -t tables.json -p " + proxies_file + " --samples 8 --warmup 8 --chains 1";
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

// --- outputs are never half-written ----------------------------------------------------------

TEST_F(Cli, FailingCommandLeavesExistingOutputIntact) {
  const std::string sentinel = "sentinel: must survive\n";
  write("bad.json", weights(-0.1, -0.2, -0.3, -0.4, 3.0));
  write("truncated.json", world(environment("a", {"rrrr", "rrrr"})).substr(0, 40));
  const std::vector<std::string> failing = {
      "plan -w world.json --weights bad.json -o out.json",
      "plan -w truncated.json --weights weights.json -o out.json",
      "tables -w truncated.json -m 5 -o out.json",
      "tables -w world.json -m 5 --threads -3 -o out.json",
      "design -w world.json --truth bad.json -o out.json",
      "infer -w world.json -p missing.json -m 5 -o out.json",
      "feasible -w world.json --truth bad.json -m 5 -o out.json",
      "generate -n 2 --seed x -o out.json",
  };
  for (const auto& args : failing) {
    write("out.json", sentinel);
    expect_input_error(args, {});
    EXPECT_EQ(read("out.json"), sentinel) << args;
    EXPECT_FALSE(fs::exists(path("out.json.tmp"))) << args;
  }
}

TEST_F(Cli, OutputPathThatIsADirectory) {
  fs::create_directories(path("outdir"));
  expect_input_error("plan -w world.json --weights weights.json -o outdir", {"outdir", "cannot"});
  EXPECT_TRUE(fs::is_directory(path("outdir")));
  EXPECT_FALSE(fs::exists(path("outdir.tmp")));  // no stray temporary left behind
  write("file", "x");
  expect_input_error("plan -w world.json --weights weights.json -o file/out.json", {"file/out.json", "cannot"});
  EXPECT_EQ(read("file"), "x");
}

TEST_F(Cli, AFullDiskIsASystemErrorNotBadInput) {
  // /dev/full accepts the open and fails every write with ENOSPC: exit 3, "system error".
  ASSERT_TRUE(fs::exists("/dev/full"));
  for (const std::string& args : {std::string("plan -w world.json --weights weights.json -o /dev/full"),
                                  std::string("tables -w world.json -m 20 -o /dev/full")}) {
    SCOPED_TRACE(args);
    Result r = run(args);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("ird: system error: --out: cannot write /dev/full: write failed: No space left on device"),
              std::string::npos)
        << r.err;
  }
  // Standard output on a full disk: the same.
  const std::string cmd = "cd '" + dir_.string() + "' && '" + std::string(IRD_CLI) +
                          "' plan -w world.json --weights weights.json >/dev/full 2>stderr.txt";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(status != -1 && WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_NE(read("stderr.txt")
                .find("ird: system error: --out: cannot write standard output: write failed: No space left on device"),
            std::string::npos)
      << read("stderr.txt");
}

TEST_F(Cli, PlotPathThatCannotBeWritten) {
  ASSERT_EQ(run("tables -w world.json -m 20 -o tables.json").code, 0);
  write("p.json",
        R"({"format": "ird.proxies", "mode": "joint", "proxy": )" + weights_body(-0.1, -0.2, -0.3, -0.4, -0.5) + "}");
  fs::create_directories(path("plotdir"));
  write("file", "x");
  expect_input_error("infer -w world.json -t tables.json -p p.json --samples 8 --warmup 8 --chains 1 --plot plotdir",
                     {"plotdir", "cannot"});
  expect_input_error("infer -w world.json -t tables.json -p p.json --samples 8 --warmup 8 --chains 1 --plot file/x.svg",
                     {"file/x.svg", "cannot"});
  EXPECT_EQ(read("file"), "x");
}

TEST_F(Cli, DemoWithBadConfig) {
  expect_input_error("demo --config missing.json --out-dir res", {"missing.json"});
  expect_input_error("demo --config weights.json --out-dir res", {"weights.json: format"});
  fs::create_directories(path("folder"));
  expect_input_error("demo --config folder --out-dir res", {"folder: is a directory, expected a JSON file"});
  EXPECT_FALSE(fs::exists(path("res/results.json")));
}

TEST_F(Cli, DemoOutDirThatIsAFileFailsBeforeTheStudy) {
  write("file", "x");
  for (const char* out : {"file", "file/sub"}) {
    SCOPED_TRACE(out);
    expect_input_error(std::string("demo -n 2 --designers 1 --out-dir ") + out,
                       {"--out-dir", "file is a file, expected a directory"});
    EXPECT_EQ(run(std::string("demo -n 2 --designers 1 --out-dir ") + out).out, "");  // the study never started
  }
  EXPECT_EQ(read("file"), "x");
}

TEST_F(Cli, DuplicateKeysAreRejected) {
  // nlohmann would keep the last "start" silently; the file must be fixed instead.
  write("w.json", world(environment("a", {"rrrr", "rrrr"}) + R"(, {"name": "b", "rows": ["rrrr", "rrrr"],
                        "start": [0, 0], "goal": [1, 3], "start": [1, 0]})"));
  expect_input_error("plan -w w.json --weights weights.json",
                     {"w.json: environments[1].start", "duplicate key \"start\""});
  write(
      "wd.json",
      R"({"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.2, "sand": -0.3, "water": -0.4, "lava": -0.5, "road": -0.9}})");
  expect_input_error("plan -w world.json --weights wd.json", {"wd.json: weights.road", "duplicate key"});
}

// --- happy paths -----------------------------------------------------------------------------

TEST_F(Cli, HelpExitsZero) {
  Result top = run("--help");
  EXPECT_EQ(top.code, 0) << top.err;
  for (const char* sub : {"generate", "plan", "tables", "design", "infer", "evaluate", "feasible", "demo"})
    EXPECT_NE(top.out.find(sub), std::string::npos) << sub;
  Result infer = run("infer --help");
  EXPECT_EQ(infer.code, 0) << infer.err;
  EXPECT_NE(infer.out.find("--proxies"), std::string::npos) << infer.out;
  EXPECT_NE(infer.out.find("--world"), std::string::npos) << infer.out;
}

TEST_F(Cli, GenerateIsDeterministic) {
  Result a = run("generate -n 3 --seed 5");
  ASSERT_EQ(a.code, 0) << a.err;
  Result b = run("generate -n 3 --seed 5");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_FALSE(a.out.empty());
  Result c = run("generate -n 3 --seed 6");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(a.out, c.out);  // the seed matters
  // The output is a world file that reads back.
  ird::json w = ird::json::parse(a.out);
  EXPECT_EQ(w["format"], "ird.environments");
  EXPECT_EQ(w["environments"].size(), 3u);
  write("gen.json", a.out);
  Result p = run("plan -w gen.json --weights weights.json");
  EXPECT_EQ(p.code, 0) << p.err;
  // Written with -o, the file holds the same JSON.
  ASSERT_EQ(run("generate -n 3 --seed 5 -o g1.json").code, 0);
  EXPECT_EQ(ird::json::parse(read("g1.json")), w);
}

TEST_F(Cli, PlanRewardIsWeightsDotFeatures) {
  const double theta[5] = {-0.1, -0.35, -0.5, -0.7, -0.95};
  const char* names[5] = {"road", "grass", "sand", "water", "lava"};
  write("truth.json", weights(theta[0], theta[1], theta[2], theta[3], theta[4]));
  Result r = run("plan -w '" + kTrain5 + "' --weights truth.json -o plans.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ird::json out = ird::json::parse(read("plans.json"));
  EXPECT_EQ(out["format"], "ird.plans");
  ird::json world_file = ird::json::parse(slurp(kTrain5));
  const auto& envs = world_file["environments"];
  const auto& plans = out["plans"];
  ASSERT_EQ(plans.size(), envs.size());
  ASSERT_EQ(plans.size(), 5u);
  for (std::size_t i = 0; i < plans.size(); ++i) {
    SCOPED_TRACE(plans[i]["environment"].dump());
    EXPECT_EQ(plans[i]["environment"], envs[i]["name"]);
    double dot = 0, length = 0;
    for (int f = 0; f < 5; ++f) {
      double phi = plans[i]["features"][names[f]].get<double>();
      EXPECT_GE(phi, 0.0);
      dot += theta[f] * phi;
      length += phi;
    }
    EXPECT_NEAR(plans[i]["reward"].get<double>(), dot, 1e-9);
    EXPECT_LT(dot, 0.0);  // every step costs
    const auto& path = plans[i]["trajectory"]["path"];
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), envs[i]["start"]);
    EXPECT_EQ(path.back(), envs[i]["goal"]);
    // Path length: straight steps 1, diagonals sqrt(2); the features sum to it.
    double walked = 0;
    for (std::size_t s = 1; s < path.size(); ++s) {
      int dr = std::abs(path[s][0].get<int>() - path[s - 1][0].get<int>());
      int dc = std::abs(path[s][1].get<int>() - path[s - 1][1].get<int>());
      ASSERT_EQ(std::max(dr, dc), 1);
      walked += (dr && dc) ? std::sqrt(2.0) : 1.0;
    }
    EXPECT_NEAR(length, walked, 1e-9);
  }
  // The grid's planner is exact: every plan optimal, counted in the summary, nothing on stderr.
  for (const auto& p : plans) {
    EXPECT_EQ(p["status"], "optimal");
    EXPECT_EQ(p["message"], "");
  }
  EXPECT_EQ(out["plan_status"],
            (ird::json{{"optimal", 5}, {"locally_optimal", 0}, {"not_converged", 0}, {"infeasible", 0}}));
  EXPECT_EQ(r.err, "");
  // Without -o the same plans go to standard output.
  Result s = run("plan -w '" + kTrain5 + "' --weights truth.json");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(ird::json::parse(s.out), out);
}

TEST_F(Cli, TablesDoNotDependOnThreads) {
  Result one = run("tables -w '" + kTrain5 + "' -m 300 --seed 3 --threads 1 -o t1.json");
  ASSERT_EQ(one.code, 0) << one.err;
  Result two = run("tables -w '" + kTrain5 + "' -m 300 --seed 3 --threads 2 -o t2.json");
  ASSERT_EQ(two.code, 0) << two.err;
  std::string a = read("t1.json"), b = read("t2.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  ird::json t = ird::json::parse(a);
  EXPECT_EQ(t["format"], "ird.proxy_tables");
  EXPECT_EQ(t["proxies"].size(), 300u);
  EXPECT_EQ(t["tables"].size(), 5u);
  // A different seed draws different proxies.
  ASSERT_EQ(run("tables -w '" + kTrain5 + "' -m 300 --seed 4 --threads 2 -o t3.json").code, 0);
  EXPECT_NE(read("t3.json"), a);
}

TEST_F(Cli, FullPipeline) {
  write("truth.json", weights(-0.1, -0.35, -0.5, -0.7, -0.95));
  const std::string w = "-w '" + kTrain5 + "'";
  Result design = run("design " + w + " --truth truth.json --candidates 300 --seed 2 -o proxies.json");
  ASSERT_EQ(design.code, 0) << design.err;
  ird::json proxies = ird::json::parse(read("proxies.json"));
  EXPECT_EQ(proxies["mode"], "independent");
  EXPECT_EQ(proxies["proxies"].size(), 5u);

  Result tables = run("tables " + w + " -m 500 -o tables.json");
  ASSERT_EQ(tables.code, 0) << tables.err;

  Result infer = run("infer " + w + " -p proxies.json -t tables.json --samples 200 --warmup 200 -o posterior.json");
  ASSERT_EQ(infer.code, 0) << infer.err;
  ird::json post = ird::json::parse(read("posterior.json"));
  EXPECT_EQ(post["format"], "ird.posterior");
  EXPECT_EQ(post["draws"].size(), 4u * 200u);  // default 4 chains
  for (const auto& d : post["draws"])
    for (const auto& x : d) {
      EXPECT_GE(x.get<double>(), -1.0);
      EXPECT_LE(x.get<double>(), -0.05);
    }

  Result eval =
      run("evaluate " + w + " --truth truth.json --posterior posterior.json --weights truth.json -n 5 -o regret.json");
  ASSERT_EQ(eval.code, 0) << eval.err;
  // A header and one row per policy: the truth as is, the posterior's mean and risk-averse plans.
  std::vector<std::string> lines;
  std::istringstream in(eval.out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u) << eval.out;
  EXPECT_NE(lines[0].find("regret"), std::string::npos) << eval.out;
  EXPECT_EQ(lines[1].rfind("truth", 0), 0u) << eval.out;
  EXPECT_EQ(lines[2].rfind("posterior, mean", 0), 0u) << eval.out;
  EXPECT_EQ(lines[3].rfind("posterior, risk-averse", 0), 0u) << eval.out;
  ird::json regret = ird::json::parse(read("regret.json"));
  ASSERT_EQ(regret["regret"].size(), 3u);
  EXPECT_NEAR(regret["regret"][0]["mean"].get<double>(), 0.0, 1e-9);  // the truth has no regret
  for (const auto& row : regret["regret"]) {
    EXPECT_EQ(row["per_environment"].size(), 5u);
    EXPECT_GE(row["mean"].get<double>(), -1e-9);
  }

  // The same files feed the next steps strictly: a posterior is not a weights file.
  expect_input_error("evaluate " + w + " --truth posterior.json --weights truth.json -n 2", {"posterior.json: format"});
}

}  // namespace

// --- the arm domain through the same commands ------------------------------------------------

const std::string kArm3 = std::string(IRD_DATA_DIR) + "/examples/arm/train3.json";

TEST_F(Cli, ArmPlanExportsEverythingAViewerNeeds) {
  write("arm_weights.json",
        R"({"format": "ird.weights", "weights": {"head": -0.8, "torso": -0.3, "vase": -0.5, "table": -0.1}})");
  Result r = run("plan -w '" + kArm3 + "' --weights arm_weights.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ird::json out = ird::json::parse(r.out);
  ASSERT_EQ(out["plans"].size(), 3u);
  for (const auto& p : out["plans"]) {
    EXPECT_TRUE(p["layout"].contains("table") && p["layout"].contains("person") && p["layout"].contains("vase"));
    EXPECT_EQ(p["trajectory"]["waypoints"].size(), 25u);
    EXPECT_EQ(p["trajectory"]["frames"][0].size(), 9u);  // base, 7 links, end effector
    EXPECT_EQ(p["trajectory"]["end_effector"].size(), 25u);
    double r_check = 0;  // reward = θ·φ
    const double w[] = {-0.8, -0.3, -0.5, -0.1};
    const char* names[] = {"head", "torso", "vase", "table"};
    for (int i = 0; i < 4; ++i) r_check += w[i] * p["features"][names[i]].get<double>();
    EXPECT_NEAR(p["reward"].get<double>(), r_check, 1e-9);
  }
}

TEST_F(Cli, ArmPlanReportsHowEachPlanWent) {
  // Starved of iterations, the optimiser stops early: each plan says so, the summary counts it,
  // and stderr names it.
  ird::json w = ird::json::parse(slurp(kArm3));
  w["domain"]["planner"] = {{"max_convexify_iterations", 1}, {"max_penalty_iterations", 1}};
  write("starved.json", w.dump());
  write("arm_weights.json",
        R"({"format": "ird.weights", "weights": {"head": -0.8, "torso": -0.3, "vase": -0.5, "table": -0.1}})");
  Result r = run("plan -w starved.json --weights arm_weights.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ird::json out = ird::json::parse(r.out);
  std::map<std::string, int> tally;
  int poor = 0;
  for (const auto& p : out["plans"]) {
    const std::string status = p["status"];
    tally[status] += 1;
    EXPECT_TRUE(status == "locally_optimal" || status == "not_converged" || status == "infeasible") << status;
    if (status == "locally_optimal") continue;
    ++poor;
    EXPECT_NE(p["message"], "");
    const std::string line = p["environment"].get<std::string>() + ": " + status + ": ";
    EXPECT_NE(r.err.find(line), std::string::npos) << r.err;
  }
  EXPECT_GT(poor, 0) << "the starved planner converged everywhere; the test shows nothing";
  for (const char* s : {"optimal", "locally_optimal", "not_converged", "infeasible"})
    EXPECT_EQ(out["plan_status"][s], tally[s]) << s;
  EXPECT_NE(r.err.find("plan: " + std::to_string(poor) + " of 3 plans:"), std::string::npos) << r.err;
}

TEST_F(Cli, ArmBadInputIsNamed) {
  write("arm_weights.json",
        R"({"format": "ird.weights", "weights": {"head": -0.8, "torso": -0.3, "vase": 2.5, "table": -0.1}})");
  expect_input_error("plan -w '" + kArm3 + "' --weights arm_weights.json",
                     {"arm_weights.json", "weights", "outside the proxy space"});
  ird::json w = ird::json::parse(slurp(kArm3));
  w["environments"][0]["person"]["head"]["radius"] = -0.1;
  write("bad_arm.json", w.dump());
  expect_input_error("plan -w bad_arm.json --weights weights.json",
                     {"bad_arm.json", "environments[0].person.head.radius"});
  w = ird::json::parse(slurp(kArm3));
  w["domain"]["planner"] = {{"waypoints", 1}};
  write("bad_spec.json", w.dump());
  expect_input_error("plan -w bad_spec.json --weights weights.json", {"bad_spec.json", "domain.planner.waypoints"});
}

TEST_F(Cli, ArmScenesThatCannotBePlannedAreNamed) {
  // Each scene problem of issue 12's "Bad input", as a user meets it: exit 2 and a message
  // naming the file, the scene and the field.
  const ird::json base = ird::json::parse(slurp(kArm3));
  auto expect_scene_error = [&](const std::function<void(ird::json&)>& edit, const std::vector<std::string>& expected) {
    ird::json w = base;
    edit(w["environments"][1]);
    write("bad_scene.json", w.dump());
    std::vector<std::string> all = {"bad_scene.json", "environments[1]"};
    all.insert(all.end(), expected.begin(), expected.end());
    expect_input_error("plan -w bad_scene.json --weights weights.json", all);
  };
  // An object overlapping the robot's base.
  expect_scene_error([](ird::json& e) { e["vase"]["base"] = {0.1, 0.0, 0.0}; }, {"vase", "robot's base"});
  expect_scene_error(
      [](ird::json& e) {
        e["person"]["torso"]["base"] = {0.1, 0.1, 0.1};
      },
      {"person.torso", "robot's base"});
  // A goal inside an object, and one out of reach.
  expect_scene_error(
      [](ird::json& e) {
        e["goal"] = {{"end_effector", {e["vase"]["base"][0], e["vase"]["base"][1], 0.1}}};
      },
      {"goal.end_effector", "inverse kinematics"});
  expect_scene_error([](ird::json& e) { e["goal"] = {{"end_effector", {2.5, 0.0, 0.4}}}; }, {"goal.end_effector"});
  // Infeasible starts: outside a joint limit; the arm folded into itself; the hand in the base.
  expect_scene_error([](ird::json& e) { e["start"][1] = 0.3; }, {"start[1]", "outside its limits"});
  const ird::arm::JacoKinematics kin;
  const ird::arm::Scene scene = ird::arm::parse_scene(base["environments"][1], "train3.json", kin);
  ird::Rng rng(5);
  int found = 0;
  for (auto kind : {ird::arm::CollisionCheck::Kind::kSelf, ird::arm::CollisionCheck::Kind::kBase}) {
    for (int trial = 0; trial < 200000; ++trial) {
      ird::arm::Config q;
      for (int j = 0; j < ird::arm::kDof; ++j)
        q[j] = std::uniform_real_distribution<double>(kin.limits().lower[j], kin.limits().upper[j])(rng);
      int which = 0;
      if (ird::arm::all_checks_clearance(kin, scene, q, &which) > -0.01) continue;
      const auto& check = ird::arm::collision_checks()[which];
      if (check.kind != kind) continue;
      // Only this kind collides: every object check clear.
      ird::arm::KinematicsData d;
      ird::arm::PointJacobian jac;
      kin.forward(q, d);
      bool objects_clear = true;
      for (int k = 0; k < ird::arm::kNumObjectChecks; ++k)
        objects_clear = objects_clear &&
                        ird::arm::check_clearance(kin, d, scene, ird::arm::collision_checks()[k], nullptr, jac) > 0;
      if (!objects_clear) continue;
      ++found;
      expect_scene_error([&](ird::json& e) { e["start"] = std::vector<double>(q.data(), q.data() + ird::arm::kDof); },
                         {"start", ird::arm::check_label(check), "collide"});
      break;
    }
  }
  EXPECT_EQ(found, 2);  // a self collision and a base collision were both tried
}

TEST_F(Cli, SecondInferenceLoadsTheCachedTables) {
  ASSERT_EQ(run("design -w world.json --truth weights.json --candidates 200 -o p.json").code, 0);
  const std::string infer = "infer -w world.json -p p.json -m 300 --samples 50 --warmup 50 --cache-dir cache ";
  Result first = run(infer + "-o a.json");
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.err.find("built and cached in cache"), std::string::npos) << first.err;
  Result second = run(infer + "-o b.json");
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.err.find("loaded from the cache in cache"), std::string::npos) << second.err;
  EXPECT_EQ(ird::json::parse(read("a.json"))["draws"], ird::json::parse(read("b.json"))["draws"]);
  Result none = run(infer + "--no-cache -o c.json");
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(none.err.find("cache"), std::string::npos) << none.err;
}
