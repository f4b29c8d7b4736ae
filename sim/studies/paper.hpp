// gpsatt paper: one command reproduces the paper's tables and figures, ours beside theirs.
//
// It runs the project's scenarios, each into a folder of its own under `out`:
//   ground/         ground_facility.yaml: the differential-phase error (Fig. 2)
//   leo/            leo_filters.yaml: the LS attitude in orbit, the identified generator and
//                   the GPS chain's filters (Figs. 10, 11, 12)
//   lut/            gpsatt lut study of lut_ground.yaml: the table, its grid study and budget
//                   (Fig. 7)
//   kinematic_run/  paper_kinematic.yaml, one run (Fig. 15)
//   kinematic/, dynamical/
//                   paper_kinematic.yaml and paper_dynamical.yaml as campaigns of `runs` runs
//   snr_single/, snr_facility/
//                   snr_single_reflector.yaml, snr_facility.yaml (Fig. 17)
//   inertia/        gpsatt sweep of inertia_mismatch.yaml, `runs` runs a point
// then prints the tables laid out like the paper's (the paper's figure, ours, the difference,
// and where they differ, why) and writes out/report.md (the tables with every figure) and
// out/paper.json (the same entries, for scripts and the tests).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace gpsatt {

struct PaperOptions {
  std::filesystem::path out = "results/paper";
  std::filesystem::path scenarios;  // the folder of the project's scenarios
  std::int64_t runs = 20;           // per campaign and per sweep point
  int threads = 0;                  // 0: one per core
  double duration_s = 0.0;          // > 0: every run this long (and a 1-day table survey)
  std::string seed;                 // non-empty: every scenario's seed (as --set seed=N)
  bool quiet = false;               // no progress lines on stderr
};

// Runs the studies and returns the tables printed. Throws InputError for bad options or an
// output folder that holds something else than an earlier reproduction (which is replaced).
std::string reproduce_paper(const PaperOptions& options);

}  // namespace gpsatt
