#include "sim/studies/paper_tables.hpp"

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

namespace gpsatt::paper {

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
  t.title =
      "SNR compensation (the paper's Fig. 17; automatic regions and causal derivative; the "
      "reflector model beside them)";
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
  // The reflector model on the same scenarios (`snr.method: reflector_model`).
  const auto one_rm = read_json(out / "snr_single_reflector_model" / "summary.json");
  const auto fac_rm = read_json(out / "snr_facility_reflector" / "summary.json");
  Entry rm1 = paper_range("one reflector: multipath removed, reflector model",
                          "— (not the paper's: our target ≥ 80)", 80.0, 100.0, "%", 1);
  rm1.ours = number(one_rm, {"snr", "reduction_percent"});
  rm1.why =
      "The model is fitted blind from the start: until its first published fit (15 or 30 min) it "
      "corrects nothing, and each pass's gate opens only as its C/N0 bears the model out.";
  Entry rmf =
      paper_range("facility: multipath removed, reflector model",
                  "— (not the paper's: Comp & Axelrad ≈ 47; our target ≥ 50)", 50.0, 100.0, "%", 1);
  rmf.ours = number(fac_rm, {"snr", "reduction_percent"});
  rmf.why =
      "It finds the lightning rod and the parapet's edge (points within its search's ±3 m); "
      "the wall, 7.5 m away, and the motor casing's finite plate (seen by one antenna at a "
      "time) are left.";
  Entry rmr = ours_only("facility: raw LS attitude error, regions / reflector model", "deg", 3);
  rmr.ours = number(fac_rm, {"metrics", "raw", "sigma_deg"});
  char regions_raw[32];
  std::snprintf(regions_raw, sizeof regions_raw, "%.3f",
                number(fac, {"metrics", "raw", "sigma_deg"}));
  rmr.why =
      std::string("Against ") + regions_raw + " deg with the regions (the same observations).";
  t.entries = {k, r1, share, s2, s3, all, in1, rm1, rmf, rmr};
  t.figures = {
      {"Fig. 17: the derivative of the differential amplitude over ±k and the multipath error, "
       "the regions marked (the facility)",
       "snr_facility/figures/fig17_snr_derivative.png"},
      {"The same, one dominant reflector", "snr_single/figures/fig17_snr_derivative.png"},
      {"Per satellite before and after (one reflector)",
       "snr_single/figures/snr_per_satellite.png"},
      {"Reflector model, facility: one pass's C/N0 deviation and the fitted reflections",
       "snr_facility_reflector/figures/snr_reflector_model.png"},
      {"Reflector model, facility: the multipath error before and after (same pass)",
       "snr_facility_reflector/figures/snr_reflector_phase.png"},
      {"Reflector model, facility: share of the multipath removed over the sky",
       "snr_facility_reflector/figures/snr_reflector_sky.png"}};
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

}  // namespace gpsatt::paper
