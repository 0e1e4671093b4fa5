// The paper's studies with simulated designers (`ird study`): the main study and the three
// sensitivity studies (number of environments, features per environment, feasible-set size ×
// intersection size). Each cell is a training set × designer model; within it every simulated
// designer does both conditions (within subjects), its actions are logged as the studio logs a
// participant and its submissions are scored as the studio scores them (study_measures.hpp).
// Finished cells are written to disk at once, so a killed run resumes where it stopped.
// Design and files: docs/studies.md, docs/formats.md ("ird.study").
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ird/inference/likelihood.hpp"
#include "ird/inference/metropolis.hpp"
#include "ird/inference/prior.hpp"
#include "ird/io/world_file.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/studies/designer.hpp"
#include "ird/studies/slider_designer.hpp"
#include "ird/studies/study_measures.hpp"
#include "ird/studies/training_set.hpp"

namespace ird {

/// Which of the paper's studies.
enum class StudyKind { kMain, kEnvironments, kFeatures, kFactorial };
/// "main", "environments", "features", "factorial".
const char* study_kind_name(StudyKind k);

/// How a simulated designer works: tuning sliders, or one Boltzmann draw from a pool.
enum class DesignerModel { kSlider, kBoltzmann };
/// "slider" or "boltzmann".
const char* designer_model_name(DesignerModel m);

struct StudyConfig {
  StudyKind kind = StudyKind::kMain;
  std::string training_path;  ///< the main training set (its file, for the record)
  World training;             ///< the main training set; its domain draws the test environments
  Vector truth;               ///< θ*, inside the proxy space
  int designers = 30;         ///< simulated participants per cell (the paper's main study: 30)
  std::vector<DesignerModel> models{DesignerModel::kSlider, DesignerModel::kBoltzmann};
  std::vector<JointNormaliser> joint_normalisers{JointNormaliser::kProduct};
  StudyOrder order = StudyOrder::kIndependentFirst;
  double beta = 20.0;         ///< the observation model's β (scoring)
  int proxies = 10000;        ///< M per environment for Ẑ
  int test_count = 100;       ///< test environments (one set for every cell)
  Prior prior;                ///< default: uniform on the proxy space
  SamplerOptions sampler;
  RiskAverseOptions risk;
  SliderDesignerOptions slider;
  DesignerOptions boltzmann;  ///< β, joint β and candidates of the Boltzmann designer
  TrainingSetOptions generator;  ///< bounds of generated training sets (count set per cell)
  std::vector<int> environments{3, 5, 7, 9};          ///< kind environments
  std::vector<int> features_per_environment{2, 3, 4, 5};  ///< kind features
  int factorial_samples = 40;  ///< kind factorial: training sets sampled before the split
  std::uint64_t seed = 1;     ///< master seed; every stream is derived from it by name
};

/// Reads an `ird.study` file: the main training set (relative to the file's folder) and the
/// rest checked against its domain. Throws InputError naming the file and field on an unknown
/// kind, a setting out of range, or a cell the domain cannot have (more features per
/// environment than it has, more environments than distinct feature sets allow).
StudyConfig read_study_config(const std::string& path);
/// The config as an `ird.study` document (training given by `training`).
json study_config_json(const StudyConfig& c, const std::string& training);

/// One cell: its factors, training set and what happened.
struct StudyCell {
  std::string id;             ///< "main-slider", "environments-7-boltzmann", ...
  DesignerModel model = DesignerModel::kSlider;
  json factors = json::object();  ///< the study's factor columns → level
  json training_summary = json::object();  ///< environments, feasible sizes, intersection
  bool resumed = false;       ///< read back from a finished cell on disk
  double seconds = 0;         ///< wall time of the cell (0 when resumed)
};

struct StudySummary {
  std::vector<StudyCell> cells;
  std::vector<std::string> csv_files;  ///< one per designer model × joint normaliser
  std::string report_file;
  double wall_seconds = 0;
};

/// Runs the study into `out_dir` (created): cells/<id>.csv and .json per finished cell, then
/// study-<model>-<normaliser>.csv, study.json and report.md. Same seed → same files for any
/// thread count. Throws InputError naming the cell when its training set cannot be found;
/// cells finished before stay on disk and are reused by the next run. The study's own files
/// (the CSVs, study.json, report.md) are checked before any work and written together at the
/// end (OutputFiles): a run that fails leaves those of an earlier run as they were. `inputs`:
/// (flag, path) of the files the caller read (the study file), which no output may replace.
StudySummary run_study(const StudyConfig& config, const std::string& out_dir, const Execution& execution = {},
                       std::vector<std::pair<std::string, std::string>> inputs = {});

}  // namespace ird
