// CLI fault injection (docs/robustness.md): every subcommand, run as a user would, with each
// of its outputs turned into a directory, a full device (/dev/full), a path that cannot be
// created (under a regular file: root ignores file permissions, so a read-only file would not
// do), or the same file as one of its inputs; and with each of its inputs turned into a
// directory, a device (/dev/zero, /dev/null), an empty or a truncated file. Every run must
// exit 0 or 2 (bad input), or 3 where the system fails (a write to /dev/full: docs/cli.md) —
// never 1, a signal or a hang (a per-case timeout cuts it off) — and a run that fails must
// leave every existing output exactly as it was, with no temporary left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// One argument of a command line: literal text, an input file, or an output file.
struct Arg {
  enum Kind { kText, kInput, kOutput } kind;
  std::string text;  ///< the literal, or the flag of a file
  std::string file;  ///< the file's name in the test folder
};
Arg text(const std::string& t) { return {Arg::kText, t, ""}; }
Arg in(const std::string& flag, const std::string& file) { return {Arg::kInput, flag, file}; }
Arg out(const std::string& flag, const std::string& file) { return {Arg::kOutput, flag, file}; }

struct Command {
  std::string name;
  std::vector<Arg> args;
  bool runs_forever = false;                ///< studio: no valid run to check, faults must stop it at start
  std::vector<std::string> outputs_in_dir;  ///< demo: files inside its --out-dir output
};

const std::string kData = IRD_DATA_DIR;

// Small valid inputs, written into every case's folder.
std::map<std::string, std::string> input_files() {
  const std::string truth =
      R"({"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}})";
  const std::string world = R"({"format": "ird.environments", "domain": {"kind": "grid"}, "environments": [
    {"name": "a", "rows": ["rrrr", "rgsr"], "start": [0, 0], "goal": [1, 3]},
    {"name": "b", "rows": ["rgrr", "rrlw"], "start": [0, 0], "goal": [1, 3]}]})";
  return {
      {"world.json", world},
      {"weights.json", truth},
      {"spec.json", R"({"kind": "grid", "random": {"rows": 5, "cols": 5, "patches": 5}})"},
      {"proxies.json",
       R"({"format": "ird.proxies", "mode": "joint", "proxy": {"road": -0.2, "grass": -0.3, "sand": -0.5, "water": -0.7, "lava": -0.9}})"},
      {"prior.json", R"({"kind": "uniform"})"},
      {"experiment.json",
       R"({"format": "ird.experiment", "training": "world.json", "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95},
          "designers": 1, "designer": {"candidates": 20}, "proxies": 20, "test_count": 2,
          "sampler": {"chains": 1, "warmup": 10, "samples": 10, "thin": 1}})"},
      {"project.json", R"({"format": "ird.project", "id": "p", "title": "p", "world": "world.json"})"},
      {"mystudy.json", R"({"format": "ird.study", "kind": "main", "training": "world.json",
          "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95},
          "designers": 1, "models": ["boltzmann"], "joint_normalisers": ["product"], "proxies": 20, "test_count": 2,
          "boltzmann": {"candidates": 20}, "sampler": {"chains": 1, "warmup": 10, "samples": 10, "thin": 1}})"},
  };
}

std::vector<Command> commands() {
  return {
      {"generate", {text("generate -n 2"), in("--spec", "spec.json"), out("-o", "out.json")}, false, {}},
      {"plan",
       {text("plan"), in("-w", "world.json"), in("--weights", "weights.json"), out("-o", "out.json")},
       false,
       {}},
      {"tables", {text("tables -m 5"), in("-w", "world.json"), out("-o", "out.json")}, false, {}},
      {"design",
       {text("design --candidates 20"), in("-w", "world.json"), in("--truth", "weights.json"), out("-o", "out.json")},
       false,
       {}},
      {"infer",
       {text("infer --chains 1 --warmup 8 --samples 8 --thin 1"), in("-w", "world.json"), in("-d", "proxies.json"),
        in("-t", "tables.json"), in("--prior", "prior.json"), out("-o", "out.json"), out("--plot", "plot.svg")},
       false,
       {}},
      {"evaluate",
       {text("evaluate"), in("-w", "world.json"), in("--truth", "weights.json"), in("--test", "world.json"),
        in("--weights", "proxies.json"), in("--posterior", "posterior.json"), out("-o", "out.json"),
        out("--plot", "plot.svg")},
       false,
       {}},
      {"feasible",
       {text("feasible"), in("-w", "world.json"), in("--truth", "weights.json"), in("-t", "tables.json"),
        out("-o", "out.json")},
       false,
       {}},
      {"demo",
       {text("demo"), in("--config", "experiment.json"), out("--out-dir", "res")},
       false,
       {"results.json", "regret.svg", "posterior.svg"}},
      {"study",
       {text("study --quiet"), in("--config", "mystudy.json"), out("--out-dir", "res")},
       false,
       {"study.json", "report.md", "study-boltzmann-product.csv"}},
      {"analyze",
       {text("analyze"), in("", "export.csv"), out("--out-dir", "res")},
       false,
       {"analysis.json", "report.html", "conditions.svg"}},
      {"studio", {text("studio --port 0"), in("--project", "project.json"), out("--db", "studio.db")}, true, {}},
  };
}

struct Outcome {
  int code = -1;  ///< exit code; -1 for a signal
  std::string err;
};

class FaultInjection : public ::testing::TestWithParam<Command> {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() / ("ird-faults-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(root_, ec);
  }

  // A fresh folder with the valid inputs (and tables and a posterior made from them).
  fs::path fresh_case() {
    const fs::path dir = root_ / ("case-" + std::to_string(cases_++));
    fs::create_directories(dir);
    for (const auto& [name, body] : input_files()) spit(dir / name, body);
    if (made_.empty()) {
      // The inputs other commands write: tables, a posterior and a study's CSV (made once, then copied).
      EXPECT_EQ(run(dir, "tables -w world.json -m 20 -o tables.json").code, 0);
      EXPECT_EQ(
          run(dir,
              "infer -w world.json -d proxies.json -t tables.json --chains 1 --warmup 8 --samples 8 -o posterior.json")
              .code,
          0);
      EXPECT_EQ(run(dir, "study --quiet --config mystudy.json --out-dir made-study").code, 0);
      made_["tables.json"] = slurp(dir / "tables.json");
      made_["posterior.json"] = slurp(dir / "posterior.json");
      made_["export.csv"] = slurp(dir / "made-study" / "study-boltzmann-product.csv");  // what analyze reads
    }
    for (const auto& [name, body] : made_) spit(dir / name, body);
    return dir;
  }

  static Outcome run(const fs::path& dir, const std::string& args) {
    // The per-case limit is generous (sanitizer builds are slow); a hang is cut off and fails.
    const std::string cmd = "cd '" + dir.string() + "' && timeout -k 5 120 '" + std::string(IRD_CLI) + "' " + args +
                            " </dev/null >stdout.txt 2>stderr.txt";
    const int status = std::system(cmd.c_str());
    Outcome o;
    if (status != -1 && WIFEXITED(status)) o.code = WEXITSTATUS(status);
    o.err = slurp(dir / "stderr.txt");
    return o;
  }

  // The command line with argument `replaced` (index) given `value` instead of its file.
  static std::string line(const Command& c, int replaced = -1, const std::string& value = "") {
    std::string s;
    for (std::size_t i = 0; i < c.args.size(); ++i) {
      const Arg& a = c.args[i];
      const std::string flag = a.text.empty() ? "" : a.text + " ";  // empty: a positional argument
      s += (s.empty() ? "" : " ") +
           (a.kind == Arg::kText ? a.text : flag + "'" + (static_cast<int>(i) == replaced ? value : a.file) + "'");
    }
    return s;
  }

  // Every regular file an output would replace: sentinels written before the run.
  static std::vector<fs::path> output_files(const Command& c, const fs::path& dir) {
    std::vector<fs::path> files;
    if (c.runs_forever) return files;  // the studio's database: a sentinel text would not be one
    for (const Arg& a : c.args)
      if (a.kind == Arg::kOutput) {
        if (c.outputs_in_dir.empty())
          files.push_back(dir / a.file);
        else
          for (const auto& f : c.outputs_in_dir) files.push_back(dir / a.file / f);
      }
    return files;
  }

  // Runs one faulty case and checks the rules; `broken` is the file a fault replaced (not
  // checked for content).
  void check_case(const Command& c, const fs::path& dir, const std::string& args, const std::string& what,
                  const std::vector<fs::path>& broken = {}, bool system_fault = false) {
    SCOPED_TRACE(c.name + ": " + what + ": ird " + args);
    // Sentinels in every output that still is a regular file (or can be one), and the inputs' texts.
    std::map<fs::path, std::string> before;
    for (const fs::path& f : output_files(c, dir)) {
      if (std::find(broken.begin(), broken.end(), f) != broken.end()) continue;
      std::error_code ec;
      fs::create_directories(f.parent_path(), ec);
      const auto st = fs::symlink_status(f, ec);
      if (!fs::exists(st)) spit(f, "sentinel " + f.filename().string() + "\n");
      if (fs::is_regular_file(fs::symlink_status(f, ec))) before[f] = slurp(f);
    }
    for (const auto& [name, body] : input_files()) {
      std::error_code ec;
      if (fs::is_regular_file(fs::symlink_status(dir / name, ec))) before[dir / name] = slurp(dir / name);
    }
    const Outcome o = run(dir, args);
    // A full device is the system failing (exit 3), unless the command refuses the path first (2).
    const bool allowed = system_fault ? (o.code == 2 || o.code == 3) : (o.code == 0 || o.code == 2);
    EXPECT_TRUE(allowed) << "exit " << o.code << (o.code == 124 || o.code == 137 ? " (timed out)" : "")
                         << "; stderr: " << o.err;
    EXPECT_EQ(o.err.find("internal error"), std::string::npos) << o.err;
    if (o.code != 0) {
      ++failures_;
      for (const auto& [f, text] : before) EXPECT_EQ(slurp(f), text) << f << " changed by a failing run";
      for (const auto& e : fs::recursive_directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "stray temporary " << e.path();
    }
    ++cases_run_;
  }

  fs::path root_;
  int cases_ = 0, cases_run_ = 0, failures_ = 0;
  std::map<std::string, std::string> made_;
};

TEST_P(FaultInjection, ExitsZeroTwoOrThreeAndKeepsOutputsOnFailure) {
  const Command& c = GetParam();
  // The valid run works, so the faults below are what fails.
  if (!c.runs_forever) {
    const fs::path dir = fresh_case();
    const Outcome o = run(dir, line(c));
    ASSERT_EQ(o.code, 0) << "ird " << line(c) << ": " << o.err;
  }
  int input_faults = 0, output_faults = 0;
  for (std::size_t i = 0; i < c.args.size(); ++i) {
    const Arg& a = c.args[i];
    const int at = static_cast<int>(i);
    if (a.kind == Arg::kInput) {
      // Inputs: a directory, devices, an empty file, a truncated file.
      for (const char* device : {"/dev/zero", "/dev/null"}) {
        const fs::path dir = fresh_case();
        check_case(c, dir, line(c, at, device), a.text + " " + device);
      }
      {
        const fs::path dir = fresh_case();
        fs::create_directories(dir / "folder");
        check_case(c, dir, line(c, at, "folder"), a.text + " a directory");
      }
      {
        const fs::path dir = fresh_case();
        spit(dir / a.file, "");
        check_case(c, dir, line(c), a.text + " empty");
      }
      {
        const fs::path dir = fresh_case();
        const std::string whole = slurp(dir / a.file);
        spit(dir / a.file, whole.substr(0, whole.size() / 2));
        check_case(c, dir, line(c), a.text + " truncated");
      }
      input_faults += 5;
      continue;
    }
    if (a.kind != Arg::kOutput) continue;
    const bool in_dir = !c.outputs_in_dir.empty();
    // The files this output writes: itself, or (demo) each file of its folder.
    std::vector<std::string> targets;
    if (in_dir)
      for (const auto& f : c.outputs_in_dir) targets.push_back(a.file + "/" + f);
    else
      targets.push_back(a.file);
    std::string first_input;
    for (const Arg& b : c.args)
      if (b.kind == Arg::kInput && first_input.empty()) first_input = b.file;
    for (const std::string& target : targets) {
      {  // a directory where the file should be
        const fs::path dir = fresh_case();
        fs::create_directories(dir / target);
        check_case(c, dir, line(c), target + " is a directory", {dir / target});
        EXPECT_TRUE(fs::is_directory(dir / target));
      }
      {  // a full device (through a link, so the argument stays a plain name)
        const fs::path dir = fresh_case();
        fs::create_directories((dir / target).parent_path());
        fs::create_symlink("/dev/full", dir / target);
        check_case(c, dir, line(c), target + " -> /dev/full", {dir / target}, true);
      }
      {  // the same file as an input (through a link)
        const fs::path dir = fresh_case();
        fs::create_directories((dir / target).parent_path());
        fs::create_symlink(fs::absolute(dir / first_input), dir / target);
        check_case(c, dir, line(c), target + " -> the input " + first_input, {dir / target});
      }
      output_faults += 3;
    }
    {  // a path that cannot be created: under a regular file
      const fs::path dir = fresh_case();
      spit(dir / "file", "a regular file\n");
      check_case(c, dir, line(c, at, "file/" + a.file), a.text + " under a regular file");
      EXPECT_EQ(slurp(dir / "file"), "a regular file\n");
    }
    if (!in_dir) {
      {  // the device named directly
        const fs::path dir = fresh_case();
        check_case(c, dir, line(c, at, "/dev/full"), a.text + " /dev/full", {}, true);
      }
      {  // an input's own name
        const fs::path dir = fresh_case();
        check_case(c, dir, line(c, at, first_input), a.text + " " + first_input);
      }
      output_faults += 2;
    }
    output_faults += 1;
  }
  EXPECT_GT(input_faults, 0);
  EXPECT_GT(output_faults, 0);
  EXPECT_EQ(cases_run_, input_faults + output_faults);
  EXPECT_GT(failures_, 0);  // faults do make commands fail (and those failures were checked)
}

INSTANTIATE_TEST_SUITE_P(EverySubcommand, FaultInjection, ::testing::ValuesIn(commands()),
                         [](const ::testing::TestParamInfo<Command>& param) { return param.param.name; });

// Issue 15, finding 3: `infer -o DIR --plot plot.svg` failed after replacing plot.svg.
TEST(FailedCommands, LeaveEveryOutputAsItWas) {
  const fs::path dir = fs::temp_directory_path() / ("ird-faults-plot-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "outdir");
  for (const auto& [name, body] : input_files()) spit(dir / name, body);
  auto ird = [&](const std::string& args) {
    const std::string cmd = "cd '" + dir.string() + "' && timeout -k 5 120 '" + std::string(IRD_CLI) + "' " + args +
                            " >/dev/null 2>stderr.txt";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(ird("tables -w world.json -m 20 -o tables.json"), 0);
  spit(dir / "plot.svg", "old plot\n");
  EXPECT_EQ(ird("infer -w world.json -d proxies.json -t tables.json --chains 1 --warmup 8 --samples 8 -o outdir --plot "
                "plot.svg"),
            2);
  EXPECT_EQ(slurp(dir / "plot.svg"), "old plot\n");
  EXPECT_EQ(
      ird("infer -w world.json -d proxies.json -t tables.json --chains 1 --warmup 8 --samples 8 -o posterior.json"), 0);
  EXPECT_EQ(
      ird("evaluate -w world.json --truth weights.json --posterior posterior.json -n 2 -o /dev/full --plot plot.svg"),
      3);
  EXPECT_EQ(slurp(dir / "plot.svg"), "old plot\n");
  EXPECT_NE(slurp(dir / "stderr.txt").find("/dev/full"), std::string::npos) << slurp(dir / "stderr.txt");
  // The same commands with good outputs replace both.
  EXPECT_EQ(
      ird("evaluate -w world.json --truth weights.json --posterior posterior.json -n 2 -o regret.json --plot plot.svg"),
      0);
  EXPECT_NE(slurp(dir / "plot.svg"), "old plot\n");
  fs::remove_all(dir);
}

}  // namespace
