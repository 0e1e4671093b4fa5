// Designed proxies (ird.proxies), against the grid's and the arm's training sets.
#include "fuzz_support.hpp"
#include "ird/io/formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size);
  for (const World* w : {&fuzz::grid_world(), &fuzz::arm_world()}) {
    const Domain& d = *w->domain;
    const auto names = fuzz::names_of(*w);
    try {
      const ProxySet p = parse_proxies(read_json_file(path), path, names, d.feature_names(), d.proxy_space());
      IRD_CHECK(p.proxies.size() == (p.mode == DesignMode::kJoint ? 1 : names.size()), "proxy count");
      for (const Vector& x : p.proxies) IRD_CHECK(d.proxy_space().contains(x), "proxy outside the box");
      const ProxySet q =
          parse_proxies(proxies_json(p, names, d.feature_names()), "p", names, d.feature_names(), d.proxy_space());
      IRD_CHECK(q.mode == p.mode && q.proxies == p.proxies, "proxies changed through their own file");
    } catch (const InputError&) {
    }
  }
  return 0;
}
