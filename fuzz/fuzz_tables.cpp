// Parse, then use: proxy tables (ird.proxy_tables) of the bundled grid training set, then a
// short Metropolis run on them.
#include "fuzz_sampling.hpp"
#include "fuzz_support.hpp"
#include "ird/tables/proxy_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size);
  const World& w = fuzz::grid_world();
  const Domain& d = *w.domain;
  try {
    auto [proxies, tables] = parse_tables(read_json_file(path), path, d, w.environments);
    IRD_CHECK(tables.size() == w.environments.size(), "one table per environment");
    fuzz::sample_briefly(w, tables);
  } catch (const InputError&) {
  }
  return 0;
}
