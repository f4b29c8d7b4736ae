// gpsatt lut: the look-up-table technique end to end.
//   build  runs the scenario's survey (lut.survey_days at the fixed, known attitude, one run),
//          or reads recorded ones (--from RUN_DIR: their observations.csv), low-passes each pass's
//          residual against the known attitude with the zero-phase FIR, and writes one table per
//          cell size (lut_<c>deg.csv) with build.json;
//   apply  runs one day of the scenario (lut.apply_day: its start moved on by whole days, its
//          seed seed + day − 1, so the noise is independent of the survey's) with a table in
//          the receiver software; summary.json carries metrics.phase and metrics.phase_lut;
//   study  both: the tables for every cell size, then the apply day without a table, with
//          each table at the known attitude, and with the 1-cell table at the estimate (one
//          pass, and iterated); writes summary.json (metrics.phase, metrics.phase_lut, the
//          grid study, the error budget, per satellite) and study.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gpsatt {

struct LutCommandOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;  // --set and --seed, as for `gpsatt run`
  std::vector<double> cells_deg;       // empty: the scenario's lut.cell_deg
  std::filesystem::path out_dir;       // empty: results/<name>-lut-<command>
  // build: recorded survey runs (folders with observations.csv) instead of simulating one.
  std::vector<std::filesystem::path> from_runs;
  // > 0: the apply day's first seconds only, not the whole day (gpsatt paper --duration-s).
  double apply_duration_s = 0.0;
};

// Each returns the text printed. Throw InputError for bad input.
std::string lut_build(const LutCommandOptions& options);
std::string lut_apply(const LutCommandOptions& options, const std::string& table_path,
                      int day /* 0: the scenario's lut.apply_day */);
std::string lut_study(const LutCommandOptions& options);

}  // namespace gpsatt
