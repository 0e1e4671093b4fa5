// Study mode's measures (the paper's grid and Jaco studies): everything a study reports is
// derived from a participant's event log (time per condition and per environment, run counts,
// slider reversals), plus the regret of what the participant submitted on the study's test
// environments and the Likert answers Q1–Q6. Pure functions: no server, no database; the
// studio's study routes (studio/study.hpp) store the log and call these, and simulated
// studies log their designers' actions the same way. Exact definitions: docs/studio.md,
// "Study measures".
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/inference/prior.hpp"
#include "ird/io/formats.hpp"
#include "ird/studies/combine.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

// The two conditions of a study are the library's design modes (ird::DesignMode: independent,
// joint), named by mode_name / parse_mode (ird/io/formats.hpp).

/// Condition order of a study: the grid study put independent first for everyone; the arm
/// study counterbalanced.
enum class StudyOrder { kIndependentFirst, kCounterbalanced };
/// "independent_first" or "counterbalanced".
const char* order_name(StudyOrder o);
/// Reads an order name; throws InputError naming `where` otherwise.
StudyOrder parse_order(const std::string& s, const std::string& where);
/// Conditions of the participant created `index`-th (0-based) in a study, in the order they
/// are done: independent first, or (counterbalanced) independent first for even indices and
/// joint first for odd ones, so any even number of participants is exactly balanced.
std::array<DesignMode, 2> condition_order(StudyOrder order, int index);

/// One logged action of a participant. Times are the server's clock when the action was
/// stored, in milliseconds since the Unix epoch.
struct StudyEvent {
  enum class Type { kStart, kSlider, kRun, kSubmit, kQuestionnaire };
  Type type = Type::kSlider;
  std::int64_t time_ms = 0;
  /// The condition the action belongs to (slider, run, submit); ignored for start and
  /// questionnaire.
  DesignMode condition = DesignMode::kIndependent;
  std::string environment;  ///< slider and run: the environment's name; "" for joint (all)
  std::string feature;      ///< slider only
  double value = 0;         ///< slider only: the slider's new value
};
/// "start", "slider", "run", "submit", "questionnaire".
const char* event_type_name(StudyEvent::Type t);
StudyEvent::Type parse_event_type(const std::string& s, const std::string& where);

/// The measures of one condition of one participant.
struct ConditionMeasures {
  DesignMode condition = DesignMode::kIndependent;
  int position = 0;                ///< 1 or 2: when the participant did this condition
  std::int64_t started_ms = -1;    ///< condition 1: the start event; 2: condition 1's submit; -1 none
  std::int64_t submitted_ms = -1;  ///< this condition's submit; -1 while not submitted
  /// submitted − started, in seconds; NaN while not submitted.
  double total_seconds = 0;
  /// Time per environment, seconds: each gap between consecutive actions of the condition
  /// (from its start to its submit) goes to the environment of the later action; gaps ending
  /// in an action without environment (joint actions, the submit) are unattributed. Only
  /// environments with time appear. Σ seconds + unattributed_seconds = total_seconds.
  std::map<std::string, double> seconds;
  double unattributed_seconds = 0;
  int runs_total = 0;
  std::map<std::string, int> runs;  ///< per environment ("" for joint runs)
  int slider_events = 0;
  /// Slider reversals ("back and forth"): per environment ("" joint) × feature, the number of
  /// sign changes between successive non-zero differences of the slider's values, starting
  /// from its initial value. Only pairs with a slider event appear.
  std::map<std::string, std::map<std::string, int>> reversals;
  int reversals_total = 0;
};

/// Derives both conditions' measures (in `order`'s order) from a participant's log (in the
/// order it was stored; times non-decreasing). `initial` (size k, the domain's feature order)
/// is every slider's value at the start of a condition. Throws InputError on a slider event
/// naming an unknown feature.
std::array<ConditionMeasures, 2> derive_measures(const std::vector<StudyEvent>& log,
                                                 const std::array<DesignMode, 2>& order,
                                                 const std::vector<std::string>& features, const Vector& initial);

/// The current sliders of one condition replayed from the log: independent, one proxy per
/// environment of `environments` (in that order); joint, one proxy. Starts from `initial`;
/// events naming unknown environments or features are ignored.
std::vector<Vector> replay_proxies(const std::vector<StudyEvent>& log, DesignMode condition,
                                   const std::vector<std::string>& environments,
                                   const std::vector<std::string>& features, const Vector& initial);

/// Regret of a submission: mean over the test environments of R(ξ*_θ*; θ*) − R(ξ; θ*).
struct SubmissionScore {
  /// Independent: planning with the posterior mean; joint: planning with the proxy itself.
  double nominal = 0;
  /// Joint: planning with the mean of the augmented-joint posterior; NaN for independent
  /// (its nominal already is the IRD posterior's; the paper compares the two).
  double augmented = 0;
  /// Risk-averse planning with the condition's posterior (independent, augmented joint).
  double risk_averse = 0;
  Vector posterior_mean;       ///< of the independent or augmented posterior, size k
  std::string sampler_status;  ///< the sampler summary's status name ("ok", ...)
  /// Test environments where one of the submission's plans beat the given reference
  /// (ScoringSetup::reference): there the reference is that plan (regret stays ≥ 0).
  int reference_beaten = 0;
};

/// What scoring needs of a study's project; the pointers outlive the call.
struct ScoringSetup {
  const Domain* domain = nullptr;
  const EnvironmentSet* training = nullptr;                      ///< the environments the participant designed in
  const std::vector<ProxyTable>* tables = nullptr;               ///< of `training`, e.g. from cached_tables
  const EnvironmentSet* tests = nullptr;                         ///< the study's held-out test environments
  double beta = 20;                                              ///< the observation model's β
  JointNormaliser joint_normaliser = JointNormaliser::kProduct;  ///< augmented joint's Ẑ
  Prior prior;                                                   ///< support of dimension 0: uniform on the proxy space
  SamplerOptions sampler;                                        ///< progress is switched off
  RiskAverseOptions risk;
  /// False: no risk-averse policy is planned and SubmissionScore::risk_averse is NaN (the
  /// paper's arm study measured no risk-averse regret; it costs S + 1 plans per environment).
  bool risk_averse = true;
  /// Planned once for `tests` and the truth (regret_reference); nullptr: planned per call.
  const RegretReference* reference = nullptr;
  PolicyPlanCache* plans = nullptr;  ///< shares plans with the same weights across calls; nullptr: none
  Execution execution{1, false};     ///< for sampling and regret
};

/// Scores a submission against the hidden truth: `proxies` has one proxy per training
/// environment (independent) or one (joint). Library calls only: infer_posterior,
/// plan_with_mean, plan_risk_averse, evaluate_regret. Throws InputError on a proxy count
/// mismatch or weights outside the proxy space.
SubmissionScore score_submission(const ScoringSetup& setup, const Vector& truth, DesignMode condition,
                                 const std::vector<Vector>& proxies);

/// Regret of one participant × condition as stored by the server.
struct RegretState {
  enum class State { kPending, kRunning, kDone, kFailed };
  State state = State::kPending;
  SubmissionScore score;  ///< when done
  std::string error;      ///< when failed
};
/// "pending", "running", "done", "failed".
const char* regret_state_name(RegretState::State s);

/// One export row: a participant × condition with every measure.
struct ExportRow {
  std::string study;
  std::string participant;    ///< the participant's id (never the link token)
  int participant_index = 0;  ///< 0-based creation order in the study
  std::string stage;          ///< the participant's stage when exported
  ConditionMeasures measures;
  std::optional<json> proxies;               ///< the submitted ird.proxies document, once submitted
  RegretState regret;                        ///< meaningful once submitted
  std::optional<std::array<int, 6>> likert;  ///< Q1..Q6 (1..7) once the questionnaire is done
  std::optional<std::string> comment;        ///< the participant's free-text comment, if any
};

/// CSV (RFC 4180: comma-separated, CRLF line ends, fields with a comma, quote, CR or LF are
/// quoted with quotes doubled; empty field: not available). Columns: docs/studio.md, "Export".
/// `environments` and `features` name the per-environment and per-feature columns.
std::string export_csv(const std::vector<ExportRow>& rows, const std::vector<std::string>& environments,
                       const std::vector<std::string>& features);
/// The same rows as JSON objects (maps nested instead of flattened; null: not available).
json export_row_json(const ExportRow& row);

/// "2024-05-01T12:00:00.123Z" (UTC) of a time in ms since the epoch; "" for a negative time.
std::string iso_time(std::int64_t ms);

}  // namespace ird
