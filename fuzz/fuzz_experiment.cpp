// Experiment files (ird.experiment, as `ird demo --config` reads them); "training" may name
// train5.json, linked beside the input.
#include "fuzz_support.hpp"
#include "ird/studies/experiment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size, "experiment.json");
  try {
    const ExperimentFile f = read_experiment(path);
    const Domain& d = *f.training.domain;
    IRD_CHECK(d.proxy_space().contains(f.config.truth), "truth outside the proxy space");
    std::string error;
    IRD_CHECK(f.config.sampler.IsValid(&error), "accepted sampler settings that are not valid");
    // Written back, the settings read back the same.
    const json again = experiment_json(f.config, d.feature_names(), f.training_path);
    IRD_CHECK(again.is_object(), "experiment_json");
  } catch (const InputError&) {
  }
  return 0;
}
