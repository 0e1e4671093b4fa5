// The `ird` command line's outputs are never half-written: a failing command leaves every
// existing output as it was, a full disk is a system error (exit 3) and not bad input, and an
// output that cannot be written fails before the work.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_fixture.hpp"

namespace fs = std::filesystem;

namespace {

using namespace ird::testing;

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
      "infer -w world.json -d missing.json -m 5 -o out.json",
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
  expect_input_error("infer -w world.json -t tables.json -d p.json --samples 8 --warmup 8 --chains 1 --plot plotdir",
                     {"plotdir", "cannot"});
  expect_input_error("infer -w world.json -t tables.json -d p.json --samples 8 --warmup 8 --chains 1 --plot file/x.svg",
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

TEST_F(Cli, TrainingSetProgressOnATerminalOnly) {
  // Rejection sampling can plan for minutes (the arm): under a pseudo-terminal (util-linux
  // `script`) stderr is a terminal and the accepted environments are shown; into a file not.
  const std::string args = "generate --training --truth weights.json -n 2 --proxies 200 --threads 1";
  const std::string cmd = "cd '" + dir_.string() + "' && timeout -k 10 300 script -qec \"'" + std::string(IRD_CLI) +
                          "' " + args + " -o a.json\" /dev/null > terminal.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string shown = slurp(dir_ / "terminal.txt");
  EXPECT_NE(shown.find("training set, attempt 1 of 200: environments accepted: "), std::string::npos) << shown;
  EXPECT_NE(shown.find(" environments planned)"), std::string::npos) << shown;
  Result to_file = run(args + " -o b.json");
  ASSERT_EQ(to_file.code, 0) << to_file.err;
  EXPECT_EQ(to_file.err.find("training set, attempt"), std::string::npos) << to_file.err;
  EXPECT_EQ(slurp(dir_ / "a.json"), slurp(dir_ / "b.json"));  // the progress changes nothing
}

}  // namespace
