// Studio project files (ird.project); "world" may name ../grid/train5.json or
// ../arm/train3.json, linked beside the input's folder.
#include "fuzz_support.hpp"
#include "ird/studio/project.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size, "project.json");
  try {
    const auto p = studio::read_project(path);
    const json detail = p->detail_json();
    IRD_CHECK(detail.is_object(), "detail_json");
    const Vector mid = p->default_weights();
    IRD_CHECK(p->weights(p->weights_json(mid), "w") == mid, "weights changed through their JSON");
  } catch (const InputError&) {
  }
  return 0;
}
