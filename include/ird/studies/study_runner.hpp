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

#include "ird/core/parallel.hpp"
#include "ird/core/ranks.hpp"
#include "ird/studies/study_config.hpp"

namespace ird {

/// One cell: its factors, training set and what happened.
struct StudyCell {
  std::string id;  ///< "main-slider", "environments-7-boltzmann", ...
  DesignerModel model = DesignerModel::kSlider;
  json factors = json::object();           ///< the study's factor columns → level
  json training_summary = json::object();  ///< environments, feasible sizes, intersection
  bool resumed = false;                    ///< read back from a finished cell on disk
  double seconds = 0;                      ///< wall time of the cell (0 when resumed)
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
/// `ranks`: under MPI, the cells are split across the ranks (cell j, variant-major, on rank j
/// mod size); every rank writes its finished cells into out_dir/cells, which all of them must
/// see, and rank 0 alone writes the study's files and returns every cell (the others return
/// their own). The files are the same for any number of ranks.
StudySummary run_study(const StudyConfig& config, const std::string& out_dir, const Execution& execution = {},
                       std::vector<std::pair<std::string, std::string>> inputs = {},
                       const Ranks& ranks = single_process());

}  // namespace ird
