// Parse, then use: binary proxy tables (.npz, ird.proxy_tables_npz) of the bundled grid
// training set, then a short Metropolis run on them; tables it accepts also survive the JSON
// format and their own archive unchanged.
#include "fuzz_sampling.hpp"
#include "fuzz_support.hpp"
#include "ird/tables/proxy_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size, "input.npz");
  const World& w = fuzz::grid_world();
  const Domain& d = *w.domain;
  try {
    auto [proxies, tables] = read_tables_file(path, d, w.environments);
    IRD_CHECK(tables.size() == w.environments.size(), "one table per environment");
    // What was accepted is written the same way again, in either format.
    auto [p2, t2] = parse_tables_npz(tables_npz(proxies, tables), path, d, w.environments);
    IRD_CHECK(tables_json(p2, t2) == tables_json(proxies, tables), "tables changed through their own archive");
    fuzz::sample_briefly(w, tables);
  } catch (const InputError&) {
  }
  return 0;
}
