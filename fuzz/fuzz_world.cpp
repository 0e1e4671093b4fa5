// Environments files (ird.environments), grid and arm: read, then write and read back.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size);
  try {
    World w = read_world(path);
    // What is accepted is written back in the same format and reads back the same.
    const json written = world_json(*w.domain, w.environments);
    World again = parse_world(written, "written");
    IRD_CHECK(world_json(*again.domain, again.environments) == written, "a world changed through its own file");
    for (std::size_t i = 0; i < w.environments.size(); ++i)
      IRD_CHECK(fingerprint(*w.environments[i]) == fingerprint(*again.environments[i]), "fingerprint changed");
  } catch (const InputError&) {
  }
  return 0;
}
