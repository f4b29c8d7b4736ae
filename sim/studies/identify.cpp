#include "sim/studies/identify.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "estimators/identification.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/interrupt.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/yaml_reader.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

std::string identify_run(const std::filesystem::path& dir, const IdentifyOptions& options) {
  const std::filesystem::path csv = dir / "timeseries.csv";
  check_folder_kind(dir, FolderKind::run);
  const CsvTable table = read_csv_table(csv);
  const int estimate = table.column(options.column);
  if (estimate < 0) {
    std::string columns;
    for (const auto& h : table.header) columns += (columns.empty() ? "" : ",") + h;
    throw InputError(csv.string() + ":1: error: no column '" + options.column +
                     "' (columns: " + columns + ")");
  }
  const int truth = table.column("truth_antenna_theta_deg") >= 0
                        ? table.column("truth_antenna_theta_deg")
                        : table.column("truth_theta_deg");
  const int time = table.column("t_s");
  if (truth < 0 || time < 0)
    throw InputError(csv.string() + ":1: error: no column '" +
                     (time < 0 ? "t_s" : "truth_theta_deg") + "': not a time series gpsatt wrote");
  std::vector<double> error;
  std::vector<double> times;
  int gaps = 0;
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    const auto& f = table.rows[row];
    // A field's number; an empty field is none (an invalid epoch, for the estimate only), and
    // anything else that is not a finite number is an error at its line and column.
    const auto number = [&](int i, double& v) {
      const std::string& s = f[static_cast<std::size_t>(i)];
      if (s.empty()) return false;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
        throw InputError(csv.string() + ":" + std::to_string(row + 2) + ":" +
                         std::to_string(i + 1) +
                         ": error: " + table.header[static_cast<std::size_t>(i)] + ": '" + s +
                         "' is not a finite number");
      }
      return true;
    };
    double e = 0.0, t = 0.0, tt = 0.0;
    if (!number(truth, t) || !number(time, tt)) {
      throw InputError(csv.string() + ":" + std::to_string(row + 2) + ": error: not a number");
    }
    times.push_back(tt);
    if (number(estimate, e)) {
      error.push_back(std::remainder((e - t) * kDeg, 2 * std::numbers::pi));
    } else {
      // An invalid epoch: hold the last value (counted, and said in the output).
      error.push_back(error.empty() ? 0.0 : error.back());
      ++gaps;
    }
  }
  if (error.size() < static_cast<std::size_t>(2 * options.segment_length)) {
    throw InputError(csv.string() + ": error: " + std::to_string(error.size()) +
                     " samples, fewer than two Welch segments of " +
                     std::to_string(options.segment_length));
  }
  const double T = times[1] - times[0];
  if (!(T > 0.0))
    throw InputError(csv.string() + ":3: error: the times do not increase (t_s " +
                     format_double(times[0]) + " then " + format_double(times[1]) + ")");
  for (std::size_t k = 2; k < times.size(); ++k) {
    if (std::abs((times[k] - times[k - 1]) - T) > 1e-9 * T) {
      throw InputError(csv.string() + ":" + std::to_string(k + 2) +
                       ": error: the time series is not evenly spaced (written with "
                       "output.timeseries_every > 1?)");
    }
  }
  GeneratorEstimator estimator{};
  try {
    estimator = generator_estimator_named(options.estimator);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("gpsatt identify: error: ") + e.what());
  }
  // The stationarity check's segments need 32 samples for their Welch PSD of a quarter.
  const int per_segment = static_cast<int>(
      std::min(options.stationarity_segment_s / T, static_cast<double>(error.size() + 1)));
  if (!(per_segment >= 32)) {
    throw InputError("--stationarity-s: error: must span at least 32 samples (" +
                     format_double(32.0 * T) + " s at this run's interval of " + format_double(T) +
                     " s), got " + format_double(options.stationarity_segment_s));
  }
  GeneratorIdentification id;
  StationarityCheck stat;
  try {
    id = identify_generator(error, T, options.segment_length, estimator);
    stat = stationarity(error, T, per_segment, std::min(options.segment_length, per_segment / 4));
  } catch (const std::invalid_argument& e) {
    throw InputError(csv.string() + ": error: the column " + options.column +
                     " cannot be fitted: " + e.what());
  }
  const FirstOrderFit fit = id.top.coloured;
  if (!std::isfinite(fit.a) || !std::isfinite(fit.b) || !std::isfinite(id.top.white_std)) {
    throw InputError(csv.string() + ": error: the column " + options.column +
                     " cannot be fitted: the identified generator is not finite (a_mp " +
                     format_double(fit.a) + ", b_mp " + format_double(fit.b / kDeg) +
                     " deg); is its error against the truth all zero?");
  }
  const FirstOrderFit scaled = rescale_frequency(fit, options.rescale_factor);

  std::ostringstream psd_csv;
  psd_csv << "frequency_hz,psd_rad2_per_hz,fitted_rad2_per_hz\n";
  for (std::size_t k = 0; k < id.psd.frequency_hz.size(); ++k) {
    psd_csv << format_double(id.psd.frequency_hz[k]) << ',' << format_double(id.psd.density[k])
            << ','
            << format_double(first_order_psd(fit.a, fit.b, id.psd.frequency_hz[k], T) +
                             2.0 * T * id.top.white_std * id.top.white_std)
            << '\n';
  }
  const auto deg = [](double rad) { return format_double(rad / kDeg); };
  const auto white_fit = [&](const FirstOrderWhiteFit& f) {
    return "{a_mp: " + format_double(f.coloured.a) + ", b_mp_deg: " + deg(f.coloured.b) +
           ", sigma_deg: " + deg(f.coloured.sigma) + ", white_noise_std_deg: " + deg(f.white_std) +
           "}";
  };
  const auto plain_fit = [&](const FirstOrderFit& f) {
    return "{a_mp: " + format_double(f.a) + ", b_mp_deg: " + deg(f.b) +
           ", sigma_deg: " + deg(f.sigma) + "}";
  };
  std::ostringstream yaml;
  yaml << "# Identified by gpsatt identify from " << csv.string() << " (column " << options.column
       << " against the truth).\n"
       << "# The generator x(k+1) = a_mp x(k) + b_mp e(k), with a white floor where the data "
          "support one\n"
       << "# (model, chosen by BIC on the exact likelihood), as fitted by the estimator named. "
          "In an\n"
       << "# estimator: {a_mp: ..., b_mp_deg: ..., measurement_noise_std_deg: "
          "white_noise_std_deg}\n# (with model first_order the white part is 0: keep the "
          "filter's own measurement noise).\n"
       << "model: " << (id.white ? "first_order_plus_white" : "first_order") << "\n"
       << "estimator: " << options.estimator << "\n"
       << "a_mp: " << format_double(fit.a) << "\n"
       << "b_mp_deg: " << deg(fit.b) << "\n"
       << "sigma_deg: " << deg(fit.sigma) << "\n"
       << "white_noise_std_deg: " << deg(id.top.white_std) << "\n"
       << "selection: {criterion: bic, log_likelihood_first_order: "
       << format_double(id.ml_first_order.log_likelihood)
       << ", log_likelihood_first_order_plus_white: " << format_double(id.ml_white.log_likelihood)
       << ", bic_difference: " << format_double(id.bic_difference) << "}\n"
       << "rescaled: {factor: " << format_double(options.rescale_factor)
       << ", a_mp: " << format_double(scaled.a) << ", b_mp_deg: " << deg(scaled.b)
       << ", white_noise_std_deg: " << deg(id.top.white_std) << "}\n"
       << "alternatives:\n"
       << "  ml_white: " << white_fit(id.ml_white.fit) << "\n"
       << "  psd_relative_white: " << white_fit(id.psd_relative_white) << "\n"
       << "  psd_log_white: " << white_fit(id.psd_log_white) << "\n"
       << "  ml_first_order: " << plain_fit(id.ml_first_order.fit.coloured) << "\n"
       << "  psd_log_first_order: " << plain_fit(id.psd_log_first_order) << "\n"
       << "  ar1_lag_one: " << plain_fit(id.ar1_lag_one) << "\n"
       << "samples: " << error.size() << "\ninvalid_epochs_held: " << gaps << "\n"
       << "sample_time_s: " << format_double(T) << "\nwelch_segment: " << options.segment_length
       << "\nwelch_segments: " << id.psd.segments << "\n"
       << "stationarity: {segment_s: " << format_double(options.stationarity_segment_s)
       << ", segments: " << stat.segments.size()
       << ", max_octave_band_spread_db: " << format_double(stat.max_band_spread_db) << "}\n";
  stop_if_interrupted();
  remove_stale_temporaries(dir);
  OutputFile psd_file(dir, "psd.csv");
  psd_file.write(psd_csv.str());
  OutputFile yaml_file(dir, "identified.yaml");
  yaml_file.write(yaml.str());
  psd_file.finish();
  yaml_file.finish();
  psd_file.publish();
  yaml_file.publish();

  char text[1400];
  const auto line = [](const char* what, const FirstOrderWhiteFit& f) {
    char l[200];
    std::snprintf(l, sizeof l, "  %-26s a_mp %.5f  b_mp %.5f deg  sigma %.4f deg  white %.4f deg\n",
                  what, f.coloured.a, f.coloured.b / kDeg, f.coloured.sigma / kDeg,
                  f.white_std / kDeg);
    return std::string(l);
  };
  const std::string lines = line("ML, white floor", id.ml_white.fit) +
                            line("PSD relative, white floor", id.psd_relative_white) +
                            line("PSD log, white floor", id.psd_log_white) +
                            line("ML, first order", id.ml_first_order.fit) +
                            line("PSD log, first order", {id.psd_log_first_order, 0.0}) +
                            line("AR(1) lag-one", {id.ar1_lag_one, 0.0});
  std::snprintf(text, sizeof text,
                "identified %s error (%zu samples at %g s, %d held):\n"
                "  model: %s (BIC difference %.1f; > 0 favours the white floor), estimator %s:\n"
                "    a_mp %.5f  b_mp %.5f deg  sigma %.4f deg  white %.4f deg\n"
                "%s"
                "  rescaled x%g: a_mp %.5f  b_mp %.5f deg\n"
                "  stationarity: %zu segments of %g s, largest octave-band spread %.2f dB\n"
                "wrote %s/: identified.yaml psd.csv\n",
                options.column.c_str(), error.size(), T, gaps,
                id.white ? "first order plus a white floor" : "first order", id.bic_difference,
                options.estimator.c_str(), fit.a, fit.b / kDeg, fit.sigma / kDeg,
                id.top.white_std / kDeg, lines.c_str(), options.rescale_factor, scaled.a,
                scaled.b / kDeg, stat.segments.size(), options.stationarity_segment_s,
                stat.max_band_spread_db, dir.string().c_str());
  return text;
}

}  // namespace gpsatt
