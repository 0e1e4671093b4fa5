// The installed-binary behaviour of `ird`: --version, where it finds its bundled data
// (IRD_DATA_DIR, then next to the executable: build/share/ird in the build tree), and the arm's
// `nlp` method exactly when Ipopt is built in. Runs the built binary as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_fixture.hpp"
#include "ird/config.hpp"

namespace fs = std::filesystem;

namespace {

using namespace ird::testing;

class Installed : public CliFixture {
 protected:
  Installed() : CliFixture("ird-data-dir") {}
  /// Runs `ird <args>` in the test directory with `env` ("" or "IRD_DATA_DIR=..."), never with
  /// the caller's IRD_DATA_DIR.
  Result run(const std::string& env, const std::string& args) const {
    return CliFixture::run(args, "-u IRD_DATA_DIR " + env);
  }
  /// The folder `ird --version` reports as its bundled data ("" when the line is missing).
  static std::string reported_data_dir(const std::string& out) {
    const std::string key = "\nbundled data: ";
    const auto at = out.find(key);
    if (at == std::string::npos) return "";
    const auto end = out.find('\n', at + key.size());
    return out.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
  }
};

TEST_F(Installed, VersionNamesTheVersionIpoptAndTheDataFoundBesideTheBinary) {
  Result r = run("", "--version");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind(std::string("ird ") + IRD_VERSION + "\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(IRD_HAVE_IPOPT ? "Ipopt: yes" : "Ipopt: no"), std::string::npos) << r.out;
  // Without IRD_DATA_DIR: build/apps/ird -> build/share/ird, whose examples/ is the source tree's.
  const std::string data = reported_data_dir(r.out);
  ASSERT_FALSE(data.empty()) << r.out;
  EXPECT_EQ(fs::path(data).filename(), "ird") << data;
  EXPECT_TRUE(fs::equivalent(fs::path(data) / "examples", fs::path(IRD_DATA_DIR) / "examples")) << data;
}

TEST_F(Installed, DataDirFromTheEnvironmentComesFirst) {
  Result r = run(std::string("IRD_DATA_DIR='") + IRD_DATA_DIR + "'", "--version");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(reported_data_dir(r.out), IRD_DATA_DIR) << r.out;
}

TEST_F(Installed, ABadDataDirIsBadInputNamingTheVariable) {
  Result r = run("IRD_DATA_DIR=/nonexistent/ird", "demo -n 2 --designers 1 --out-dir res");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("IRD_DATA_DIR=/nonexistent/ird"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("examples/"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "res" / "results.json"));
  // The studio's bundled projects come from the same folder (a hang here ends at the timeout).
  Result s = run("IRD_DATA_DIR=/nonexistent/ird", "studio --port 0 --db s.db");
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_NE(s.err.find("IRD_DATA_DIR=/nonexistent/ird"), std::string::npos) << s.err;
  // --version still answers, and says what is wrong.
  Result v = run("IRD_DATA_DIR=/nonexistent/ird", "--version");
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(reported_data_dir(v.out).find("not found"), std::string::npos) << v.out;
}

TEST_F(Installed, TheNlpMethodExactlyWhenIpoptIsBuiltIn) {
  std::ofstream(dir_ / "arm.json") << R"({"kind": "arm", "planner": {"method": "nlp"}})";
  Result r = run("", "generate --spec arm.json -n 1 -o envs.json");
  if (IRD_HAVE_IPOPT) {
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(slurp(dir_ / "envs.json").find("\"nlp\""), std::string::npos);
  } else {
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("arm.json: planner.method"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("needs Ipopt"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "envs.json"));
  }
}

}  // namespace
