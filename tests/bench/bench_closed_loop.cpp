// Benchmarks of the closed loop: a 24 h run at 1 s per integration path (no output files).
// Counter "sim_s_per_wall_s": simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include "sim/closed_loop.hpp"
#include "sim/scenario_loader.hpp"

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
      scenario.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Day_Exact(benchmark::State& s) { run_paper_day(s, "exact", "deviation"); }
void BM_Day_ArkodeErkVerner(benchmark::State& s) { run_paper_day(s, "erk", "deviation"); }
void BM_Day_CvodeAdamsDeviation(benchmark::State& s) { run_paper_day(s, "adams", "deviation"); }
void BM_Day_CvodeAdamsRestart(benchmark::State& s) { run_paper_day(s, "adams", "restart"); }
void BM_Day_CvodeBdfDeviation(benchmark::State& s) { run_paper_day(s, "bdf", "deviation"); }

}  // namespace

BENCHMARK(BM_Day_Exact)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Day_ArkodeErkVerner)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Day_CvodeAdamsDeviation)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_Day_CvodeAdamsRestart)->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_Day_CvodeBdfDeviation)->Unit(benchmark::kMillisecond)->MinTime(3.0);

BENCHMARK_MAIN();
