// Shared by the libFuzzer harnesses (docs/robustness.md): each feeds its input to one of the
// readers the CLI and the studio use, the way they use it (from a file), and where a reader
// accepts the input, uses what it read. Bad input must end in ird::InputError; any other
// exception, a crash, a sanitizer report, a hang (-timeout) or unbounded memory (-rss_limit_mb)
// is a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ird/domains/builtin.hpp"
#include "ird/io/world_file.hpp"

namespace ird::fuzz {

/// This process's scratch folder, $TMPDIR/ird-fuzz-PID, with the bundled training sets linked
/// where experiment and project files refer to them ("train5.json" beside the input,
/// "../grid/train5.json", "../arm/train3.json").
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    // The grid and arm domains, registered as the CLI and the studio do at start. (Here, not
    // in an unused inline variable, whose initialiser a compiler need not emit.)
    register_builtin_domains();
    const fs::path d = fs::temp_directory_path() / ("ird-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d / "in");
    fs::create_directories(d / "grid");
    fs::create_directories(d / "arm");
    const fs::path data(IRD_DATA_DIR);
    std::error_code ec;
    fs::create_symlink(data / "examples/grid/train5.json", d / "in/train5.json", ec);
    fs::create_symlink(data / "examples/grid/train5.json", d / "grid/train5.json", ec);
    fs::create_symlink(data / "examples/arm/train3.json", d / "arm/train3.json", ec);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(fs::temp_directory_path() / ("ird-fuzz-" + std::to_string(::getpid())), ignored);
    });
    return d;
  }();
  return dir;
}

/// Writes bytes to the scratch folder's in/NAME and returns its path.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name = "input.json") {
  const std::string path = (scratch() / "in" / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Splits an input at its first NUL byte (a harness reading two files); the second part is
/// empty when there is none.
inline std::pair<std::string, std::string> split_at_nul(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const auto nul = all.find('\0');
  if (nul == std::string::npos) return {all, ""};
  return {all.substr(0, nul), all.substr(nul + 1)};
}

/// A bundled world, read once (examples/grid/train5.json, examples/arm/train3.json).
inline const World& bundled(const std::string& relative) {
  scratch();
  static std::map<std::string, World> worlds;
  auto it = worlds.find(relative);
  if (it == worlds.end()) it = worlds.emplace(relative, read_world(std::string(IRD_DATA_DIR) + "/" + relative)).first;
  return it->second;
}
inline const World& grid_world() { return bundled("examples/grid/train5.json"); }
inline const World& arm_world() { return bundled("examples/arm/train3.json"); }

inline std::vector<std::string> names_of(const World& w) {
  std::vector<std::string> n;
  for (const auto& e : w.environments) n.push_back(e->name());
  return n;
}

}  // namespace ird::fuzz
