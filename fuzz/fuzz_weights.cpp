// Weights files (ird.weights), against the grid's and the arm's features and proxy spaces.
#include "fuzz_support.hpp"
#include "ird/io/formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size);
  for (const World* w : {&fuzz::grid_world(), &fuzz::arm_world()}) {
    const Domain& d = *w->domain;
    try {
      const Vector theta = parse_weights(read_json_file(path), path, d.feature_names(), d.proxy_space());
      IRD_CHECK(d.proxy_space().contains(theta), "accepted weights outside the proxy space");
      IRD_CHECK(parse_weights(weights_json(theta, d.feature_names()), "w", d.feature_names(), d.proxy_space()) == theta,
                "weights changed through their own file");
    } catch (const InputError&) {
    }
  }
  return 0;
}
