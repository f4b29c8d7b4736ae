// Benchmarks of the closed loop: a 24 h run at 1 s per integration path (no output files).
// Counter "sim_s_per_wall_s": simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "estimators/attitude_filters.hpp"
#include "estimators/gps_attitude.hpp"
#include "estimators/multipath_table.hpp"
#include "models/gps/receiver_model.hpp"
#include "sim/campaign/campaign.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/engine/run_csv.hpp"
#include "sim/io/output_files.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace {

class NullObserver final : public gpsatt::EpochObserver {
 public:
  void on_epoch(const gpsatt::EpochRecord& e) override { benchmark::DoNotOptimize(e.truth); }
};

gpsatt::Scenario paper_scenario(const std::string& method, const std::string& formulation) {
  const std::string text =
      "name: bench\nseed: 1\nduration_s: 86400\nintegrator: {method: " + method +
      ", cvode_formulation: " + formulation + "}\n";
  return gpsatt::load_scenario_text(text, "<bench>").scenario;
}

void run_paper_day(benchmark::State& state, const std::string& method,
                   const std::string& formulation) {
  const gpsatt::Scenario scenario = paper_scenario(method, formulation);
  NullObserver observer;
  for (auto _ : state) {
    const auto result = gpsatt::run_closed_loop(scenario, 0, observer);
    benchmark::DoNotOptimize(result);
    state.counters["steps_per_sample"] =
        static_cast<double>(result.integrator.steps) / static_cast<double>(result.epochs - 1);
    state.counters["rhs_per_sample"] = static_cast<double>(result.integrator.rhs_evaluations) /
                                       static_cast<double>(result.epochs - 1);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      scenario.duration_s() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

const char* const filter_names[] = {"simple_kinematic", "multipath_kinematic", "simple_dynamical",
                                    "multipath_dynamical"};

void BM_Day_Exact(benchmark::State& s) { run_paper_day(s, "exact", "deviation"); }
void BM_Day_ArkodeErkVerner(benchmark::State& s) { run_paper_day(s, "erk", "deviation"); }
void BM_Day_CvodeAdamsDeviation(benchmark::State& s) { run_paper_day(s, "adams", "deviation"); }
void BM_Day_CvodeAdamsRestart(benchmark::State& s) { run_paper_day(s, "adams", "restart"); }
void BM_Day_CvodeBdfDeviation(benchmark::State& s) { run_paper_day(s, "bdf", "deviation"); }

}  // namespace

// The GPS chain alone, one epoch: the receiver model (constellation, visibility, multipath
// from three reflectors at two antennas, noise) and the receiver software (fixes, LS).
// With the real 31-satellite YUMA almanac shipped with the tests.
// The GPS-chain benchmarks' scenario: LEO, three reflectors (the spacecraft's panel and boom
// and one more plane).
gpsatt::Scenario bench_gps_scenario() {
  const std::string yuma = std::string(GPSATT_TEST_DATA) + "/yuma_2020-01-01.alm";
  if (!std::ifstream(yuma).good()) throw std::runtime_error(yuma + " is missing");
  const std::string text =
      std::string(
          "name: bench\nseed: 1\nduration_s: 10\ngps:\n  start: {date: "
          "\"2020-01-01T00:00:00\"}\n") +
      "  constellation: {source: yuma, file: " + yuma + "}\n" +
      "multipath:\n  - {type: preset, name: leo_spacecraft}\n"
      "  - {type: plane, frame: body, center_m: [-1.5, 0, -0.2], normal: [0, 0, 1], "
      "axis_u: [1, 0, 0], half_u_m: 0.5, half_v_m: 0.5, coefficient: 0.2}\n";
  return gpsatt::load_scenario_text(text, "<bench>").scenario;
}

gpsatt::GpsReceiverModel bench_receiver(const gpsatt::GpsConfig& g) {
  return {g.almanac, g.start_week, g.start_tow_s, g.platform, g.antennas,
          g.mount,   g.multipath,  g.receiver,    {1, 0}};
}

void BM_GpsChainEpoch(benchmark::State& state) {
  const gpsatt::Scenario s = bench_gps_scenario();
  const gpsatt::GpsConfig& g = s.gps;
  gpsatt::GpsReceiverModel receiver = bench_receiver(g);
  gpsatt::GpsAttitudeSolver software(g.software);
  gpsatt::MeasurementRecord record;
  gpsatt::GpsTruth truth;
  double t = 0.0;
  double tracked = 0.0;
  for (auto _ : state) {
    record.t_ns = static_cast<gpsatt::TimeNs>(t * 1e9);
    receiver.measure(t, 0.001 * std::sin(0.01 * t), record.gps, truth);
    benchmark::DoNotOptimize(software.update(record));
    tracked += record.gps.count;
    t += 1.0;
  }
  state.counters["satellites_in_almanac"] = static_cast<double>(g.almanac.satellites.size());
  state.counters["tracked"] = tracked / static_cast<double>(state.iterations());
  state.counters["reflectors"] =
      static_cast<double>(g.multipath.planes.size() + g.multipath.points.size());
}

// Recorded GPS epochs at 1 Hz for the software-alone benchmarks: the GPS epoch's chain, the
// attitude swinging by 1 mrad.
std::vector<gpsatt::MeasurementRecord> bench_records(const gpsatt::GpsConfig& g, std::size_t n) {
  gpsatt::GpsReceiverModel receiver = bench_receiver(g);
  std::vector<gpsatt::MeasurementRecord> records(n);
  gpsatt::GpsTruth truth;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const double t = static_cast<double>(k);
    records[k].t_ns = static_cast<gpsatt::TimeNs>(t * 1e9);
    receiver.measure(t, 0.001 * std::sin(0.01 * t), records[k].gps, truth);
  }
  return records;
}

// The receiver software alone on recorded GPS epochs (the LEO chain of BM_GpsChainEpoch, 2000
// epochs generated beforehand), without a look-up table (0), with one (a 1 deg table filled
// with a smooth field) in one pass (1), and iterated where the bound allows (2): what the
// lookup and the extra LS solutions cost per epoch.
void BM_LutSoftwareEpoch(benchmark::State& state) {
  const gpsatt::Scenario s = bench_gps_scenario();
  const gpsatt::GpsConfig& g = s.gps;
  const std::vector<gpsatt::MeasurementRecord> records = bench_records(g, 2000);
  gpsatt::GpsAttitudeConfig config = g.software;
  const int mode = static_cast<int>(state.range(0));
  if (mode > 0) {
    auto table = std::make_shared<gpsatt::MultipathTable>(1.0);
    constexpr double deg = 3.14159265358979323846 / 180.0;
    for (int j = 0; j < table->elevation_cells(); ++j)
      for (int i = 0; i < table->azimuth_cells(); ++i)
        table->set(i, j, 0.03 * std::sin(3.0 * (i + 0.5) * deg) * std::cos(2.0 * (j - 89.5) * deg),
                   100);
    config.lut.table = table;
    config.lut.iterate = mode == 2;
  }
  gpsatt::GpsAttitudeSolver software(config);
  std::size_t k = 0;
  double passes = 0.0;
  for (auto _ : state) {
    const auto& sol = software.update(records[k]);
    benchmark::DoNotOptimize(sol.theta_rad);
    passes += sol.lut_iterations;
    if (++k == records.size()) k = 0;
  }
  state.counters["passes"] = passes / static_cast<double>(state.iterations());
  state.SetLabel(mode == 0 ? "no table" : mode == 1 ? "table, one pass" : "table, iterated");
}

// The software's SNR settings by the benchmarks' argument: none (0), the regions with the joint
// (1) or the per-satellite regression (2), the reflector model at snr_leo.yaml's settings (3),
// the same with a search for one more reflector at every fit (4: search_margin −1).
gpsatt::GpsAttitudeConfig snr_config(const gpsatt::GpsConfig& g, std::int64_t mode) {
  gpsatt::GpsAttitudeConfig config = g.software;
  config.snr.enabled = mode >= 1;
  if (mode == 2) config.snr.regression = gpsatt::SnrRegression::per_satellite;
  if (mode >= 3) {
    config.snr.method = gpsatt::SnrMethod::reflector_model;
    config.snr.reflector.decimation_s = 5.0;
    config.snr.reflector.window_s = 7200.0;
    config.snr.reflector.refit_interval_s = 3600.0;
    config.snr.reflector.gate_time_constant_s = 300.0;
    if (mode == 4) config.snr.reflector.search_margin = -1.0;
  }
  return config;
}

// The receiver software without the SNR compensation (0), with it (automatic: differentiator,
// regressions, region, one more LS solution) and the joint regression (1, the default) or the
// per-satellite one (2), or with the reflector model (3, snr_leo.yaml's settings: its fits at
// 900, 1800 and 3600 s inside the 6000 epochs, their cost spread over them), on 6000 recorded
// epochs of the same chain, the software made anew (outside the timing) each time the records start
// again.
void BM_SnrSoftwareEpoch(benchmark::State& state) {
  const gpsatt::Scenario s = bench_gps_scenario();
  const gpsatt::GpsConfig& g = s.gps;
  const std::vector<gpsatt::MeasurementRecord> records = bench_records(g, 6000);
  const gpsatt::GpsAttitudeConfig config = snr_config(g, state.range(0));
  auto software = std::make_unique<gpsatt::GpsAttitudeSolver>(config);
  std::size_t k = 0;
  double corrected = 0.0;
  for (auto _ : state) {
    const auto& sol = software->update(records[k]);
    benchmark::DoNotOptimize(sol.theta_rad);
    corrected += sol.snr_corrected;
    if (++k == records.size()) {
      state.PauseTiming();
      software = std::make_unique<gpsatt::GpsAttitudeSolver>(config);
      k = 0;
      state.ResumeTiming();
    }
  }
  state.counters["corrected"] = corrected / static_cast<double>(state.iterations());
  state.SetLabel(!config.snr.enabled   ? "none"
                 : state.range(0) == 1 ? "SNR compensation, joint regression"
                 : state.range(0) == 2 ? "SNR compensation, per-satellite regression"
                                       : "SNR compensation, reflector model");
}

// The reflector model's reports as they come: full fits (not checks) and the fits that searched.
struct FitCount {
  int reports = 0, full = 0, searched = 0;
  void see(const gpsatt::GpsAttitudeSolution& sol) {
    if (sol.snr_fits == reports) return;
    reports = sol.snr_fits;
    full += sol.snr_fit.confirmed ? 0 : 1;
    searched += sol.snr_fit.searched ? 1 : 0;
  }
};

// The same software over a whole day of recorded epochs (86,400 at 1 Hz, generated
// beforehand), from its start each iteration: the mean epoch over 24 h, where the first 100 min
// above hold the reflector model's first fits on a growing window and none of its checks.
void BM_SnrSoftwareDay(benchmark::State& state) {
  const gpsatt::Scenario s = bench_gps_scenario();
  const gpsatt::GpsConfig& g = s.gps;
  const std::vector<gpsatt::MeasurementRecord> records = bench_records(g, 86400);
  const gpsatt::GpsAttitudeConfig config = snr_config(g, state.range(0));
  double corrected = 0.0;
  FitCount count;
  for (auto _ : state) {
    gpsatt::GpsAttitudeSolver software(config);
    count = FitCount{};
    for (const gpsatt::MeasurementRecord& r : records) {
      const auto& sol = software.update(r);
      benchmark::DoNotOptimize(sol.theta_rad);
      corrected += sol.snr_corrected;
      count.see(sol);
    }
  }
  const auto epochs = static_cast<double>(records.size()) * static_cast<double>(state.iterations());
  state.counters["corrected"] = corrected / epochs;
  state.counters["full_fits"] = count.full;
  state.counters["searches"] = count.searched;
  // Seconds per epoch.
  state.counters["epoch"] =
      benchmark::Counter(epochs, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(state.range(0) == 0   ? "none"
                 : state.range(0) == 3 ? "SNR compensation, reflector model"
                                       : "reflector model, a search at every fit");
}

// The same software between the reflector model's full fits: made and run over the first 4 h
// outside the timing (its fits on a growing window at 900 … 7200 s, a check at 10800 s), then
// timed over the next 10 h, which hold its checks (every hour, each the model against the
// samples since the last) and no full fit: the epoch's own cost, the prediction and the gates.
void BM_SnrSoftwareBetweenFits(benchmark::State& state) {
  const gpsatt::Scenario s = bench_gps_scenario();
  const gpsatt::GpsConfig& g = s.gps;
  constexpr std::size_t warm = 14400, timed = 36000;
  const std::vector<gpsatt::MeasurementRecord> records = bench_records(g, warm + timed);
  const gpsatt::GpsAttitudeConfig config = snr_config(g, state.range(0));
  double corrected = 0.0;
  FitCount count;
  for (auto _ : state) {
    state.PauseTiming();
    auto software = std::make_unique<gpsatt::GpsAttitudeSolver>(config);
    count = FitCount{};
    for (std::size_t k = 0; k < warm; ++k) count.see(software->update(records[k]));
    count.full = count.searched = 0;
    const int warm_reports = count.reports;
    state.ResumeTiming();
    for (std::size_t k = warm; k < records.size(); ++k) {
      const auto& sol = software->update(records[k]);
      benchmark::DoNotOptimize(sol.theta_rad);
      corrected += sol.snr_corrected;
      count.see(sol);
    }
    state.PauseTiming();
    count.reports -= warm_reports;
    software.reset();
    state.ResumeTiming();
  }
  const auto epochs = static_cast<double>(timed) * static_cast<double>(state.iterations());
  state.counters["corrected"] = corrected / epochs;
  // In the timed part: the reports (checks, and full fits: none expected).
  state.counters["reports"] = count.reports;
  state.counters["full_fits"] = count.full;
  state.counters["epoch"] =
      benchmark::Counter(epochs, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(state.range(0) == 0 ? "none" : "SNR compensation, reflector model");
}

// The LEO closed loop for 24 h with everything on (no files): leo_closed_loop.yaml (two
// filters) and leo_filters.yaml (four).
void run_leo_day(benchmark::State& state, const std::string& method,
                 const std::string& file = "leo_closed_loop.yaml") {
  const gpsatt::Scenario scenario =
      gpsatt::load_scenario_file(std::string(GPSATT_SOURCE_DIR) + "/scenarios/" + file,
                                 {"integrator.method=" + method})
          .scenario;
  NullObserver observer;
  for (auto _ : state) benchmark::DoNotOptimize(gpsatt::run_closed_loop(scenario, 0, observer));
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      scenario.duration_s() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_LeoDay_ArkodeErk(benchmark::State& s) { run_leo_day(s, "erk"); }
void BM_LeoDay_CvodeAdams(benchmark::State& s) { run_leo_day(s, "adams"); }
void BM_LeoFiltersDay_ArkodeErk(benchmark::State& s) { run_leo_day(s, "erk", "leo_filters.yaml"); }
void BM_LeoFiltersDay_CvodeAdams(benchmark::State& s) {
  run_leo_day(s, "adams", "leo_filters.yaml");
}

// The run's CSV files, formatted and written: the epochs of an hour of leo_filters.yaml (GPS
// chain, four filters) recorded once, then written each iteration to timeseries.csv
// (range(0) = 0) or observations.csv (1) in a temporary folder, closed and flushed. Counter
// bytes_per_second: the file's bytes over the wall time.
void BM_CsvWrite(benchmark::State& state) {
  const bool observations = state.range(0) == 1;
  const gpsatt::Scenario scenario =
      gpsatt::load_scenario_file(std::string(GPSATT_SOURCE_DIR) + "/scenarios/leo_filters.yaml",
                                 {"duration_s=3600", "integrator.method=erk"})
          .scenario;
  class Recorder final : public gpsatt::EpochObserver {
   public:
    void on_epoch(const gpsatt::EpochRecord& e) override { epochs.push_back(e); }
    std::vector<gpsatt::EpochRecord> epochs;
  } recorder;
  gpsatt::run_closed_loop(scenario, 0, recorder);
  const auto folder = std::filesystem::temp_directory_path() / "gpsatt-bench-csv";
  std::filesystem::create_directories(folder);
  const std::string name = observations ? "observations.csv" : "timeseries.csv";
  double bytes = 0.0;
  for (auto _ : state) {
    std::optional<gpsatt::OutputFile> timeseries_file, observations_file;
    (observations ? observations_file : timeseries_file).emplace(folder, name);
    gpsatt::RunCsvWriter writer(scenario, timeseries_file, observations_file);
    for (const auto& e : recorder.epochs) writer.on_epoch(e);
    writer.finish();
    (observations ? observations_file : timeseries_file)->commit();
    bytes += static_cast<double>(std::filesystem::file_size(folder / name));
  }
  std::filesystem::remove_all(folder);
  state.counters["bytes_per_second"] = benchmark::Counter(bytes, benchmark::Counter::kIsRate);
  state.SetLabel(name + ", 3600 epochs");
}

// One epoch of each attitude filter (predict + update), and of the four together.
void BM_FilterEpoch(benchmark::State& state) {
  std::vector<gpsatt::AttitudeFilter> filters;
  const int which = static_cast<int>(state.range(0));  // 0..3 one type, 4: all four
  for (int t = 0; t < 4; ++t) {
    if (which != 4 && which != t) continue;
    gpsatt::AttitudeFilterConfig c;
    c.type = static_cast<gpsatt::FilterType>(t);
    filters.emplace_back(c, 1.0);
  }
  double y = 0.0;
  for (auto _ : state) {
    y += 1e-6;
    for (auto& f : filters) benchmark::DoNotOptimize(f.step(true, y, 0.001));
  }
  state.SetLabel(which == 4 ? "all four" : filter_names[which]);
}

// A campaign: 16 runs per iteration on range(0) threads of the paper's kinematic scenario (24 h
// at 1 s, the statistical raw attitude) with the fast integrator (exact, range(1) = 0) or the
// default CVODE Adams (1), or of leo_filters.yaml (2: the physical GPS chain and four filters,
// 24 h, its default CVODE Adams). Counter "runs_per_s"; wall time (UseRealTime). The parallel
// efficiency is runs_per_s on 2 threads over twice that on 1, from one invocation.
void BM_Campaign(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int kind = static_cast<int>(state.range(1));
  const auto folder = std::filesystem::temp_directory_path() / "gpsatt-bench-campaign";
  constexpr int kRuns = 16;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(folder);
    gpsatt::CampaignOptions o;
    o.scenario_path =
        std::string(GPSATT_SOURCE_DIR) +
        (kind == 2 ? "/scenarios/leo_filters.yaml" : "/scenarios/paper_kinematic.yaml");
    if (kind < 2)
      o.overrides = {std::string("integrator.method=") + (kind == 0 ? "exact" : "adams")};
    o.runs = kRuns;
    o.threads = threads;
    o.out = folder;
    o.quiet = true;
    state.ResumeTiming();
    benchmark::DoNotOptimize(gpsatt::run_campaign(o));
  }
  std::filesystem::remove_all(folder);
  state.counters["runs_per_s"] = benchmark::Counter(kRuns * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(threads) + (threads == 1 ? " thread, " : " threads, ") +
                 (kind == 0   ? "exact"
                  : kind == 1 ? "CVODE Adams"
                              : "leo_filters, CVODE Adams"));
}

BENCHMARK(BM_Campaign)
    ->ArgsProduct({{1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);
BENCHMARK(BM_Day_Exact)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Day_ArkodeErkVerner)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Day_CvodeAdamsDeviation)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_Day_CvodeAdamsRestart)->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_Day_CvodeBdfDeviation)->Unit(benchmark::kMillisecond)->MinTime(3.0);

BENCHMARK(BM_CsvWrite)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FilterEpoch)->DenseRange(0, 4)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_GpsChainEpoch)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_LutSoftwareEpoch)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_SnrSoftwareEpoch)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_SnrSoftwareDay)->Arg(0)->DenseRange(3, 4)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SnrSoftwareBetweenFits)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_LeoDay_ArkodeErk)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_LeoDay_CvodeAdams)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_LeoFiltersDay_ArkodeErk)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_LeoFiltersDay_CvodeAdams)->Unit(benchmark::kMillisecond)->MinTime(3.0);

BENCHMARK_MAIN();
