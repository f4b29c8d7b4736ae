#include "sim/engine/run_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gpsatt {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;
// The field that ends a row (its address, not its text, tells it).
constexpr char kEndOfRow[] = "\n";
// A chunk's fields (16 bytes each: 256 kB, about 650 rows of timeseries.csv) and the chunks
// queued at most, ahead of the writing thread.
constexpr std::size_t kChunkFields = 16384;
constexpr std::size_t kQueuedChunks = 8;

}  // namespace

RunCsvWriter::RunCsvWriter(const Scenario& scenario, std::optional<OutputFile>& timeseries,
                           std::optional<OutputFile>& observations)
    : timeseries_(timeseries),
      observations_(observations),
      every_(scenario.output.timeseries_every),
      gps_(scenario.gps.enabled),
      lut_(scenario.gps.enabled && scenario.gps.software.lut.table != nullptr),
      snr_(scenario.gps.enabled && scenario.gps.software.snr.enabled),
      reflector_(snr_ && scenario.gps.software.snr.method == SnrMethod::reflector_model),
      directions_(lut_ || (scenario.gps.enabled && scenario.gps.software.attitude_known)),
      statistical_raw_(scenario.raw_attitude.source == RawAttitudeConfig::Source::statistical) {
  if (timeseries_) timeseries_->write(timeseries_header(scenario));
  if (observations_) observations_->write(observations_header(scenario));
  if (!timeseries_ && !observations_) return;
  timeseries_chunk_.file = timeseries_ ? &*timeseries_ : nullptr;
  observations_chunk_.file = observations_ ? &*observations_ : nullptr;
  timeseries_chunk_.fields.reserve(kChunkFields + 256);
  observations_chunk_.fields.reserve(kChunkFields + 256);
  thread_ = std::thread([this] { run_writer(); });
}

RunCsvWriter::~RunCsvWriter() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void RunCsvWriter::finish() {
  if (!thread_.joinable()) return;
  for (Chunk* c : {&timeseries_chunk_, &observations_chunk_})
    if (!c->fields.empty()) hand_over(*c);
  {
    const std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
  if (failure_) std::rethrow_exception(failure_);
}

void RunCsvWriter::end_row() {
  current_->push_back({0.0, kEndOfRow});
  Chunk& chunk = current_ == &timeseries_chunk_.fields ? timeseries_chunk_ : observations_chunk_;
  if (chunk.fields.size() >= kChunkFields) hand_over(chunk);
}

void RunCsvWriter::hand_over(Chunk& chunk) {
  if (!thread_.joinable()) throw std::logic_error("RunCsvWriter: a row after finish()");
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kQueuedChunks || failure_; });
  if (failure_) {
    chunk.fields.clear();  // the run is to fail at finish(); nothing more is written
    return;
  }
  queue_.push_back({std::move(chunk.fields), chunk.file});
  if (spare_.empty()) {
    chunk.fields = {};
    chunk.fields.reserve(kChunkFields + 256);
  } else {
    chunk.fields = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  changed_.notify_all();
}

void RunCsvWriter::run_writer() {
  try {
    std::string text;
    text.reserve(32 * kChunkFields);
    for (;;) {
      Chunk c;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return !queue_.empty() || closing_ || stopping_; });
        if (stopping_ || queue_.empty()) return;  // stopped, or closing with all written
        c = std::move(queue_.front());
        queue_.pop_front();
      }
      changed_.notify_all();
      format(c.fields, text);
      c.file->write(text);
      c.fields.clear();
      const std::lock_guard lock(mutex_);
      spare_.push_back(std::move(c.fields));
    }
  } catch (...) {
    {
      const std::lock_guard lock(mutex_);
      failure_ = std::current_exception();
    }
    changed_.notify_all();
  }
}

// Numbers in the shortest text that reads back as the same double (std::to_chars, as
// format_double), straight into the text: no string per value, no locale. A comma before every
// field but a row's first.
void RunCsvWriter::format(const std::vector<Field>& fields, std::string& text) {
  text.clear();
  char buffer[32];
  for (const Field& f : fields) {
    if (f.text == kEndOfRow) {
      text += '\n';
      continue;
    }
    if (!text.empty() && text.back() != '\n') text += ',';
    if (f.text == nullptr) {
      text.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, f.number).ptr);
    } else {
      text += f.text;
    }
  }
}

std::string RunCsvWriter::timeseries_header(const Scenario& scenario) {
  const bool gps = scenario.gps.enabled;
  std::string h =
      "t_s,truth_theta_deg,truth_omega_dps,reference_theta_deg,feedback_theta_deg,"
      "feedback_omega_dps,control_torque_nm,disturbance_torque_nm";
  if (gps) {
    h += ",truth_antenna_theta_deg,raw_theta_deg,raw_valid,raw_status,adop,gps_tracked,"
         "gps_used,line_bias_mm";
    if (scenario.gps.software.lut.table != nullptr)
      h += ",lut_bound,lut_eigenvalue,lut_passes,lut_iterated,lut_corrected";
    if (scenario.gps.software.snr.enabled) h += ",snr_corrected";
  }
  if (scenario.raw_attitude.source == RawAttitudeConfig::Source::statistical)
    h += ",raw_theta_deg,truth_raw_multipath_deg";
  for (const AttitudeFilterConfig& c : scenario.estimators) {
    h +=
        "," + c.name + "_theta_deg," + c.name + "_innovation_deg," + c.name + "_innovation_std_deg";
  }
  return h + "\n";
}

std::string RunCsvWriter::observations_header(const Scenario& scenario) {
  std::string h =
      "t_s,prn,azimuth_deg,elevation_deg,differential_phase_cycles,cn0_antenna1_dbhz,"
      "cn0_antenna2_dbhz,fixed,software_integer,truth_geometric_cycles,truth_multipath_deg,"
      "truth_noise_deg,truth_integer,truth_phase_error_deg,antenna_azimuth_deg,"
      "antenna_elevation_deg,reference_residual_deg,lut_correction_deg";
  if (scenario.gps.enabled && scenario.gps.software.snr.enabled) {
    h += ",differential_amplitude,amplitude_rate,snr_region,snr_correlation,snr_k,"
         "snr_offset_deg,snr_correction_deg,truth_direct_amplitude,truth_dominant_coefficient,"
         "truth_fringe_rate_rad_s,snr_residual_deg";
    if (scenario.gps.software.snr.method == SnrMethod::reflector_model)
      h += ",snr_deviation_db_1,snr_deviation_db_2,snr_model_db_1,snr_model_db_2,"
           "snr_gate_explained,snr_abstained";
  }
  return h + "\n";
}

CsvSizeEstimate RunCsvWriter::estimate(const Scenario& scenario) {
  const auto columns = [](const std::string& header) {
    return static_cast<double>(std::count(header.begin(), header.end(), ',') + 1);
  };
  const double every = static_cast<double>(scenario.output.timeseries_every);
  const double rows =
      std::ceil(static_cast<double>(scenario.duration_ns / scenario.sample_time_ns + 1) / every);
  CsvSizeEstimate e;
  // Measured: about 16 bytes a field in timeseries.csv, 9 in observations.csv (empty fields
  // where a satellite is not fixed), with 7 to 10 satellites tracked: 10 bytes and 10 taken.
  if (scenario.output.timeseries)
    e.timeseries_bytes = rows * columns(timeseries_header(scenario)) * 16.0;
  if (scenario.gps.enabled && scenario.output.observations)
    e.observations_bytes = rows * 10.0 * columns(observations_header(scenario)) * 10.0;
  return e;
}

void RunCsvWriter::on_epoch(const EpochRecord& e) {
  if (timeseries_ && epoch_index_ % every_ == 0) write_row(e);
  if (observations_ && epoch_index_ % every_ == 0) write_observations(e);
  ++epoch_index_;
}

void RunCsvWriter::write_row(const EpochRecord& e) {
  current_ = &timeseries_chunk_.fields;
  add(to_seconds(e.t_ns));
  if (e.has_truth) {
    add(e.truth.theta_rad * kToDeg);
    add(e.truth.omega_rad_s * kToDeg);
    add(e.reference.theta_rad * kToDeg);
    add(e.feedback.theta_rad * kToDeg);
    add(e.feedback.omega_rad_s * kToDeg);
    add(e.control_torque_nm);
    add(e.disturbance_torque_nm);
  } else {
    // Recorded data: no truth, no loop (its columns empty); truth_antenna_theta_deg below is
    // the heading the estimates are judged against.
    add_text(",,,,,,");
  }
  if (gps_) {
    const GpsAttitudeSolution& sol = e.gps_solution;
    add(e.antenna_theta_rad * kToDeg);
    if (sol.valid)
      add(sol.theta_rad * kToDeg);
    else
      add_text("");
    add_text(sol.valid ? "1" : "0");
    add_text(to_string(sol.status));
    if (sol.valid)
      add(sol.adop);
    else
      add_text("");
    add(e.measurements.gps.count);
    add(sol.satellites_used);
    add(sol.line_bias_cycles * kL1WavelengthM * 1e3);
    if (lut_) {
      // Per epoch: the bound and gᵀk at the uncompensated attitude, the passes made (0: no
      // compensation this epoch), whether it iterated, the satellites corrected.
      add(sol.lut_bound);
      add(sol.lut_eigenvalue);
      add(static_cast<double>(sol.lut_iterations));
      add_text(sol.lut_iterated ? "1" : "0");
      add(static_cast<double>(sol.lut_corrected));
    }
    if (snr_) add(static_cast<double>(sol.snr_corrected));
  }
  if (statistical_raw_) {
    add(e.raw_theta_rad * kToDeg);
    add(e.raw_multipath_rad * kToDeg);
  }
  for (int i = 0; i < e.estimator_count; ++i) {
    const FilterEstimate& f = e.estimates[static_cast<std::size_t>(i)];
    if (f.valid) {
      add(f.theta_rad * kToDeg);
    } else {
      add_text("");
    }
    if (f.valid && f.innovation_std_rad > 0.0) {
      add(f.innovation_rad * kToDeg);
      add(f.innovation_std_rad * kToDeg);
    } else {
      add_text("");
      add_text("");
    }
  }
  end_row();
}

void RunCsvWriter::write_observations(const EpochRecord& e) {
  current_ = &observations_chunk_.fields;
  const double t = to_seconds(e.t_ns);
  for (int j = 0; j < e.measurements.gps.count; ++j) {
    const auto& o = e.measurements.gps.observations[static_cast<std::size_t>(j)];
    const auto& tr = e.gps_truth.observations[static_cast<std::size_t>(j)];
    const bool fixed = e.gps_solution.fixed[static_cast<std::size_t>(j)];
    add(t);
    add(o.prn);
    add(o.azimuth_rad() * kToDeg);
    add(o.elevation_rad() * kToDeg);
    add(o.differential_phase_cycles);
    add(o.cn0_dbhz[0]);
    add(o.cn0_dbhz[1]);
    add_text(fixed ? "1" : "0");
    if (fixed)
      add(static_cast<double>(e.gps_solution.integer[static_cast<std::size_t>(j)]));
    else
      add_text("");
    if (!e.has_truth) {
      add_text(",,,");  // recorded data: no truth (four empty columns)
    } else {
      add(tr.geometric_cycles);
      add(tr.multipath_cycles * 360.0);
      add(tr.noise_cycles * 360.0);
      add(static_cast<double>(tr.integer));
    }
    if (fixed && e.has_truth) {
      add((e.gps_solution.corrected_phase_cycles[static_cast<std::size_t>(j)] -
           tr.geometric_cycles) *
          360.0);
    } else {
      add_text("");
    }
    if (fixed && directions_ && e.gps_solution.valid &&
        !std::isnan(e.gps_solution.antenna_azimuth_rad[static_cast<std::size_t>(j)])) {
      const auto jj = static_cast<std::size_t>(j);
      add(e.gps_solution.antenna_azimuth_rad[jj] * kToDeg);
      add(e.gps_solution.antenna_elevation_rad[jj] * kToDeg);
      add(e.gps_solution.reference_residual_cycles[jj] * 360.0);
      add(e.gps_solution.lut_correction_cycles[jj] * 360.0);
    } else {
      add_text(",,,");
    }
    if (snr_) {
      const SnrObservation& r = e.gps_solution.snr[static_cast<std::size_t>(j)];
      add(r.differential_amplitude);
      if (r.rate_valid)
        add(r.rate);
      else
        add_text("");
      add_text(to_string(r.region));
      if (r.region != SnrRegion::none) {
        add(r.fit.correlation);
        add(r.k_abs);
        add(r.fit.offset * 360.0);
      } else {
        add_text(",,");
      }
      add(r.correction_cycles * 360.0);
      if (!e.has_truth) {
        add_text(",");  // no truth: two empty columns
      } else {
        add(std::pow(10.0, tr.direct_cn0_dbhz / 20.0));
        add(tr.dominant_coefficient);
      }
      if (e.has_truth && std::isfinite(tr.fringe_rate_rad_s))
        add(tr.fringe_rate_rad_s);
      else
        add_text("");
      if (std::isfinite(r.residual_cycles))
        add(r.residual_cycles * 360.0);
      else
        add_text("");
      if (reflector_) {
        // The C/N0 less the model's trend and the model's reflections there (empty while no
        // model is published), the satellite's gate and whether it abstained.
        const ReflectorPrediction& p = r.reflector;
        if (p.modelled) {
          add(p.deviation_db(0));
          add(p.deviation_db(1));
          add(p.model_db(0));
          add(p.model_db(1));
          add(p.gate_explained);
        } else {
          add_text(",,,,");
        }
        add_text(p.abstained ? "1" : "0");
      }
    }
    end_row();
  }
}

}  // namespace gpsatt
