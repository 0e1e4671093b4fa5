// What every test of the `ird` binary shares: a fresh directory per test (so file names in
// messages are short and tests run in parallel; kept on failure, for a look), running the
// built binary there as a user would (a hang cut off by `timeout`, exit 124), and the check
// that bad input ends with exit 2 and a message naming what is wrong.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ird::testing {

namespace fs = std::filesystem;

struct Result {
  int code = -1;  ///< exit code; -1 when the process did not exit normally
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << p;
}

class CliFixture : public ::testing::Test {
 protected:
  /// `prefix` names the test's directory under the system's temporary folder.
  explicit CliFixture(std::string prefix = "ird-cli") : prefix_(std::move(prefix)) {}

  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (prefix_ + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + info->name());
    fs::remove_all(dir_);
    ASSERT_TRUE(fs::create_directories(dir_));
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);
  }

  fs::path path(const std::string& name) const { return dir_ / name; }
  void write(const std::string& name, const std::string& text) { spit(path(name), text); }
  std::string read(const std::string& name) const { return slurp(path(name)); }

  /// Runs `ird <args>` in the test directory; `env`, if given, are env(1)'s arguments before
  /// it (e.g. "-u IRD_DATA_DIR").
  Result run(const std::string& args, const std::string& env = "") const {
    const std::string launcher = env.empty() ? "" : "env " + env + " ";
    const std::string cmd = "cd '" + dir_.string() + "' && " + launcher + "timeout -k 10 300 '" + std::string(IRD_CLI) +
                            "' " + args + " >stdout.txt 2>stderr.txt";
    const int status = std::system(cmd.c_str());
    Result r;
    if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    r.out = read("stdout.txt");
    r.err = read("stderr.txt");
    return r;
  }

  /// Bad input: exit code 2, one clear message naming each of `expected`, no crash.
  Result expect_input_error(const std::string& args, const std::vector<std::string>& expected) {
    SCOPED_TRACE("ird " + args);
    Result r = run(args);
    EXPECT_EQ(r.code, 2) << "stderr: " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
    for (const auto& e : expected)
      EXPECT_NE(r.err.find(e), std::string::npos) << "expected \"" << e << "\" in stderr: " << r.err;
    return r;
  }

  std::string prefix_;
  fs::path dir_;
};

// --- a small grid world, the files most CLI tests start from -------------------------------

// World and weights files in the formats of include/ird/io/world_file.hpp and formats.hpp.
inline std::string environment(const std::string& name, const std::vector<std::string>& rows,
                               const std::string& start = "[0, 0]", const std::string& goal = "[1, 3]") {
  std::string r;
  for (const auto& row : rows) r += (r.empty() ? "\"" : ", \"") + row + "\"";
  return R"({"name": ")" + name + R"(", "rows": [)" + r + R"(], "start": )" + start + R"(, "goal": )" + goal + "}";
}

inline std::string world(const std::string& environments) {
  return R"({"format": "ird.environments", "domain": {"kind": "grid"}, "environments": [)" + environments + "]}";
}

inline std::string weights_body(double road, double grass, double sand, double water, double lava) {
  std::ostringstream os;
  os.precision(17);
  os << R"({"road": )" << road << R"(, "grass": )" << grass << R"(, "sand": )" << sand << R"(, "water": )" << water
     << R"(, "lava": )" << lava << "}";
  return os.str();
}

inline std::string weights(double road = -0.1, double grass = -0.35, double sand = -0.5, double water = -0.7,
                           double lava = -0.95) {
  return R"({"format": "ird.weights", "weights": )" + weights_body(road, grass, sand, water, lava) + "}";
}

inline const std::string kTrain5 = std::string(IRD_DATA_DIR) + "/examples/grid/train5.json";

// A test directory holding world.json (two small grid environments) and weights.json.
class Cli : public CliFixture {
 protected:
  void SetUp() override {
    CliFixture::SetUp();
    write("world.json", world(environment("a", {"rrrr", "rrrr"}) + ", " + environment("b", {"rgrr", "rrlr"})));
    write("weights.json", weights());
  }
};

}  // namespace ird::testing
