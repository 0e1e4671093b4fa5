// Study files (ird.study, as `ird study --config` reads them); "training" may name
// train5.json beside the input or ../grid/train5.json. What is accepted is written back and
// must read back the same.
#include "fuzz_support.hpp"
#include "ird/studies/study_runner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size, "study.json");
  try {
    const StudyConfig c = read_study_config(path);
    IRD_CHECK(c.training.domain->proxy_space().contains(c.truth), "truth outside the proxy space");
    const json written = study_config_json(c, c.training_path);
    const std::string again_path = (fuzz::scratch() / "in" / "study-again.json").string();
    write_json_file(again_path, written);
    const StudyConfig again = read_study_config(again_path);
    IRD_CHECK(study_config_json(again, again.training_path) == written, "a study changed through its own file");
  } catch (const InputError&) {
  }
  return 0;
}
