#include "sim/studies/paper.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "sim/campaign/campaign.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/identify.hpp"
#include "sim/studies/lut.hpp"
#include "sim/studies/report.hpp"

namespace gpsatt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Written first: it says a folder holds a reproduction (finished or not), which a rerun replaces.
constexpr const char* kMarker = ".gpsatt-paper";
// L1: 190.29 mm a cycle, so 1 mm of phase is 360 / 190.29 deg.
constexpr double kDegPerMm = 360.0 / 190.293672798;

// One line of a table: the paper's figure (as printed there, and the interval it stands for:
// its rounding, or the range it gives), ours (with the 95 % interval of the mean for a
// campaign), and why they differ where they do.
struct Entry {
  std::string quantity;
  std::string paper;  // as the paper gives it; "—" where it gives none
  double paper_low = kNaN, paper_high = kNaN;
  double paper_value = kNaN;  // the figure itself; NaN for a range
  double ours = kNaN;
  double ci_low = kNaN, ci_high = kNaN;
  int decimals = 3;
  std::string unit;
  std::string why;                      // shown where ours is close or differs
  std::optional<bool> agrees_override;  // a claim rather than a figure
  bool has_paper() const { return !std::isnan(paper_low); }
  // The verdict: "agrees" where ours (a campaign: its 95 % interval of the mean) reaches the
  // interval the paper's figure stands for; "close" where it reaches that interval widened by
  // 5 % of the figure, about two standard deviations of a single 24 h run between seeds (the
  // report gives the campaigns' figure), which is what each of the paper's figures is;
  // "differs" beyond; "" where the paper gives nothing. A claim has its own verdict.
  std::string verdict() const {
    if (agrees_override) return *agrees_override ? "agrees" : "differs";
    if (!has_paper()) return "";
    auto reaches = [&](double lo, double hi) {
      return std::isnan(ci_low) ? ours >= lo && ours <= hi : ci_high >= lo && ci_low <= hi;
    };
    if (reaches(paper_low, paper_high)) return "agrees";
    const double slack = 0.05 * std::max(std::abs(paper_low), std::abs(paper_high));
    return reaches(paper_low - slack, paper_high + slack) ? "close" : "differs";
  }
  // Ours minus the paper's figure; for a range, how far outside it ours lies (0 inside).
  double difference() const {
    if (!has_paper()) return kNaN;
    if (!std::isnan(paper_value)) return ours - paper_value;
    return ours < paper_low ? ours - paper_low : ours > paper_high ? ours - paper_high : 0.0;
  }
};

struct Table {
  std::string title;
  std::string setting;  // what was run, one sentence
  std::vector<Entry> entries;
  std::vector<std::pair<std::string, std::string>> figures;  // caption, path under out
};

std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// The paper's figure as printed, standing for its rounding interval.
Entry paper_figure(std::string quantity, const std::string& printed, std::string unit,
                   int decimals) {
  Entry e;
  e.quantity = std::move(quantity);
  e.paper = printed;
  const double v = std::stod(printed);
  const auto dot = printed.find('.');
  const int places = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  const double half = 0.5 * std::pow(10.0, -places);
  e.paper_low = v - half;
  e.paper_high = v + half;
  e.paper_value = v;
  e.unit = std::move(unit);
  e.decimals = decimals;
  return e;
}

Entry paper_range(std::string quantity, std::string printed, double low, double high,
                  std::string unit, int decimals) {
  Entry e;
  e.quantity = std::move(quantity);
  e.paper = std::move(printed);
  e.paper_low = low;
  e.paper_high = high;
  e.unit = std::move(unit);
  e.decimals = decimals;
  return e;
}

Entry ours_only(std::string quantity, std::string unit, int decimals) {
  Entry e;
  e.quantity = std::move(quantity);
  e.paper = "—";
  e.unit = std::move(unit);
  e.decimals = decimals;
  return e;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return nlohmann::json::parse(in);
}

double number(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return kNaN;
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : kNaN;
}

// A campaign metric: its mean and the 95 % interval of the mean.
void from_campaign(Entry& e, const nlohmann::json& summary, const std::string& metric) {
  const auto& m = summary["metrics"][metric];
  e.ours = m["mean"].get<double>();
  e.ci_low = m["ci95_mean"][0].get<double>();
  e.ci_high = m["ci95_mean"][1].get<double>();
}

// ---- The studies ---------------------------------------------------------------------------

struct Study {
  std::string name;
  std::function<void()> run;
  double wall_s = 0.0;
};

// Runs the studies on `threads` workers (each study is one thread; campaigns are run apart).
void run_studies(std::vector<Study>& studies, int threads, bool quiet) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  {
    std::vector<std::jthread> workers;
    for (int w = 0; w < threads; ++w) {
      workers.emplace_back([&] {
        for (;;) {
          {
            const std::lock_guard lock(mutex);
            if (failure) return;
          }
          const std::size_t k = next.fetch_add(1);
          if (k >= studies.size()) return;
          const auto start = std::chrono::steady_clock::now();
          try {
            studies[k].run();
          } catch (...) {
            const std::lock_guard lock(mutex);
            if (!failure) failure = std::current_exception();
            return;
          }
          studies[k].wall_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (!quiet) {
            const std::lock_guard lock(mutex);
            std::fprintf(stderr, "paper: %s done (%.1f s)\n", studies[k].name.c_str(),
                         studies[k].wall_s);
          }
        }
      });
    }
  }
  if (failure) std::rethrow_exception(failure);
}

void single_run(const std::filesystem::path& scenario, const std::vector<std::string>& overrides,
                const std::filesystem::path& folder, bool identify) {
  const LoadedScenario loaded = load_scenario_file(scenario.string(), overrides);
  run_scenario(loaded, folder);
  if (identify) identify_run(folder, IdentifyOptions{});
  report_run(folder, /*process_noise_sweep=*/false);
}

// A folder for the reproduction: new, empty, or an earlier reproduction (then emptied of it).
void prepare_folder(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec)) {
    if (!fs::exists(out / kMarker))
      throw InputError("gpsatt paper: error: " + out.string() +
                       " holds other files and no earlier reproduction (no " + kMarker +
                       "); choose another --out");
    for (const char* d : {"ground", "leo", "lut", "kinematic_run", "kinematic", "dynamical",
                          "snr_single", "snr_facility", "inertia"})
      fs::remove_all(out / d);
    for (const char* f : {"report.md", "paper.json", "timing.json"}) fs::remove(out / f, ec);
  }
  OutputFolder folder(out);  // made and checked writable, before any work
  write_file_atomically(out, kMarker, "gpsatt paper\n");
  folder.keep();
}

// ---- The tables ------------------------------------------------------------------------------

Table phase_table(const std::filesystem::path& out, const std::string& span,
                  const std::string& seed) {
  const auto ground = read_json(out / "ground" / "summary.json");
  const auto leo = read_json(out / "leo" / "summary.json");
  const YAML::Node id = YAML::LoadFile((out / "leo" / "identified.yaml").string());
  const YAML::Node& w = id;  // the top level: the model the data support
  const double a = w["a_mp"].as<double>(), b = w["b_mp_deg"].as<double>();
  Table t;
  t.title = "Differential carrier phase and the LS attitude (the paper's Figs. 2, 10, 11, 12)";
  t.setting = "ground_facility.yaml (the baseline at rest among the facility's reflectors, " +
              span + ") and leo_filters.yaml (the closed loop in orbit, the physical GPS chain, " +
              span + "), seed " + seed +
              "; the "
              "generator identified from the LEO LS error (gpsatt identify: " +
              (id["model"].as<std::string>() == "first_order"
                   ? std::string("first order, BIC refusing a white floor")
                   : std::string("first order plus a white floor, by BIC")) +
              ").";
  Entry phase = paper_figure("differential-phase error, ground facility, 1σ", "10.8", "deg", 2);
  phase.ours = number(ground, {"metrics", "phase", "sigma_deg"});
  phase.why =
      "The facility preset (estec_facility: the motor casing below the antennas, the "
      "lightning rod, the parapet's edge, the wall) was set to give the paper's figure with "
      "2.5 mm of receiver noise; another seed or day moves it by a few tenths.";
  Entry noise = paper_range("… of which receiver noise", "2–3 mm (3.8–5.7 deg)", 2.0 * kDegPerMm,
                            3.0 * kDegPerMm, "deg", 2);
  noise.ours = number(ground, {"truth", "phase_noise", "sigma_deg"});
  noise.why = "The scenario's receiver.phase_noise_std_mm sets it.";
  Entry mp = ours_only("… of which multipath", "deg", 2);
  mp.ours = number(ground, {"metrics", "multipath_phase", "sigma_deg"});
  Entry ls = paper_figure("raw attitude error, 1σ; ours: the GPS chain's LS attitude in orbit",
                          "0.20", "deg", 3);
  ls.ours = number(leo, {"metrics", "raw", "sigma_deg"});
  ls.why =
      "The LEO reflectors (preset leo_spacecraft) were set so the GPS chain's LS error meets "
      "the paper's raw error, which its simulations took as given.";
  // a_mp near 1 is judged by 1 − a_mp, the inverse of the correlation time in samples (0.98
  // stands for 0.975–0.985, so 1 − a_mp for 0.015–0.025).
  Entry ea = paper_range("identified generator: 1 − a_mp (per 1 s sample)", "0.02 (a_mp 0.98)",
                         0.015, 0.025, "", 4);
  ea.paper_value = 0.02;
  ea.ours = 1.0 - a;
  Entry eb = paper_figure("identified generator b_mp", "0.044", "deg", 4);
  eb.ours = b;
  const double sigma = b / std::sqrt(1.0 - a * a);
  eb.why =
      "Ours is fitted to the LEO chain's own error, the paper's to ground data with its "
      "frequencies scaled by 14; ours is slower (a_mp " +
      fixed(a, 3) + ", a correlation time of " + fixed(1.0 / (1.0 - a), 0) +
      " s against 50 s), so about the same stationary σ (" + fixed(sigma, 3) +
      " deg, the next row) needs a smaller b.";
  ea.why = eb.why;
  Entry es = paper_figure("… stationary σ = b/√(1 − a²)", "0.22", "deg", 3);
  es.ours = sigma;
  es.why = "It follows a and b, above.";
  Entry ew = ours_only("… white floor of the fit", "deg", 3);
  ew.ours = w["white_noise_std_deg"].as<double>();
  Entry st =
      ours_only("stationarity: largest spread of the 6 h segments' PSD (octave bands)", "dB", 2);
  st.ours = id["stationarity"]["max_octave_band_spread_db"].as<double>();
  t.entries = {phase, noise, mp, ls, ea, eb, es, ew, st};
  t.figures = {
      {"Fig. 2: the differential-phase error over one pass (ground facility)",
       "ground/figures/fig2_differential_phase_error.png"},
      {"Fig. 10: the raw LS attitude error (orbit)", "leo/figures/fig10_raw_attitude_error.png"},
      {"Fig. 11: PSD of consecutive 6 h segments of the raw error",
       "leo/figures/fig11_psd_segments.png"},
      {"Fig. 12: PSD of the raw error and of the fitted generator",
       "leo/figures/fig12_psd_fit.png"}};
  return t;
}

Table lut_table(const std::filesystem::path& out, const std::string& span,
                const std::string& seed) {
  const auto s = read_json(out / "lut" / "summary.json");
  const auto& grid = s["grid"];
  const int prn = grid["prn"].get<int>();
  Table t;
  t.title = "Look-up table (the paper's Fig. 7, its grid study and error budget)";
  t.setting = "gpsatt lut study scenarios/lut_ground.yaml: tables built from " +
              std::to_string(s["survey_days"].get<int>()) +
              (s["survey_days"].get<int>() == 1 ? " day" : " days") +
              " at the known attitude, applied on an independent day (its own seed" +
              (span == "24 h" ? std::string() : ", its first " + span) + "), seed " + seed +
              "; "
              "the grid study for PRN " +
              std::to_string(prn) +
              ", the satellite with the most samples (the paper's: its SV 4).";
  const double before = number(s, {"budget_deg", "before"});
  const double after = number(s, {"budget_deg", "after"});
  Entry b = paper_figure("differential-phase error before, 1σ", "10.8", "deg", 2);
  b.ours = before;
  b.why = "As the ground facility's (the previous table).";
  Entry a = paper_figure("… after, 1 × 1 deg cells", "6.1", "deg", 2);
  a.ours = after;
  const double noise =
      number(read_json(out / "ground" / "summary.json"), {"truth", "phase_noise", "sigma_deg"});
  a.why = "What is left is mostly our receiver noise (" + fixed(noise, 2) +
          " deg of it, 2.5 mm), which a table cannot remove; our facility's field is smoother "
          "cell to cell than the paper's (the adjacent-cell row), so the table itself leaves "
          "less.";
  Entry r = paper_figure("… reduction", "44", "%", 1);
  r.ours = 100.0 * (1.0 - after / before);
  r.why = a.why;
  t.entries = {b, a, r};
  const auto& tables = grid["tables"];
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const double cell = tables[k]["cell_deg"].get<double>();
    // The paper's grid study: 1, 2 and 4 deg cells (a scenario with other cells has none).
    const char* paper_cell = cell == 1.0   ? "5.06"
                             : cell == 2.0 ? "6.09"
                             : cell == 4.0 ? "7.13"
                                           : "";
    const std::string name =
        "one satellite, " + format_double(cell) + " × " + format_double(cell) + " deg cells";
    Entry g = *paper_cell ? paper_figure(name, paper_cell, "deg", 2) : ours_only(name, "deg", 2);
    g.ours = tables[k]["prn_sigma_deg"].get<double>();
    g.why =
        "One satellite's pass over one day: ours is another satellite in another sky, so "
        "only the trend (coarser cells leave more) carries over.";
    t.entries.push_back(g);
  }
  Entry none = paper_figure("one satellite, no compensation", "9.99", "deg", 2);
  none.ours = number(grid, {"none", "prn_sigma_deg"});
  none.why = t.entries.back().why;
  t.entries.push_back(none);
  Entry adj = paper_figure("mean difference between adjacent 1 deg cells", "8.8", "deg", 2);
  adj.ours = tables[0]["mean_adjacent_difference_deg"].get<double>();
  adj.why =
      "Our field is dominated by the motor casing 0.35 m below the antennas, whose fringes "
      "are slow against 1 deg cells; the wall, 7.5 m away with fast fringes, had to be "
      "weak (0.08) for the residual after the table to come down near the receiver noise "
      "as the paper's did. The paper's field, from real reflectors, was rougher cell to "
      "cell.";
  t.entries.push_back(adj);
  Entry b3 = paper_figure("budget: after filtering the white noise", "3.1", "deg", 2);
  b3.ours = number(s, {"budget_deg", "after_white_noise_filtering"});
  b3.why = "Measured here (means of 4 samples of a pass); the paper assumed a factor 2.";
  Entry b4 = paper_figure("budget: from the initial-attitude uncertainty", "4.4", "deg", 2);
  b4.ours = number(s, {"budget_deg", "initial_attitude_uncertainty"});
  b4.why =
      "Measured here, √(σ(table applied at the LS attitude)² − σ(at the known attitude)²); the "
      "paper did not measure it but took half the adjacent-cell difference, which on our "
      "table gives " +
      fixed(number(s, {"budget_deg", "initial_attitude_uncertainty_paper_rule"}), 2) + " deg.";
  Entry b5 = paper_figure("budget: total (quadratic sum of the two above)", "5.4", "deg", 2);
  b5.ours = number(s, {"budget_deg", "total"});
  b5.why = "It follows the two rows above.";
  t.entries.push_back(b3);
  t.entries.push_back(b4);
  t.entries.push_back(b5);
  t.figures = {{"Fig. 7: one satellite's error before and after the table",
                "lut/figures/fig7_lut_before_after.png"},
               {"The table as a sky map", "lut/figures/lut_sky_map.png"},
               {"The error against the cell size", "lut/figures/lut_error_vs_cell.png"}};
  return t;
}

Table filter_table(const std::filesystem::path& out, bool dynamical, std::int64_t runs,
                   const std::string& span, const std::string& seed) {
  const std::string variant = dynamical ? "dynamical" : "kinematic";
  const auto s = read_json(out / variant / "summary.json");
  const auto leo = read_json(out / "leo" / "summary.json");
  Table t;
  t.title = dynamical ? "Kalman filters, dynamical, the assumed inertia 10 % off"
                      : "Kalman filters, kinematic (the paper's Fig. 15)";
  t.setting = "gpsatt mc scenarios/paper_" + variant + ".yaml --runs " + std::to_string(runs) +
              ": the statistical raw attitude (a_mp 0.98, b_mp 0.0345 deg, white 0.10 deg), " +
              span +
              " "
              "a run, the mean with its 95 % interval; one process noise for both filters, set so "
              "the simple filter meets the paper (the \"paper\" protocol). Then the filters of "
              "leo_filters.yaml on the physical GPS chain's LS attitude (seed " +
              seed +
              "): the same "
              "process noise, the generator identified from the chain.";
  Entry raw = paper_figure("raw measurements, 1σ", "0.20", "deg", 4);
  from_campaign(raw, s, "raw.sigma_deg");
  raw.why =
      "Set: the generator (b_mp 0.0345 deg) and the white noise (0.10 deg) are chosen so "
      "the raw error is the paper's.";
  Entry simple = paper_figure("simple KF", dynamical ? "0.12" : "0.16", "deg", 4);
  from_campaign(simple, s, "simple_kf.sigma_deg");
  simple.why =
      "Set: the process noise was chosen (bisection) so that this filter meets the paper in one "
      "24 h run, seed 1; the mean over runs lies lower, one run scattering by a few per cent "
      "between seeds.";
  Entry mp = paper_figure("multipath KF", dynamical ? "0.09" : "0.10", "deg", 4);
  from_campaign(mp, s, "multipath_kf.sigma_deg");
  const auto& ratio = s["ratio_multipath_over_simple"][variant];
  // The paper's ratio from its rounded figures, and the interval their rounding allows.
  const double ps = dynamical ? 0.12 : 0.16, pm = dynamical ? 0.09 : 0.10;
  Entry rt = paper_range("multipath / simple",
                         fixed(pm / ps, 3) + " (" + fixed((pm - 0.005) / (ps + 0.005), 2) + "–" +
                             fixed((pm + 0.005) / (ps - 0.005), 2) + " by the rounding)",
                         (pm - 0.005) / (ps + 0.005), (pm + 0.005) / (ps - 0.005), "", 3);
  rt.paper_value = pm / ps;
  rt.ours = ratio["ratio"].get<double>();
  rt.ci_low = ratio["ci95"][0].get<double>();
  rt.ci_high = ratio["ci95"][1].get<double>();
  const std::string why_ratio =
      dynamical
          ? "The paper does not give its dynamical tuning; we keep one torque process noise for "
            "both filters, set on the simple one. Under best-each tuning (the inertia table "
            "below) the gain is far smaller, so the paper's figure depends on its unstated "
            "tuning."
          : "The paper's generator (a_mp 0.98, b_mp 0.044 deg) alone gives 0.22 deg, above its "
            "raw 0.20, and it does not state its white part; we take white 0.10 deg and b_mp "
            "0.0345 deg so the raw error is 0.20, and with less coloured noise to model the "
            "multipath filter gains less than the paper's.";
  mp.why = why_ratio;
  rt.why = why_ratio;
  t.entries = {raw, simple, mp, rt};
  if (dynamical) {
    // The paper: "the improvement in going from simple to multipath KF was smaller than in the
    // kinematic model case".
    const auto kin = read_json(out / "kinematic" / "summary.json");
    const double gain_kin =
        100.0 * (1.0 - kin["ratio_multipath_over_simple"]["kinematic"]["ratio"].get<double>());
    const double gain_dyn = 100.0 * (1.0 - rt.ours);
    Entry order = ours_only("the multipath KF's gain, dynamical minus kinematic", "points", 1);
    order.paper = "< 0 (25 against 37.5)";
    order.ours = gain_dyn - gain_kin;
    order.agrees_override = gain_dyn < gain_kin;
    order.why = "Reversed here: " + fixed(gain_dyn, 1) + " % dynamical against " +
                fixed(gain_kin, 1) +
                " % kinematic, each under one process noise set so its simple filter meets the "
                "paper. The gain follows the tuning (under best-each it is a few per cent, the "
                "inertia table), and the paper does not give its dynamical tuning.";
    t.entries.push_back(order);
  }
  const std::string s_name = dynamical ? "simple_dyn" : "simple_kin";
  const std::string m_name = dynamical ? "multipath_dyn" : "multipath_kin";
  Entry gs = paper_figure("GPS chain: simple KF", dynamical ? "0.12" : "0.16", "deg", 4);
  gs.ours = number(leo, {"metrics", s_name.c_str(), "sigma_deg"});
  Entry gm = paper_figure("GPS chain: multipath KF", dynamical ? "0.09" : "0.10", "deg", 4);
  gm.ours = number(leo, {"metrics", m_name.c_str(), "sigma_deg"});
  {
    // The filters as the run had them, from its resolved scenario, by name.
    const Scenario leo_run = load_scenario_file((out / "leo" / "scenario.yaml").string()).scenario;
    auto filter = [&](const std::string& name) -> const AttitudeFilterConfig& {
      for (const auto& f : leo_run.estimators)
        if (f.name == name) return f;
      throw std::runtime_error((out / "leo" / "scenario.yaml").string() + ": no estimator '" +
                               name + "'");
    };
    const AttitudeFilterConfig& m = filter(m_name);
    const double to_deg = 180.0 / std::numbers::pi;
    gs.why = gm.why =
        "leo_filters.yaml gives the multipath filter the generator identified from the chain "
        "(a_mp " +
        fixed(m.a_mp, 3) + ", b_mp " + fixed(m.b_mp_rad * to_deg, 4) + " deg, white " +
        fixed(m.measurement_noise_std_rad * to_deg, 4) +
        " deg) and the simple one the whole raw error (" +
        fixed(filter(s_name).measurement_noise_std_rad * to_deg, 3) +
        " deg), with the paper protocol's process noise: the chain's raw error is coloured "
        "otherwise than the statistical one, so the filters do not meet the paper's figures.";
  }
  t.entries.push_back(gs);
  t.entries.push_back(gm);
  if (!dynamical)
    t.figures = {{"Fig. 15: the estimation errors, kinematic case (one run, first 2 h)",
                  "kinematic_run/figures/fig15_estimation_errors.png"}};
  return t;
}

Table snr_table(const std::filesystem::path& out, const std::string& span,
                const std::string& seed) {
  const auto one = read_json(out / "snr_single" / "summary.json");
  const auto fac = read_json(out / "snr_facility" / "summary.json");
  Table t;
  t.title = "SNR compensation (the paper's Fig. 17; automatic regions and causal derivative)";
  t.setting =
      "snr_single_reflector.yaml (one dominant reflector) and snr_facility.yaml (the facility's "
      "reflectors), " +
      span + ", seed " + seed +
      ": the causal Kalman derivative of the differential amplitude, "
      "the automatic R1/R2/R3 regions per satellite, the correction's slopes from the joint "
      "regression of all satellites' LS residuals (one reflector) or per satellite (the "
      "facility), compensation before the LS attitude; "
      "reductions of the multipath part of the differential-phase error (1σ, truth columns).";
  Entry k = paper_range("one reflector: fitted k / (A ω_mp), median in R1",
                        "1 (k = A ω_mp, its theory)", 0.9, 1.1, "", 3);
  k.ours = number(one, {"snr", "k_fit_over_geometry_r1", "median_ratio"});
  k.why = "The regression's slope is biased by the noise of the derivative.";
  Entry r1 = paper_range("one reflector: multipath removed by the causal compensation",
                         "— (not the paper's: our target ≥ 60)", 60.0, 100.0, "%", 1);
  r1.ours = number(one, {"snr", "reduction_percent"});
  r1.why =
      "What is left is mostly where the derivative cannot see the error: low passes whose "
      "fringe stops at culmination (a steady error of up to 30 deg, R2's offset, which is not "
      "subtracted), R3 spans, and the derivative's own noise at high elevation.";
  Entry share = paper_range("facility: share of time in R1", "20–30", 20.0, 30.0, "%", 1);
  share.ours = 100.0 * number(fac, {"snr", "regions", "R1", "share"});
  share.why =
      "One reflector dominates (the motor casing, 0.38) but three weaker ones (the lightning "
      "rod 0.17, the parapet's edge 0.12, the wall 0.08) add fringes of their own, and the "
      "classifier asks for one consistent slope over its whole window; the paper labelled its "
      "plots by eye.";
  Entry s2 = ours_only("facility: share in R2", "%", 1);
  s2.ours = 100.0 * number(fac, {"snr", "regions", "R2", "share"});
  Entry s3 = ours_only("facility: share in R3", "%", 1);
  s3.ours = 100.0 * number(fac, {"snr", "regions", "R3", "share"});
  Entry all =
      paper_range("facility: multipath removed overall",
                  "— (not the paper's: Comp & Axelrad, IEEE TAES 1998, ≈ 47)", 42.0, 52.0, "%", 1);
  all.ours = number(fac, {"snr", "reduction_percent"});
  all.why =
      "Comp & Axelrad fit each reflection's parameters to the SNR through a calibrated "
      "antenna pattern; the paper's technique (ours) scales one derivative, which holds "
      "only where one reflector dominates (R1, the next row), and is left off in R3.";
  Entry in1 = ours_only("facility: multipath removed inside R1", "%", 1);
  in1.ours = number(fac, {"snr", "regions", "R1", "reduction_percent"});
  t.entries = {k, r1, share, s2, s3, all, in1};
  t.figures = {
      {"Fig. 17: the derivative of the differential amplitude over ±k and the multipath error, "
       "the regions marked (the facility)",
       "snr_facility/figures/fig17_snr_derivative.png"},
      {"The same, one dominant reflector", "snr_single/figures/fig17_snr_derivative.png"},
      {"Per satellite before and after (one reflector)",
       "snr_single/figures/snr_per_satellite.png"}};
  return t;
}

Table inertia_table(const std::filesystem::path& out, std::int64_t runs) {
  const CsvTable sweep = read_csv_table(out / "inertia" / "sweep.csv");
  const int c_err = sweep.column("inertia_error_percent"), c_tune = sweep.column("tuning"),
            c_gain = sweep.column("gain"), c_r = sweep.column("ratio_dynamical"),
            c_lo = sweep.column("ratio_dynamical.ci95_low"),
            c_hi = sweep.column("ratio_dynamical.ci95_high");
  struct Point {
    double gain, low, high;
  };
  auto point = [&](double error, const std::string& tuning,
                   const std::string& gain = "time_varying") -> std::optional<Point> {
    for (const auto& row : sweep.rows) {
      if (std::abs(std::stod(row[static_cast<std::size_t>(c_err)]) - error) < 1e-9 &&
          row[static_cast<std::size_t>(c_tune)] == tuning &&
          (c_gain < 0 || row[static_cast<std::size_t>(c_gain)] == gain)) {
        const auto at = [&](int c) { return std::stod(row[static_cast<std::size_t>(c)]); };
        return Point{100.0 * (1.0 - at(c_r)), 100.0 * (1.0 - at(c_hi)), 100.0 * (1.0 - at(c_lo))};
      }
    }
    return std::nullopt;
  };
  Table t;
  t.title = "Inertia mismatch: the multipath filter's gain 1 − multipath/simple, dynamical";
  t.setting = "gpsatt sweep scenarios/inertia_mismatch.yaml --runs " + std::to_string(runs) +
              ": both filters' assumed inertia from −50 % to +50 % of the truth's, under the "
              "paper's tuning (one torque process noise, set at +10 %) and best-each (each "
              "filter's best against the truth at +10 %), held over the sweep; the paper claims "
              "the gain \"unchanged or greater\" as the mismatch grows. The claim rows use the "
              "time-varying Kalman gain; the steady-state rows (one gain from the Riccati "
              "equation, as flight software runs it, from the first epoch) are ours alone. "
              "They are start-up transients: the disturbance sinusoid starts at zero phase, so "
              "its integral leaves the filters' torque model a constant rate offset (d/(J Ω), "
              "0.009 deg/s), which the time-varying filter learns within minutes from its wide "
              "initial rate variance and the steady gain only over its own time constant: "
              "about an hour under the paper's tuning (errors to 1.7 deg; after two hours both "
              "gains give the same estimates), many hours under best-each (1e-8 N m; drifts of "
              "tens of degrees).";
  const auto paper10 = point(10.0, "paper");
  const auto best10 = point(10.0, "best_each");
  for (const char* tuning : {"paper", "best_each"}) {
    const auto at10 = std::string(tuning) == "paper" ? paper10 : best10;
    for (const double error : {-50.0, -20.0, 0.0, 10.0, 20.0, 50.0}) {
      const auto p = point(error, tuning);
      if (!p) continue;
      const std::string label =
          "gain, J' error " + std::string(error > 0 ? "+" : "") + fixed(error, 0) + " %, " +
          (std::string(tuning) == "paper" ? "paper" : "best-each") + " tuning";
      Entry e;
      if (error == 0.0) {
        // No mismatch: the paper's claim is about degraded models, so no claim here.
        e = ours_only(label, "%", 1);
      } else if (error == 10.0) {
        e = paper_range(label, "25 (1 − 0.09/0.12; 17–32 by the rounding)",
                        100.0 * (1.0 - 0.095 / 0.115), 100.0 * (1.0 - 0.085 / 0.125), "%", 1);
        e.paper_value = 25.0;
        e.why = std::string(tuning) == "paper"
                    ? "Our paper-protocol tuning leaves the simple filter more bandwidth than "
                      "the paper's (its dynamical tuning is not given), so the gain is larger."
                    : "Tuned each for itself against the truth, both filters hold a nearly "
                      "constant estimate while the true attitude is quiet, and the coloured "
                      "noise hardly matters: the paper's gain comes from its shared tuning.";
      } else {
        e.quantity = label;
        e.paper = "≥ the +10 % gain";
        e.unit = "%";
        e.decimals = 1;
        // The claim holds where this point's interval reaches the +10 % point's.
        const bool holds = at10.has_value() && p->high >= at10->low;
        e.agrees_override = holds;
        e.why =
            "The claim fails here: the gain at this mismatch is below the +10 % point's, "
            "their intervals apart (with the process noise held in N m, J' also changes the "
            "angular process noise q/J', so mismatch and tuning are not separable).";
      }
      e.ours = p->gain;
      e.ci_low = p->low;
      e.ci_high = p->high;
      t.entries.push_back(e);
    }
  }
  // The same gains with the steady-state Kalman gain: what a flight implementation sees.
  for (const char* tuning : {"paper", "best_each"}) {
    for (const double error : {-50.0, -20.0, 0.0, 10.0, 20.0, 50.0}) {
      const auto p = point(error, tuning, "steady_state");
      if (!p) continue;
      Entry e = ours_only("gain, J' error " + std::string(error > 0 ? "+" : "") + fixed(error, 0) +
                              " %, " + (std::string(tuning) == "paper" ? "paper" : "best-each") +
                              " tuning, steady-state gain",
                          "%", 1);
      e.ours = p->gain;
      e.ci_low = p->low;
      e.ci_high = p->high;
      t.entries.push_back(e);
    }
  }
  t.figures = {{"The ratio multipath/simple against the inertia error (both tunings, both gains)",
                "inertia/sweep_ratio_dynamical.png"},
               {"The simple filter's error", "inertia/sweep_simple_kf.png"},
               {"The multipath filter's error", "inertia/sweep_multipath_kf.png"}};
  return t;
}

// ---- Output ------------------------------------------------------------------------------

std::string ours_text(const Entry& e) {
  std::string s = fixed(e.ours, e.decimals);
  if (!std::isnan(e.ci_low))
    s += " [" + fixed(e.ci_low, e.decimals) + ", " + fixed(e.ci_high, e.decimals) + "]";
  return s;
}

std::string difference_text(const Entry& e) {
  if (!e.has_paper()) return "";
  const double d = e.difference();
  if (std::isnan(e.paper_value) && d == 0.0) return "inside";
  std::string s = (d >= 0 ? "+" : "") + fixed(d, e.decimals);
  if (!std::isnan(e.paper_value) && e.paper_value != 0.0 && e.unit != "%") {
    const double percent = 100.0 * d / e.paper_value;
    s += std::abs(percent) < 0.5
             ? " (0 %)"
             : " (" + std::string(percent > 0 ? "+" : "-") + fixed(std::abs(percent), 0) + " %)";
  }
  return s;
}

std::string label(const Entry& e) {
  return e.unit.empty() ? e.quantity : e.quantity + " (" + e.unit + ")";
}

// A table's rows as shown (quantity, paper, ours, difference, status) and its notes: one per
// distinct reason, where ours differs.
struct Shown {
  std::vector<std::array<std::string, 5>> rows;
  std::vector<std::string> notes;
};

Shown shown(const Table& t) {
  Shown s;
  for (const Entry& e : t.entries) {
    std::string status = e.verdict();
    if ((status == "close" || status == "differs") && !e.why.empty()) {
      if (std::find(s.notes.begin(), s.notes.end(), e.why) == s.notes.end())
        s.notes.push_back(e.why);
      status += ", note " + std::to_string(std::find(s.notes.begin(), s.notes.end(), e.why) -
                                           s.notes.begin() + 1);
    }
    s.rows.push_back({label(e), e.paper, ours_text(e), difference_text(e), status});
  }
  return s;
}

// Width as shown: UTF-8 continuation bytes take no column.
std::size_t shown_width(const std::string& s) {
  std::size_t n = 0;
  for (const unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

std::string text_tables(const std::vector<Table>& tables) {
  std::ostringstream o;
  for (const Table& t : tables) {
    const Shown s = shown(t);
    std::array<std::size_t, 5> width{0, 9, 4, 12, 0};
    for (const auto& r : s.rows)
      for (std::size_t c = 0; c < 5; ++c) width[c] = std::max(width[c], shown_width(r[c]));
    auto line = [&](const std::array<std::string, 5>& r) {
      o << " ";
      for (std::size_t c = 0; c < 5; ++c) {
        o << ' ' << r[c];
        if (c + 1 < 5) o << std::string(width[c] - shown_width(r[c]) + 1, ' ');
      }
      o << "\n";
    };
    o << "\n" << t.title << "\n";
    line({"", "the paper", "ours", "ours − paper", ""});
    for (const auto& r : s.rows) line(r);
    for (std::size_t n = 0; n < s.notes.size(); ++n)
      o << "  note " << n + 1 << ": " << s.notes[n] << "\n";
  }
  return o.str();
}

// How much one run's 1σ error scatters between seeds (std over mean, the filters' and the raw
// error's, both campaigns): what each of the paper's single-run figures carries.
std::pair<double, double> run_scatter_percent(const std::filesystem::path& out) {
  double lo = 1e300, hi = 0.0;
  for (const char* variant : {"kinematic", "dynamical"}) {
    const auto s = read_json(out / variant / "summary.json");
    for (const char* m : {"raw.sigma_deg", "simple_kf.sigma_deg", "multipath_kf.sigma_deg"}) {
      const double r =
          100.0 * s["metrics"][m]["std"].get<double>() / s["metrics"][m]["mean"].get<double>();
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  }
  return {lo, hi};
}

std::string markdown(const std::vector<Table>& tables, const PaperOptions& o, double wall_s) {
  const auto [scatter_lo, scatter_hi] = run_scatter_percent(o.out);
  std::ostringstream m;
  m << "# The paper reproduced\n\n"
    << "Pasetti & Giulicchi, *Experimental results on three multipath compensation techniques "
       "for GPS-based attitude determination*, against gpsatt "
    << GPSATT_VERSION << ": `gpsatt paper --runs " << o.runs
    << (o.duration_s > 0 ? " --duration-s " + format_double(o.duration_s) : std::string())
    << (o.seed.empty() ? std::string() : " --seed " + o.seed) << "`, " << fixed(wall_s, 0)
    << " s wall time.\n\n"
    << "Each table gives the paper's figure, ours and the difference: ours minus the paper's "
       "figure, or, for a range, how far outside it ours lies. Ours **agrees** where it (for a "
       "campaign, its 95 % interval of the mean) reaches the interval the paper's figure stands "
       "for: its rounding, or the range it gives. It is **close** where it reaches that "
       "interval widened by 5 % of the figure: each of the paper's figures is one 24 h run, "
       "and one run scatters between seeds by "
    << fixed(scatter_lo, 1) << " to " << fixed(scatter_hi, 1)
    << " % (1σ) here, from the campaigns. Beyond that it "
       "**differs**. Where it is close or differs, a note says why. A claim (the inertia rows) "
       "agrees where the point's interval reaches the +10 % point's. Every folder named below "
       "is beside this file, with each run's `scenario.yaml` (a campaign's `campaign.json`), "
       "which reproduces it.\n";
  for (const Table& t : tables) {
    const Shown s = shown(t);
    m << "\n## " << t.title << "\n\n"
      << t.setting << "\n\n"
      << "| | the paper | ours | ours − paper | |\n|---|---|---|---|---|\n";
    for (const auto& r : s.rows)
      m << "| " << r[0] << " | " << r[1] << " | " << r[2] << " | " << r[3] << " | " << r[4]
        << " |\n";
    if (!s.notes.empty()) m << "\n";
    for (std::size_t n = 0; n < s.notes.size(); ++n) m << n + 1 << ". " << s.notes[n] << "\n";
    for (const auto& [caption, path] : t.figures)
      m << "\n![" << caption << "](" << path << ")\n\n*" << caption << "* (`" << path << "`)\n";
  }
  return m.str();
}

nlohmann::ordered_json json_tables(const std::vector<Table>& tables, const PaperOptions& o) {
  nlohmann::ordered_json j;
  j["schema"] = "gpsatt.paper.v1";
  j["gpsatt_version"] = GPSATT_VERSION;
  j["runs"] = o.runs;
  j["duration_s"] = o.duration_s > 0 ? nlohmann::ordered_json(o.duration_s) : nullptr;
  auto number_or_null = [](double v) {
    return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
  };
  for (const Table& t : tables) {
    nlohmann::ordered_json jt;
    jt["title"] = t.title;
    for (const Entry& e : t.entries) {
      nlohmann::ordered_json je;
      je["quantity"] = e.quantity;
      je["unit"] = e.unit;
      je["paper"] = e.paper;
      je["paper_interval"] = {number_or_null(e.paper_low), number_or_null(e.paper_high)};
      je["ours"] = e.ours;  // a NaN would be written as null: the test then fails on it
      je["ci95"] = {number_or_null(e.ci_low), number_or_null(e.ci_high)};
      je["verdict"] = e.verdict();
      if (e.verdict() == "close" || e.verdict() == "differs") je["why"] = e.why;
      jt["entries"].push_back(je);
    }
    jt["figures"] = nlohmann::ordered_json::array();
    for (const auto& [caption, path] : t.figures)
      jt["figures"].push_back({{"caption", caption}, {"path", path}});
    j["tables"].push_back(jt);
  }
  return j;
}

}  // namespace

std::string reproduce_paper(const PaperOptions& o) {
  namespace fs = std::filesystem;
  if (o.runs < 2) throw InputError("gpsatt paper: error: --runs must be at least 2");
  // The identification needs two Welch segments of 4096 samples at 1 s, and a margin.
  if (!std::isfinite(o.duration_s) || (o.duration_s != 0.0 && o.duration_s < 10800.0))
    throw InputError(
        "gpsatt paper: error: --duration-s must be at least 10800 (3 h: the "
        "generator's identification needs two Welch segments), or 0 for 24 h");
  if (!o.seed.empty() &&
      (o.seed.size() > 19 || o.seed.find_first_not_of("0123456789") != std::string::npos))
    throw InputError("gpsatt paper: error: --seed must be a whole number, got '" + o.seed + "'");
  for (const char* f : {"ground_facility.yaml", "leo_filters.yaml", "lut_ground.yaml",
                        "paper_kinematic.yaml", "paper_dynamical.yaml", "snr_single_reflector.yaml",
                        "snr_facility.yaml", "inertia_mismatch.yaml"}) {
    if (!fs::exists(o.scenarios / f))
      throw InputError("gpsatt paper: error: " + (o.scenarios / f).string() +
                       " is missing: give the project's scenarios folder with --scenarios");
  }
  prepare_folder(o.out);
  const auto start = std::chrono::steady_clock::now();
  const int threads = o.threads > 0
                          ? o.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> overrides;
  if (o.duration_s > 0) overrides.push_back("duration_s=" + format_double(o.duration_s));
  if (!o.seed.empty()) overrides.push_back("seed=" + o.seed);
  const fs::path& sc = o.scenarios;
  const fs::path& out = o.out;

  // The single runs and the table study, side by side.
  std::vector<Study> studies = {
      {"lut study (lut_ground.yaml)",
       [&] {
         LutCommandOptions l;
         l.scenario_path = (sc / "lut_ground.yaml").string();
         if (o.duration_s > 0) {
           l.overrides = {"lut.survey_days=1"};
           l.apply_duration_s = o.duration_s;
         }
         if (!o.seed.empty()) l.overrides.push_back("seed=" + o.seed);
         l.out_dir = out / "lut";
         lut_study(l);
         report_run(out / "lut");
       }},
      {"ground facility",
       [&] { single_run(sc / "ground_facility.yaml", overrides, out / "ground", false); }},
      {"LEO closed loop with the filters",
       [&] { single_run(sc / "leo_filters.yaml", overrides, out / "leo", true); }},
      {"SNR, facility",
       [&] { single_run(sc / "snr_facility.yaml", overrides, out / "snr_facility", false); }},
      {"SNR, one reflector",
       [&] { single_run(sc / "snr_single_reflector.yaml", overrides, out / "snr_single", false); }},
      {"kinematic filters, one run",
       [&] { single_run(sc / "paper_kinematic.yaml", overrides, out / "kinematic_run", false); }},
  };
  run_studies(studies, threads, o.quiet);

  // The campaigns and the sweep, each on all the threads.
  auto campaign = [&](const std::string& file, const fs::path& folder) {
    CampaignOptions c;
    c.scenario_path = (sc / file).string();
    c.overrides = overrides;
    c.runs = o.runs;
    c.threads = threads;
    c.out = folder;
    c.quiet = true;
    return c;
  };
  // A campaign's own failure message names `gpsatt mc --resume`; here the remedy is a rerun.
  auto run_one = [](const CampaignOptions& c, const char* what) {
    try {
      if (!run_campaign(c).complete)
        throw std::runtime_error(std::string("the ") + what + " did not complete");
    } catch (const InputError&) {
      throw;
    } catch (const OutputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      std::string m = e.what();
      if (const auto cut = m.find("(disk full?)"); cut != std::string::npos)
        m = m.substr(0, cut) + "(disk full?): make room, then run gpsatt paper again";
      throw std::runtime_error(m);
    }
  };
  std::vector<Study> campaigns = {
      {"kinematic campaign",
       [&] { run_one(campaign("paper_kinematic.yaml", out / "kinematic"), "kinematic campaign"); }},
      {"dynamical campaign",
       [&] { run_one(campaign("paper_dynamical.yaml", out / "dynamical"), "dynamical campaign"); }},
      {"inertia-mismatch sweep",
       [&] {
         SweepOptions s;
         s.campaign = campaign("inertia_mismatch.yaml", out / "inertia");
         run_sweep(s);
       }},
  };
  run_studies(campaigns, 1, o.quiet);

  const std::string span =
      o.duration_s > 0 ? format_double(o.duration_s / 3600.0) + " h" : std::string("24 h");
  const std::string seed = o.seed.empty() ? "1" : o.seed;
  const std::vector<Table> tables = {phase_table(out, span, seed),
                                     lut_table(out, span, seed),
                                     filter_table(out, false, o.runs, span, seed),
                                     filter_table(out, true, o.runs, span, seed),
                                     snr_table(out, span, seed),
                                     inertia_table(out, o.runs)};
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_file_atomically(out, "report.md", markdown(tables, o, wall));
  nlohmann::ordered_json timing;
  timing["wall_s"] = wall;
  timing["threads"] = threads;
  for (const auto* list : {&studies, &campaigns})
    for (const Study& s : *list) timing["studies"][s.name] = s.wall_s;
  write_file_atomically(out, "timing.json", timing.dump(2) + "\n");
  write_file_atomically(out, "paper.json", json_tables(tables, o).dump(2) + "\n");
  return "The paper reproduced (gpsatt paper --runs " + std::to_string(o.runs) + ")\n" +
         text_tables(tables) + "\nwrote " + out.string() +
         "/: report.md paper.json timing.json and a folder per study; " + fixed(wall, 0) +
         " s wall time\n";
}

}  // namespace gpsatt
