#include "sim/studies/report.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "estimators/identification.hpp"
#include "estimators/snr_compensation.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/gnuplot.hpp"
#include "sim/io/input_file.hpp"
#include "sim/io/interrupt.hpp"
#include "sim/io/lut_file.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using Table = CsvTable;

// Error of a column against the attitude the antennas had, deg; NaN where empty.
std::vector<double> error_of(const Table& t, const std::string& name) {
  const int c = t.column(name);
  const int truth = t.column("truth_antenna_theta_deg") >= 0 ? t.column("truth_antenna_theta_deg")
                                                             : t.column("truth_theta_deg");
  std::vector<double> out;
  for (const auto& r : t.rows) {
    const std::string& v = r[static_cast<std::size_t>(c)];
    out.push_back(v.empty() ? std::nan("")
                            : std::stod(v) - std::stod(r[static_cast<std::size_t>(truth)]));
  }
  return out;
}

// RUN_DIR/figures/, drawn into a temporary folder beside it that replaces it whole once every
// figure is drawn: a report that fails or is interrupted leaves the earlier figures as they
// were and no temporary, and a new one leaves none of the earlier ones beside its own.
class FiguresFolder {
 public:
  explicit FiguresFolder(const std::filesystem::path& dir)
      : final_(dir / "figures"),
        temporary_(dir / (".figures." + std::to_string(::getpid()) + ".partial")) {
    remove_stale_temporaries(dir);
    std::error_code error;
    std::filesystem::create_directories(temporary_, error);
    if (error) throw OutputError("cannot write into " + dir.string() + ": " + error.message());
  }
  ~FiguresFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(temporary_, ignored);
  }
  FiguresFolder(const FiguresFolder&) = delete;
  FiguresFolder& operator=(const FiguresFolder&) = delete;
  const std::filesystem::path& path() const { return temporary_; }

  // Replaces figures/ with the figures drawn; the list printed, of those among `names`.
  std::string publish(std::initializer_list<const char*> names) {
    stop_if_interrupted();
    std::string listing = "wrote " + final_.string() + "/:";
    for (const char* f : names)
      if (std::filesystem::exists(temporary_ / f)) listing += std::string(" ") + f;
    std::error_code error;
    std::filesystem::remove_all(final_, error);
    std::filesystem::rename(temporary_, final_, error);
    if (error) throw std::runtime_error("cannot rename into " + final_.string());
    return listing + "\n";
  }

 private:
  std::filesystem::path final_, temporary_;
};

}  // namespace

namespace {

// The multipath per satellite before and after the SNR compensation (summary.json's rms).
void per_satellite_figure(const std::filesystem::path& dir, const std::filesystem::path& data,
                          const std::filesystem::path& figures, std::ostringstream& gp) {
  {
    check_input_file(dir / "summary.json", kMaxJsonBytes, "run's summary.json");
    std::ifstream in(dir / "summary.json");
    const nlohmann::json summary = nlohmann::json::parse(in);
    std::ofstream out(data / "per_prn.dat");
    const auto& before = summary["metrics"]["multipath_phase"]["per_prn"];
    const auto& after = summary["metrics"]["multipath_phase_snr"]["per_prn"];
    for (const auto& [prn, m] : before.items()) {
      out << prn << ' ' << format_double(m["rms_deg"].get<double>()) << ' '
          << format_double(after[prn]["rms_deg"].get<double>()) << '\n';
    }
  }
  gp << "set output " << gnuplot_quote(figures / "snr_per_satellite.png") << "\n"
     << "set title 'Multipath differential-phase error per satellite, before and after SNR "
        "compensation (rms)'\nset xlabel 'PRN'\nset ylabel 'rms (deg)'\nset style data histogram\n"
     << "set style histogram clustered\nset style fill solid 0.6\nset boxwidth 0.9\n"
     << "plot " << gnuplot_quote(data / "per_prn.dat") << " using 2:xtic(1) title 'before', "
     << gnuplot_quote(data / "per_prn.dat") << " using 3 title 'after'\nset style data lines\n"
     << "set style fill empty\nset key outside right\n";
}

// The SNR technique's figures from a run's observations.csv (with SNR compensation): the
// paper's Fig. 17 for the satellite pass with the most R1 time (the multipath error, the
// paper's non-causal ±100 s derivative of the differential amplitude scaled by ±k with the
// paper's sign rule and the software's median fitted k in R1 on that pass, the error left
// after the software's causal correction, and the regions it labelled), and the multipath
// per satellite before and after. Returns false when the run has no SNR columns.
bool snr_figures(const std::filesystem::path& dir, const std::filesystem::path& data,
                 const std::filesystem::path& figures, std::ostringstream& gp) {
  const std::filesystem::path observations = dir / "observations.csv";
  if (!std::filesystem::exists(observations)) return false;
  CsvReader csv(observations);
  const auto& h = csv.header();
  if (std::find(h.begin(), h.end(), "snr_region") == h.end()) return false;
  const std::size_t c_t = csv.column("t_s"), c_prn = csv.column("prn"),
                    c_el = csv.column("elevation_deg"), c_da = csv.column("differential_amplitude"),
                    c_mp = csv.column("truth_multipath_deg"), c_region = csv.column("snr_region"),
                    c_k = csv.column("snr_k"), c_corr = csv.column("snr_correction_deg");
  struct Row {
    double t, el, da, mp, k, corr;
    int region;
  };
  // Passes by PRN: a new pass where the PRN was not seen for more than 10 s.
  std::vector<std::vector<Row>> passes;
  std::array<int, 33> current{};
  current.fill(-1);
  std::array<double, 33> last_t{};
  while (csv.next()) {
    const auto& f = csv.fields();
    const int prn = std::stoi(f[c_prn]);
    // Recorded data has no truth: no figure of the multipath error.
    if (prn < 1 || prn > 32 || f[c_mp].empty() || f[c_da].empty()) continue;
    const double t = std::stod(f[c_t]);
    int& index = current[static_cast<std::size_t>(prn)];
    if (index < 0 || t - last_t[static_cast<std::size_t>(prn)] > 10.0) {
      index = static_cast<int>(passes.size());
      passes.emplace_back();
    }
    last_t[static_cast<std::size_t>(prn)] = t;
    const std::string& r = f[c_region];
    passes[static_cast<std::size_t>(index)].push_back(
        {t, std::stod(f[c_el]), std::stod(f[c_da]), std::stod(f[c_mp]),
         f[c_k].empty() ? 0.0 : std::stod(f[c_k]), std::stod(f[c_corr]),
         r == "R1"   ? 1
         : r == "R2" ? 2
         : r == "R3" ? 3
                     : 0});
  }
  std::size_t best = 0, best_r1 = 0;
  for (std::size_t p = 0; p < passes.size(); ++p) {
    const auto r1 = static_cast<std::size_t>(std::count_if(
        passes[p].begin(), passes[p].end(), [](const Row& r) { return r.region == 1; }));
    if (r1 > best_r1) {
      best = p;
      best_r1 = r1;
    }
  }
  if (best_r1 == 0) return false;
  const std::vector<Row>& pass = passes[best];
  std::vector<double> t, da, ks;
  for (const Row& r : pass) {
    t.push_back(r.t);
    da.push_back(r.da);
    if (r.region == 1 && r.k > 0.0) ks.push_back(r.k);
  }
  if (ks.empty()) return false;
  std::nth_element(ks.begin(), ks.begin() + static_cast<std::ptrdiff_t>(ks.size() / 2), ks.end());
  const double k = ks[ks.size() / 2];
  {
    std::ofstream out(data / "fig17.dat");
    for (std::size_t i = 0; i < pass.size(); ++i) {
      const double slope = centred_slope(t, da, i, 100.0);
      const bool rising =
          i + 1 < pass.size() ? pass[i + 1].el > pass[i].el : i > 0 && pass[i].el > pass[i - 1].el;
      out << format_double(pass[i].t) << ' ' << format_double(pass[i].mp) << ' '
          << (std::isnan(slope) ? std::string("NaN")
                                : format_double(snr_phase_error_rad(slope, k, rising) / kDeg))
          << ' ' << format_double(pass[i].mp - pass[i].corr) << ' ' << pass[i].region << '\n';
    }
  }
  gp << "unset logscale\nset output " << gnuplot_quote(figures / "fig17_snr_derivative.png") << "\n"
     << "set key inside top left\nset title sprintf('Fig. 17: d(diff. amplitude)/dt (+-100 s fit) "
        "over +-k, k = %.3g, and the multipath error', "
     << k << ")\nset xlabel 'time (s)'\nset ylabel 'differential phase (deg)'\n"
     << "set y2label 'region (1 R1, 2 R2, 3 R3, 0 none)'\nset y2range [-0.5:12]\nset y2tics 0,1,3\n"
     << "plot " << gnuplot_quote(data / "fig17.dat")
     << " using 1:2 with lines lw 2 title 'multipath error', " << gnuplot_quote(data / "fig17.dat")
     << " using 1:3 with lines dt 2 title 'derivative / +-k', " << gnuplot_quote(data / "fig17.dat")
     << " using 1:4 with lines lw 1 title 'after causal compensation', "
     << gnuplot_quote(data / "fig17.dat")
     << " using 1:5 axes x1y2 with steps lw 2 title 'region (software)'\n"
     << "unset y2label\nunset y2tics\nset y2range [*:*]\n";
  per_satellite_figure(dir, data, figures, gp);
  return true;
}

// The reflector model's figures from a run's observations.csv (`snr.method: reflector_model`):
// for the satellite pass with the most corrected epochs, both antennas' C/N0 deviation from the
// model's trend with the model's reflections (what was fitted) and the multipath error before
// and after the correction; over the sky (15 deg of azimuth by 10 of elevation), the share of
// the multipath's rms the correction removed; and the multipath per satellite. Returns false
// when the run has no reflector-model columns.
bool reflector_figures(const std::filesystem::path& dir, const std::filesystem::path& data,
                       const std::filesystem::path& figures, std::ostringstream& gp) {
  const std::filesystem::path observations = dir / "observations.csv";
  if (!std::filesystem::exists(observations)) return false;
  CsvReader csv(observations);
  const auto& h = csv.header();
  if (std::find(h.begin(), h.end(), "snr_model_db_1") == h.end()) return false;
  const std::size_t c_t = csv.column("t_s"), c_prn = csv.column("prn"),
                    c_az = csv.column("azimuth_deg"), c_el = csv.column("elevation_deg"),
                    c_mp = csv.column("truth_multipath_deg"),
                    c_corr = csv.column("snr_correction_deg"),
                    c_dev1 = csv.column("snr_deviation_db_1"),
                    c_dev2 = csv.column("snr_deviation_db_2"),
                    c_mod1 = csv.column("snr_model_db_1"), c_mod2 = csv.column("snr_model_db_2"),
                    c_fixed = csv.column("fixed");
  struct Row {
    double t, dev1, dev2, mod1, mod2, mp, corr;
  };
  constexpr int kAz = 24, kEl = 9;
  std::array<std::array<double, 3>, kAz * kEl> sky{};  // Σ before², Σ after², count
  std::vector<std::vector<Row>> passes;
  std::vector<int> corrected;
  std::array<int, 33> current{};
  current.fill(-1);
  std::array<double, 33> last_t{};
  const auto number = [](const std::string& f) {
    return f.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(f);
  };
  while (csv.next()) {
    const auto& f = csv.fields();
    const int prn = std::stoi(f[c_prn]);
    if (prn < 1 || prn > 32 || f[c_fixed] != "1" || f[c_mp].empty()) continue;
    const double t = std::stod(f[c_t]);
    int& index = current[static_cast<std::size_t>(prn)];
    if (index < 0 || t - last_t[static_cast<std::size_t>(prn)] > 10.0) {
      index = static_cast<int>(passes.size());
      passes.emplace_back();
      corrected.push_back(0);
    }
    last_t[static_cast<std::size_t>(prn)] = t;
    const Row r{t,
                number(f[c_dev1]),
                number(f[c_dev2]),
                number(f[c_mod1]),
                number(f[c_mod2]),
                std::stod(f[c_mp]),
                number(f[c_corr])};
    passes[static_cast<std::size_t>(index)].push_back(r);
    corrected[static_cast<std::size_t>(index)] += r.corr != 0.0 ? 1 : 0;
    double az = std::fmod(std::stod(f[c_az]), 360.0);
    if (az < 0.0) az += 360.0;
    const int ia = std::clamp(static_cast<int>(az / 15.0), 0, kAz - 1);
    const int ie = std::clamp(static_cast<int>(std::stod(f[c_el]) / 10.0), 0, kEl - 1);
    auto& cell = sky[static_cast<std::size_t>(ia * kEl + ie)];
    const double after = r.mp - (std::isfinite(r.corr) ? r.corr : 0.0);
    cell[0] += r.mp * r.mp;
    cell[1] += after * after;
    cell[2] += 1.0;
  }
  const auto most = std::max_element(corrected.begin(), corrected.end());
  if (most == corrected.end() || *most == 0) return false;
  const std::vector<Row>& pass = passes[static_cast<std::size_t>(most - corrected.begin())];
  {
    std::ofstream out(data / "reflector_pass.dat");
    const auto put = [&](double x) {
      out << (std::isfinite(x) ? format_double(x) : std::string("NaN")) << ' ';
    };
    for (const Row& r : pass) {
      put(r.t);
      put(r.dev1);
      put(r.mod1);
      put(r.dev2);
      put(r.mod2);
      put(r.mp);
      put(r.mp - (std::isfinite(r.corr) ? r.corr : 0.0));
      out << '\n';
    }
  }
  {
    // Polar: the angle the azimuth (north up, clockwise), the radius 90 − elevation.
    std::ofstream out(data / "reflector_sky.dat");
    for (int ia = 0; ia < kAz; ++ia) {
      for (int ie = 0; ie < kEl; ++ie) {
        const auto& cell = sky[static_cast<std::size_t>(ia * kEl + ie)];
        if (cell[2] < 30.0 || !(cell[0] > 0.0)) continue;
        out << format_double(15.0 * ia + 7.5) << ' ' << format_double(90.0 - (10.0 * ie + 5.0))
            << ' ' << format_double(100.0 * (1.0 - std::sqrt(cell[1] / cell[0]))) << '\n';
      }
    }
  }
  const std::string pd = gnuplot_quote(data / "reflector_pass.dat");
  gp << "unset logscale\nset output " << gnuplot_quote(figures / "snr_reflector_model.png") << "\n"
     << "set key inside top left\nset title 'C/N0 less the fitted direct-signal trend, and the "
        "fitted reflections (one pass)'\nset xlabel 'time (s)'\nset ylabel 'dB'\n"
     << "plot " << pd << " using 1:2 with lines title 'antenna 1, measured', " << pd
     << " using 1:3 with lines lw 2 title 'antenna 1, model', " << pd
     << " using 1:4 with lines title 'antenna 2, measured', " << pd
     << " using 1:5 with lines lw 2 title 'antenna 2, model'\n";
  gp << "set output " << gnuplot_quote(figures / "snr_reflector_phase.png") << "\n"
     << "set title 'Multipath differential-phase error, before and after the reflector model "
        "(same pass)'\nset ylabel 'deg'\n"
     << "plot " << pd << " using 1:6 with lines lw 2 title 'before', " << pd
     << " using 1:7 with lines title 'after'\n";
  gp << "set output " << gnuplot_quote(figures / "snr_reflector_sky.png") << "\n"
     << "set title 'Share of the multipath rms removed, by sky cell (%)'\nunset key\n"
     << "unset xlabel\nunset ylabel\n"
     << "set polar\nset angles degrees\nset theta clockwise top\nset rrange [0:90]\n"
     << "set rtics 30\nset grid polar 30\nunset xtics\nunset ytics\nunset border\n"
     << "set size square\nset cbrange [-50:100]\nset palette rgbformulae 33,13,10\n"
     << "plot " << gnuplot_quote(data / "reflector_sky.dat")
     << " using 1:2:3 with points pt 5 ps 2.5 palette\n"
     << "unset polar\nset size nosquare\nset xtics\nset ytics\nset border\nunset grid\n"
     << "set key\n";
  per_satellite_figure(dir, data, figures, gp);
  return true;
}

// The paper's Fig. 2 from a run's observations.csv: the differential-phase error (and its
// multipath part, from the truth columns) over the longest satellite pass. Streamed: each
// PRN's current pass and the longest finished one are all that is held. Returns false when
// the run has no observations.
bool phase_figure(const std::filesystem::path& dir, const std::filesystem::path& data,
                  const std::filesystem::path& figures, std::ostringstream& gp) {
  const std::filesystem::path observations = dir / "observations.csv";
  if (!std::filesystem::exists(observations)) return false;
  CsvReader csv(observations);
  const std::size_t c_t = csv.column("t_s"), c_prn = csv.column("prn"),
                    c_error = csv.column("truth_phase_error_deg"),
                    c_mp = csv.column("truth_multipath_deg");
  struct Sample {
    double t, error, multipath;
  };
  std::array<std::vector<Sample>, 33> current;
  std::vector<Sample> longest;
  int longest_prn = 0;
  auto finish = [&](int prn) {
    auto& pass = current[static_cast<std::size_t>(prn)];
    if (pass.size() > longest.size()) {
      longest.swap(pass);
      longest_prn = prn;
    }
    pass.clear();
  };
  while (csv.next()) {
    const auto& f = csv.fields();
    const int prn = std::stoi(f[c_prn]);
    if (prn < 1 || prn > 32 || f[c_error].empty()) continue;
    const double t = std::stod(f[c_t]);
    auto& pass = current[static_cast<std::size_t>(prn)];
    if (!pass.empty() && t - pass.back().t > 10.0) finish(prn);
    pass.push_back({t, std::stod(f[c_error]), std::stod(f[c_mp])});
  }
  for (int prn = 1; prn <= 32; ++prn) finish(prn);
  if (longest.size() < 2) return false;
  {
    std::ofstream out(data / "fig2.dat");
    for (const Sample& s : longest)
      out << format_double(s.t) << ' ' << format_double(s.error) << ' '
          << format_double(s.multipath) << '\n';
  }
  gp << "set output " << gnuplot_quote(figures / "fig2_differential_phase_error.png") << "\n"
     << "set title 'Fig. 2: differential carrier-phase error, PRN " << longest_prn
     << " over its longest pass'\nset xlabel 'time (s)'\nset ylabel 'error (deg of phase)'\n"
     << "plot " << gnuplot_quote(data / "fig2.dat")
     << " using 1:2 with lines lw 1 title 'total (multipath + receiver noise)', "
     << gnuplot_quote(data / "fig2.dat") << " using 1:3 with lines lw 2 title 'multipath'\n";
  return true;
}

// The figures of a look-up-table study (`gpsatt lut study`): one satellite's error before
// and after compensation on the apply day (the paper's Fig. 7), the table as a sky map, and
// the error against the cell size.
std::string report_lut_study(const std::filesystem::path& dir, const nlohmann::json& summary) {
  const int prn = summary["grid"]["prn"].get<int>();
  FiguresFolder folder(dir);
  const std::filesystem::path& figures = folder.path();
  const std::filesystem::path data = figures / (".data." + std::to_string(::getpid()));
  std::filesystem::create_directories(data);
  const std::filesystem::path observations = dir / "apply" / "observations.csv";
  bool fig7 = false;
  if (std::filesystem::exists(observations)) {
    CsvReader csv(observations);  // streamed: a day's observations are many rows
    const std::size_t c_t = csv.column("t_s"), c_prn = csv.column("prn"),
                      c_before = csv.column("truth_phase_error_deg"),
                      c_corr = csv.column("lut_correction_deg");
    const std::string prn_text = std::to_string(prn);
    std::ofstream out(data / "fig7.dat");
    while (csv.next()) {
      const std::vector<std::string>& f = csv.fields();
      if (f[c_prn] != prn_text || f[c_before].empty() || f[c_corr].empty()) continue;
      out << f[c_t] << ' ' << f[c_before] << ' '
          << format_double(std::stod(f[c_before]) - std::stod(f[c_corr])) << '\n';
      fig7 = true;
    }
  }
  // The finest table as a sky map.
  const double cell = summary["grid"]["tables"][0]["cell_deg"].get<double>();
  const MultipathTable table =
      read_table((dir / ("lut_" + format_double(cell) + "deg.csv")).string());
  {
    std::ofstream out(data / "sky.dat");
    for (int j = 0; j < table.elevation_cells(); ++j)
      for (int i = 0; i < table.azimuth_cells(); ++i)
        if (table.has(i, j))
          out << format_double((i + 0.5) * cell) << ' ' << format_double((j + 0.5) * cell - 90.0)
              << ' ' << format_double(table.value(i, j) * 360.0) << '\n';
  }
  {
    std::ofstream out(data / "cells.dat");
    for (const auto& t : summary["grid"]["tables"]) {
      out << format_double(t["cell_deg"].get<double>()) << ' '
          << format_double(t["sigma_deg"].get<double>()) << ' '
          << format_double(t["prn_sigma_deg"].get<double>()) << '\n';
    }
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,600 font 'sans,11' noenhanced\nset grid\n";
  if (fig7) {
    gp << "set output " << gnuplot_quote(figures / "fig7_lut_before_after.png") << "\n"
       << "set title 'PRN " << prn << ": differential-phase error before and after the table'\n"
       << "set xlabel 'time (s)'\nset ylabel 'error (deg of phase)'\nset key outside right\n"
       << "plot " << gnuplot_quote(data / "fig7.dat") << " using 1:2 with dots title 'before', "
       << gnuplot_quote(data / "fig7.dat") << " using 1:3 with dots title 'after'\n";
  }
  gp << "set output " << gnuplot_quote(figures / "lut_sky_map.png") << "\n"
     << "set title 'Look-up table, " << format_double(cell)
     << " deg cells: expected error (deg of phase) by direction in the antenna frame'\n"
     << "set xlabel 'azimuth (deg)'\nset ylabel 'elevation (deg)'\nset xrange [0:360]\n"
     << "set yrange [0:90]\nset palette defined (-1 'blue', 0 'white', 1 'red')\n"
     << "set cbrange [-30:30]\nunset key\n"
     << "plot " << gnuplot_quote(data / "sky.dat")
     << " using 1:2:3 with points pt 5 ps 0.4 palette\n";
  const double none = summary["grid"]["none"]["sigma_deg"].get<double>();
  const double none_prn = summary["grid"]["none"]["prn_sigma_deg"].get<double>();
  gp << "set output " << gnuplot_quote(figures / "lut_error_vs_cell.png") << "\n"
     << "set title 'Error after compensation against cell size (dashed: no table)'\n"
     << "set xlabel 'cell size (deg)'\nset ylabel 'error, 1 sigma (deg of phase)'\n"
     << "set autoscale\nset yrange [0:*]\nset key outside right\nunset colorbox\n"
     << "plot " << gnuplot_quote(data / "cells.dat")
     << " using 1:2 with linespoints lw 2 title 'all satellites', "
     << gnuplot_quote(data / "cells.dat") << " using 1:3 with linespoints lw 2 title 'PRN " << prn
     << "', " << format_double(none) << " with lines dt 2 title 'all, none', "
     << format_double(none_prn) << " with lines dt 2 title 'PRN, none'\n";
  run_gnuplot(gp.str(), data);
  return folder.publish({"fig7_lut_before_after.png", "lut_sky_map.png", "lut_error_vs_cell.png"});
}

}  // namespace

std::string report_run(const std::filesystem::path& dir,
                       const ProcessNoiseSweep& process_noise_sweep) {
  {
    check_input_file(dir / "summary.json", kMaxJsonBytes, "run's summary.json");
    std::ifstream in(dir / "summary.json");
    if (in) {
      nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
      if (!summary.is_discarded() && summary.value("schema", "") == "gpsatt.lut_study.v1") {
        return report_lut_study(dir, summary);
      }
    }
  }
  const Table t = read_csv_table(dir / "timeseries.csv");
  if (t.rows.size() < 16)
    throw InputError((dir / "timeseries.csv").string() + ": error: too short to plot");
  const int time = t.column("t_s");
  FiguresFolder folder(dir);
  const std::filesystem::path& figures = folder.path();
  const std::filesystem::path data = figures / (".data." + std::to_string(::getpid()));
  std::filesystem::create_directories(data);

  // Which estimates are there: raw, and every <name>_theta_deg but the truth's and feedback's.
  std::vector<std::string> estimates;
  for (const auto& h : t.header) {
    if (h.size() > 10 && h.ends_with("_theta_deg") && !h.starts_with("truth_") &&
        h != "reference_theta_deg" && h != "feedback_theta_deg") {
      estimates.push_back(h);
    }
  }
  if (estimates.empty())
    throw InputError(dir.string() + ": error: the run has no raw attitude or estimator to plot");

  {  // Errors against time (the paper's Figs. 10 and 15).
    std::ofstream out(data / "errors.dat");
    std::vector<std::vector<double>> errors;
    for (const auto& e : estimates) errors.push_back(error_of(t, e));
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
      out << t.rows[k][static_cast<std::size_t>(time)];
      for (const auto& e : errors)
        out << ' ' << (std::isnan(e[k]) ? std::string("NaN") : format_double(e[k]));
      out << '\n';
    }
  }
  // The raw error's spectra: segments (Fig. 11) and the fit (Fig. 12).
  std::vector<double> raw = error_of(t, estimates.front());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (std::isnan(raw[k])) raw[k] = k > 0 ? raw[k - 1] : 0.0;
    raw[k] *= kDeg;
  }
  const double T = std::stod(t.rows[1][static_cast<std::size_t>(time)]) -
                   std::stod(t.rows[0][static_cast<std::size_t>(time)]);
  const int fft = static_cast<int>(std::min<std::size_t>(4096, raw.size() / 2));
  const PowerSpectrum psd = welch_psd(raw, T, fft);
  const FirstOrderWhiteFit fit = fit_first_order_plus_white_psd(psd, T);
  {
    std::ofstream out(data / "psd.dat");
    for (std::size_t k = 0; k < psd.frequency_hz.size(); ++k) {
      const double model = first_order_psd(fit.coloured.a, fit.coloured.b, psd.frequency_hz[k], T) +
                           2.0 * T * fit.white_std * fit.white_std;
      out << format_double(psd.frequency_hz[k]) << ' '
          << format_double(psd.density[k] / (kDeg * kDeg)) << ' '
          << format_double(model / (kDeg * kDeg)) << '\n';
    }
  }
  const int per_segment =
      static_cast<int>(std::min<double>(21600.0 / T, static_cast<double>(raw.size()) / 2.0));
  const StationarityCheck stat = stationarity(raw, T, per_segment, std::min(fft, per_segment / 4));
  {
    std::ofstream out(data / "segments.dat");
    for (std::size_t s = 0; s < stat.segments.size(); ++s) {
      for (std::size_t k = 0; k < stat.segments[s].frequency_hz.size(); ++k) {
        out << format_double(stat.segments[s].frequency_hz[k]) << ' '
            << format_double(stat.segments[s].density[k] / (kDeg * kDeg)) << '\n';
      }
      out << "\n\n";
    }
  }
  // Error against process noise for every filter, from the run's own resolved scenario.
  bool sweep = false;
  {
    const LoadedScenario loaded = load_scenario_file((dir / "scenario.yaml").string());
    if (process_noise_sweep && !loaded.scenario.estimators.empty() &&
        loaded.scenario.feedback.estimator < 0) {
      sweep = true;
      std::ofstream out(data / "sweep.dat");
      for (const ProcessNoisePoint& point : process_noise_sweep(loaded.scenario)) {
        out << format_double(point.fraction);
        for (const double sigma : point.sigma_deg) out << ' ' << format_double(sigma);
        out << '\n';
      }
    }
  }

  std::ostringstream gp;
  // noenhanced: estimator names keep their underscores.
  gp << "set terminal pngcairo size 1000,600 font 'sans,11' noenhanced\nset grid\nset key outside "
        "right\n";
  gp << "set output " << gnuplot_quote(figures / "fig10_raw_attitude_error.png") << "\n"
     << "set title 'Attitude error of the raw solution (" << estimates.front() << "), first 2 h'\n"
     << "set xlabel 'time (s)'\nset ylabel 'error (deg)'\n"
     << "plot " << gnuplot_quote(data / "errors.dat")
     << " every ::0::7200 using 1:2 with lines lw 1 title 'raw'\n";
  gp << "set output " << gnuplot_quote(figures / "fig15_estimation_errors.png") << "\n"
     << "set title 'Attitude estimation errors, first 2 h'\nplot ";
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    const std::string label = estimates[i].substr(0, estimates[i].size() - 10);
    gp << (i ? ", " : "") << gnuplot_quote(data / "errors.dat")
       << " every ::0::7200 using 1:" << i + 2 << " with lines title '" << label << "'";
  }
  gp << "\n";
  gp << "set logscale xy\nset xlabel 'frequency (Hz)'\nset ylabel 'PSD (deg²/Hz)'\n";
  gp << "set output " << gnuplot_quote(figures / "fig11_psd_segments.png") << "\n"
     << "set title 'PSD of the raw error, consecutive " << per_segment * T / 3600.0
     << " h segments (spread " << stat.max_band_spread_db << " dB)'\nplot ";
  for (std::size_t s = 0; s < stat.segments.size(); ++s) {
    gp << (s ? ", " : "") << gnuplot_quote(data / "segments.dat") << " index " << s
       << " using 1:2 with lines title 'segment " << s + 1 << "'";
  }
  if (stat.segments.empty())
    gp << gnuplot_quote(data / "psd.dat") << " using 1:2 with lines title 'whole run'";
  gp << "\n";
  gp << "set output " << gnuplot_quote(figures / "fig12_psd_fit.png") << "\n"
     << "set title sprintf('PSD of the raw error and the fitted generator (a = %.4f, b = %.4f deg, "
        "white %.4f deg)', "
     << fit.coloured.a << ", " << fit.coloured.b / kDeg << ", " << fit.white_std / kDeg << ")\n"
     << "plot " << gnuplot_quote(data / "psd.dat") << " using 1:2 with lines title 'Welch PSD', "
     << gnuplot_quote(data / "psd.dat")
     << " using 1:3 with lines lw 2 title 'first order + white'\n";
  if (sweep) {
    gp << "set output " << gnuplot_quote(figures / "error_vs_process_noise.png") << "\n"
       << "set title 'Estimation error against process noise (6 h at most)'\n"
       << "set xlabel 'process noise / the scenario''s'\nset ylabel 'error, 1 sigma (deg)'\nplot ";
    std::size_t i = 0;
    for (const auto& e : estimates) {
      if (e == "raw_theta_deg") continue;
      gp << (i ? ", " : "") << gnuplot_quote(data / "sweep.dat") << " using 1:" << i + 2
         << " with linespoints title '" << e.substr(0, e.size() - 10) << "'";
      ++i;
    }
    gp << "\n";
  }
  gp << "unset logscale\nset autoscale\n";
  phase_figure(dir, data, figures, gp);
  if (!reflector_figures(dir, data, figures, gp)) snr_figures(dir, data, figures, gp);
  run_gnuplot(gp.str(), data);
  return folder.publish(
      {"fig2_differential_phase_error.png", "fig10_raw_attitude_error.png",
       "fig11_psd_segments.png", "fig12_psd_fit.png", "fig15_estimation_errors.png",
       "error_vs_process_noise.png", "fig17_snr_derivative.png", "snr_per_satellite.png",
       "snr_reflector_model.png", "snr_reflector_phase.png", "snr_reflector_sky.png"});
}

}  // namespace gpsatt
