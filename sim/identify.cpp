#include "sim/identify.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "estimators/identification.hpp"
#include "sim/csv_table.hpp"
#include "sim/output_files.hpp"
#include "sim/yaml_reader.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

std::string identify_run(const std::filesystem::path& dir, const IdentifyOptions& options) {
  const std::filesystem::path csv = dir / "timeseries.csv";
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
  std::vector<double> error;
  std::vector<double> times;
  int gaps = 0;
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    const auto& f = table.rows[row];
    const auto number = [&](int i, double& v) {
      const std::string& s = f[static_cast<std::size_t>(i)];
      return !s.empty() && std::from_chars(s.data(), s.data() + s.size(), v).ec == std::errc();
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
  for (std::size_t k = 2; k < times.size(); ++k) {
    if (std::abs((times[k] - times[k - 1]) - T) > 1e-9 * T) {
      throw InputError(csv.string() + ":" + std::to_string(k + 2) +
                       ": error: the time series is not evenly spaced (written with "
                       "output.timeseries_every > 1?)");
    }
  }
  const PowerSpectrum psd = welch_psd(error, T, options.segment_length);
  const FirstOrderFit fit = fit_first_order_psd(psd, T);
  const FirstOrderFit ar1 = fit_ar1(error);
  const FirstOrderWhiteFit with_white = fit_first_order_plus_white_psd(psd, T);
  const FirstOrderFit scaled = rescale_frequency(fit, options.rescale_factor);
  const int per_segment = static_cast<int>(options.stationarity_segment_s / T);
  const StationarityCheck stat =
      stationarity(error, T, per_segment, std::min(options.segment_length, per_segment / 4));

  std::ostringstream psd_csv;
  psd_csv << "frequency_hz,psd_rad2_per_hz,fitted_rad2_per_hz\n";
  for (std::size_t k = 0; k < psd.frequency_hz.size(); ++k) {
    psd_csv << format_double(psd.frequency_hz[k]) << ',' << format_double(psd.density[k]) << ','
            << format_double(first_order_psd(fit.a, fit.b, psd.frequency_hz[k], T)) << '\n';
  }
  std::ostringstream yaml;
  yaml << "# Identified by gpsatt identify from " << csv.string() << " (column " << options.column
       << " against the truth).\n"
       << "# The multipath generator x(k+1) = a_mp x(k) + b_mp e(k), fitted to the Welch PSD; use "
          "it\n"
       << "# in an estimator or the statistical raw attitude: {a_mp: ..., b_mp_deg: ...}.\n"
       << "a_mp: " << format_double(fit.a) << "\n"
       << "b_mp_deg: " << format_double(fit.b / kDeg) << "\n"
       << "sigma_deg: " << format_double(fit.sigma / kDeg) << "\n"
       << "with_white_floor: {a_mp: " << format_double(with_white.coloured.a)
       << ", b_mp_deg: " << format_double(with_white.coloured.b / kDeg)
       << ", sigma_deg: " << format_double(with_white.coloured.sigma / kDeg)
       << ", white_noise_std_deg: " << format_double(with_white.white_std / kDeg) << "}\n"
       << "ar1_fit: {a_mp: " << format_double(ar1.a)
       << ", b_mp_deg: " << format_double(ar1.b / kDeg)
       << ", sigma_deg: " << format_double(ar1.sigma / kDeg) << "}\n"
       << "rescaled: {factor: " << format_double(options.rescale_factor)
       << ", a_mp: " << format_double(scaled.a) << ", b_mp_deg: " << format_double(scaled.b / kDeg)
       << "}\n"
       << "samples: " << error.size() << "\ninvalid_epochs_held: " << gaps << "\n"
       << "sample_time_s: " << format_double(T) << "\nwelch_segment: " << options.segment_length
       << "\nwelch_segments: " << psd.segments << "\n"
       << "stationarity: {segment_s: " << format_double(options.stationarity_segment_s)
       << ", segments: " << stat.segments.size()
       << ", max_octave_band_spread_db: " << format_double(stat.max_band_spread_db) << "}\n";
  OutputFile psd_file(dir, "psd.csv");
  psd_file.write(psd_csv.str());
  OutputFile yaml_file(dir, "identified.yaml");
  yaml_file.write(yaml.str());
  psd_file.finish();
  yaml_file.finish();
  psd_file.publish();
  yaml_file.publish();

  char text[512];
  std::snprintf(
      text, sizeof text,
      "identified %s error (%zu samples at %g s, %d held):\n"
      "  PSD fit    a_mp %.5f  b_mp %.5f deg  sigma %.4f deg\n"
      "  PSD fit with a white floor: a_mp %.5f  b_mp %.5f deg  sigma %.4f deg  white %.4f deg\n"
      "  AR(1) fit  a_mp %.5f  b_mp %.5f deg  sigma %.4f deg\n"
      "  rescaled x%g: a_mp %.5f  b_mp %.5f deg\n"
      "  stationarity: %zu segments of %g s, largest octave-band spread %.2f dB\n"
      "wrote %s/: identified.yaml psd.csv\n",
      options.column.c_str(), error.size(), T, gaps, fit.a, fit.b / kDeg, fit.sigma / kDeg,
      with_white.coloured.a, with_white.coloured.b / kDeg, with_white.coloured.sigma / kDeg,
      with_white.white_std / kDeg, ar1.a, ar1.b / kDeg, ar1.sigma / kDeg, options.rescale_factor,
      scaled.a, scaled.b / kDeg, stat.segments.size(), options.stationarity_segment_s,
      stat.max_band_spread_db, dir.string().c_str());
  return text;
}

}  // namespace gpsatt
