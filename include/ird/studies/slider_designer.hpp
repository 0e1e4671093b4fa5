// A simulated designer that tunes sliders as a study participant does in the studio: it sees
// the desired trajectory in each training environment (planned with the true weights), starts
// from the studio's initial sliders, and repeats "look, move a slider, Run" until the
// trajectory matches the desired one or it gives up and submits the best it has seen. It
// perceives trajectories only (through the seam: features φ and trajectory distances), never
// the true weights or rewards. Every action is logged as the studio logs a person
// (StudyEvent, study_measures.hpp) with a time from the Keystroke-Level Model. The heuristic
// and the source of each rule: docs/algorithms.md, "Slider-tuning designer".
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/core/settings.hpp"
#include "ird/studies/study_measures.hpp"

namespace ird {

struct SliderDesignerOptions {
  static constexpr const char* kSettingsName = "SliderDesignerOptions";
  double perception_noise = 0.15;     ///< Weber fraction of what is seen (see Serialize)
  double choice_temperature = 0.1;    ///< Luce choice rule's τ
  double motor_noise = 0.1;           ///< relative scatter of a drag
  double initial_step = 0.25;         ///< first step, fraction of the slider's span
  double step_shrink = 0.5;           ///< step factor at a reversal
  int sliders_per_run = 1;            ///< sliders moved before each Run (at most the features)
  int max_runs_per_environment = 20;  ///< budget; joint gets environments × this
  int patience = 8;                   ///< Runs without a better trajectory before giving up
  double point_seconds = 1.1;         ///< KLM P
  double button_seconds = 0.1;        ///< KLM B (a click is 2 B)
  double mental_seconds = 1.35;       ///< KLM M; also one look at one environment
  double response_seconds = 0.1;      ///< KLM R: the planner's reply

  /// The field list (ird/core/settings.hpp): study files and docs/defaults.md read it.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        field("perception_noise", perception_noise)
            .range(0, 1)
            .doc("Weber fraction: feature differences and distances are seen × (1 + this·N(0,1)); smaller differences "
                 "go unnoticed")
            .why("size discrimination needs 0.07–0.14 (Solomon et al. 2011); paths judged by eye, a little worse"));
    a->Visit(field("choice_temperature", choice_temperature)
                 .above(0)
                 .doc("Luce choice rule over the noticed relative discrepancies: P(slider f) ∝ exp(r_f / τ)")
                 .why("mostly the largest discrepancy, sometimes another"));
    a->Visit(field("motor_noise", motor_noise)
                 .range(0, 1)
                 .doc("a drag lands at (1 + this·N(0,1)) × the intended distance")
                 .why("aimed movements scatter in proportion to their amplitude (Schmidt et al. 1979)"));
    a->Visit(field("initial_step", initial_step)
                 .above(0)
                 .at_most(1)
                 .doc("first step on a slider, as a fraction of its span")
                 .why("a first coarse drag of a quarter of the slider: four steps cross it"));
    a->Visit(field("step_shrink", step_shrink)
                 .above(0)
                 .below(1)
                 .doc("a slider's step is multiplied by this at each reversal")
                 .why("PEST's halving at each reversal (Taylor & Creelman 1967)"));
    a->Visit(field("sliders_per_run", sliders_per_run)
                 .range(1, 1000)
                 .doc("sliders moved before each Run, at most the features")
                 .why("one factor at a time: the change a Run shows has one cause"));
    a->Visit(field("max_runs_per_environment", max_runs_per_environment)
                 .range(1, 100000)
                 .doc("Run budget per environment; joint design gets environments × this")
                 .why("a budget a participant would plausibly spend; both conditions get the same total"));
    a->Visit(field("patience", patience)
                 .range(1, 100000)
                 .doc("gives up after this many Runs in a row without a better trajectory")
                 .why("satisficing (Simon 1955): give up after 8 Runs that show nothing better"));
    a->Visit(field("point_seconds", point_seconds)
                 .range(0, 3600)
                 .doc("KLM P: point with the mouse, seconds")
                 .why("Card, Moran & Newell 1980"));
    a->Visit(field("button_seconds", button_seconds)
                 .range(0, 3600)
                 .doc("KLM B: press or release the mouse button, seconds")
                 .why("Card, Moran & Newell 1980; a click is 2 B"));
    a->Visit(field("mental_seconds", mental_seconds)
                 .range(0, 3600)
                 .doc("KLM M: mental preparation, also one look at one environment, seconds")
                 .why("Card, Moran & Newell 1980"));
    a->Visit(field("response_seconds", response_seconds)
                 .range(0, 3600)
                 .doc("KLM R: the planner's reply to a Run, seconds")
                 .why("the studio's measured arm Run (the grid's is about 1 ms)"));
  }
  /// Names the first field out of range ("perception_noise: expected ...").
  bool IsValid(std::string* error) const;
};

/// What one condition produced: the submitted proxies (one per environment, or one for
/// joint), how many environments matched at the end, and the actions logged.
struct SliderSession {
  std::vector<Vector> proxies;
  int matched = 0;  ///< environments whose trajectory was the desired one at submission
  int runs = 0;
};

/// Plans the desired trajectories once; each design() call is then one simulated participant's
/// condition (planner calls, each through Environment::plan). Thread-safe: design() is const.
class SliderDesigner {
 public:
  /// Throws InputError on invalid options or true weights outside the proxy space.
  SliderDesigner(const Domain& domain, const EnvironmentSet& envs, const Vector& truth,
                 const SliderDesignerOptions& options);

  /// One condition, its actions appended to `log` (slider, run and submit events; the caller
  /// adds the start event) with times from `clock_ms`, which advances.
  SliderSession design(DesignMode condition, Rng& rng, std::vector<StudyEvent>& log, std::int64_t& clock_ms) const;

  /// The studio's initial sliders: the middle of the proxy space.
  const Vector& initial() const { return initial_; }

  /// What a Run showed of one environment: the plan's features and its distance to the desired
  /// trajectory. Runs with the same sliders in the same environment (every designer's first Run,
  /// the joint condition's first Run after the independent one) are planned once and shared:
  /// the planner is deterministic, so this changes no result.
  struct RunView {
    Vector features;
    double distance = 0;
  };
  /// Runs planned, and Runs answered from the shared ones (for tests and benchmarks).
  long runs_planned() const;
  long runs_shared() const;

 private:
  RunView run(int environment, const Vector& sliders) const;

  const Domain& domain_;
  const EnvironmentSet& envs_;
  SliderDesignerOptions options_;
  Vector initial_;
  Vector resolution_;          ///< the studio's slider step per feature
  std::vector<Plan> desired_;  ///< ξ*_θ* per environment
  mutable std::mutex mutex_;   ///< guards the shared Runs
  mutable std::map<std::pair<int, std::string>, RunView> runs_;
  mutable long shared_ = 0;
};

}  // namespace ird
