#include "sim/run.hpp"

#include <chrono>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>

#include "sim/closed_loop.hpp"
#include "sim/output_files.hpp"
#include "sim/statistics.hpp"

namespace gpsatt {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;

// Streams timeseries.csv and accumulates the statistics of summary.json.
class RunRecorder final : public EpochObserver {
 public:
  RunRecorder(const Scenario& scenario, std::optional<OutputFile>& timeseries)
      : timeseries_(timeseries),
        every_(scenario.output.timeseries_every),
        skip_until_ns_(static_cast<TimeNs>(scenario.metrics_skip_initial_s * 1e9)) {
    if (timeseries_) {
      timeseries_->write(
          "t_s,truth_theta_deg,truth_omega_dps,reference_theta_deg,feedback_theta_deg,"
          "feedback_omega_dps,control_torque_nm,disturbance_torque_nm\n");
    }
  }

  void on_epoch(const EpochRecord& e) override {
    if (timeseries_ && epoch_index_ % every_ == 0) write_row(e);
    ++epoch_index_;
    if (e.t_ns < skip_until_ns_) return;
    feedback_error_deg.add((e.feedback.theta_rad - e.truth.theta_rad) * kToDeg);
    pointing_error_deg.add((e.truth.theta_rad - e.reference.theta_rad) * kToDeg);
    truth_theta_deg.add(e.truth.theta_rad * kToDeg);
    truth_omega_dps.add(e.truth.omega_rad_s * kToDeg);
    control_torque_nm.add(e.control_torque_nm);
  }

  RunningStatistics feedback_error_deg;
  RunningStatistics pointing_error_deg;
  RunningStatistics truth_theta_deg;
  RunningStatistics truth_omega_dps;
  RunningStatistics control_torque_nm;

 private:
  void write_row(const EpochRecord& e) {
    line_.clear();
    const double values[] = {to_seconds(e.t_ns),
                             e.truth.theta_rad * kToDeg,
                             e.truth.omega_rad_s * kToDeg,
                             e.reference.theta_rad * kToDeg,
                             e.feedback.theta_rad * kToDeg,
                             e.feedback.omega_rad_s * kToDeg,
                             e.control_torque_nm,
                             e.disturbance_torque_nm};
    for (const double v : values) {
      if (!line_.empty()) line_ += ',';
      line_ += format_double(v);
    }
    line_ += '\n';
    timeseries_->write(line_);
  }

  std::optional<OutputFile>& timeseries_;
  std::int64_t every_;
  TimeNs skip_until_ns_;
  std::int64_t epoch_index_ = 0;
  std::string line_;
};

const char* method_name(IntegratorConfig::Method m) {
  switch (m) {
    case IntegratorConfig::Method::adams:
      return "adams";
    case IntegratorConfig::Method::bdf:
      return "bdf";
    case IntegratorConfig::Method::erk:
      return "erk";
    case IntegratorConfig::Method::exact:
      return "exact";
  }
  return "?";
}

}  // namespace

std::filesystem::path default_output_folder(const Scenario& scenario) {
  return std::filesystem::path("results") / scenario.name;
}

namespace {
// Removes the output folder on a failed run if this run created it and it is still empty.
class FolderGuard {
 public:
  explicit FolderGuard(std::filesystem::path folder)
      : folder_(std::move(folder)), existed_(std::filesystem::exists(folder_)) {}
  ~FolderGuard() {
    if (committed_ || existed_) return;
    std::error_code ignored;
    if (std::filesystem::is_empty(folder_, ignored)) std::filesystem::remove(folder_, ignored);
  }
  void commit() { committed_ = true; }

 private:
  std::filesystem::path folder_;
  bool existed_;
  bool committed_ = false;
};
}  // namespace

RunReport run_scenario(const LoadedScenario& loaded, const std::filesystem::path& folder) {
  const Scenario& s = loaded.scenario;
  FolderGuard guard(folder);
  prepare_output_folder(folder);

  std::optional<OutputFile> timeseries;
  if (s.output.timeseries) timeseries.emplace(folder, "timeseries.csv");
  RunRecorder recorder(s, timeseries);

  const auto start = std::chrono::steady_clock::now();
  const LoopResult loop = run_closed_loop(s, 0, recorder);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::ordered_json summary;
  summary["schema"] = kSummarySchema;
  summary["gpsatt_version"] = GPSATT_VERSION;
  summary["scenario"] = s.name;
  summary["seed"] = s.seed;
  summary["run_index"] = 0;
  summary["duration_s"] = s.duration_s;
  summary["sample_time_s"] = s.sample_time_s;
  summary["epochs"] = loop.epochs;
  summary["metrics_skip_initial_s"] = s.metrics_skip_initial_s;
  summary["integrator"] = {{"method", method_name(s.integrator.method)},
                           {"steps", loop.integrator.steps},
                           {"rhs_evaluations", loop.integrator.rhs_evaluations}};
  summary["metrics"]["feedback"] = recorder.feedback_error_deg.to_json("deg");
  summary["truth"]["pointing_error"] = recorder.pointing_error_deg.to_json("deg");
  summary["truth"]["theta"] = recorder.truth_theta_deg.to_json("deg");
  summary["truth"]["omega"] = recorder.truth_omega_dps.to_json("dps");
  summary["truth"]["control_torque"] = recorder.control_torque_nm.to_json("nm");

  // Only now, the run complete, do the files take their names.
  if (timeseries) timeseries->commit();
  write_file_atomically(folder, "summary.json", summary.dump(2) + "\n");
  write_file_atomically(folder, "scenario.yaml", resolved_scenario_text(loaded.resolved));
  guard.commit();
  std::vector<std::string> files = {"scenario.yaml", "summary.json"};
  if (s.output.timeseries) files.emplace_back("timeseries.csv");
  return {folder, summary, wall_s, files};
}

std::string format_run_table(const RunReport& report) {
  const auto& j = report.summary;
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "gpsatt %s: scenario '%s', seed %llu, %g s at %g s, %s\n",
                GPSATT_VERSION, j["scenario"].get<std::string>().c_str(),
                static_cast<unsigned long long>(j["seed"].get<std::uint64_t>()),
                j["duration_s"].get<double>(), j["sample_time_s"].get<double>(),
                j["integrator"]["method"].get<std::string>().c_str());
  out << line;
  std::snprintf(line, sizeof line, "  %-22s %12s %12s %12s %12s  %s\n", "quantity", "sigma", "rms",
                "mean", "max_abs", "unit");
  out << line;
  const auto row = [&](const char* label, const nlohmann::ordered_json& m, const char* unit) {
    const std::string u(unit);
    std::snprintf(line, sizeof line, "  %-22s %12.6g %12.6g %12.6g %12.6g  %s\n", label,
                  m["sigma_" + u].get<double>(), m["rms_" + u].get<double>(),
                  m["mean_" + u].get<double>(), m["max_abs_" + u].get<double>(), unit);
    out << line;
  };
  row("feedback error", j["metrics"]["feedback"], "deg");
  row("pointing error (truth)", j["truth"]["pointing_error"], "deg");
  row("rate (truth)", j["truth"]["omega"], "dps");
  row("control torque", j["truth"]["control_torque"], "nm");
  const double simulated = j["duration_s"].get<double>();
  std::snprintf(line, sizeof line, "wall time %.3f s (%.3g simulated s per wall s)\n",
                report.wall_time_s, report.wall_time_s > 0 ? simulated / report.wall_time_s : 0.0);
  out << line;
  out << "wrote " << report.folder.string() << "/:";
  for (const auto& file : report.files) out << ' ' << file;
  out << '\n';
  return out.str();
}

}  // namespace gpsatt
