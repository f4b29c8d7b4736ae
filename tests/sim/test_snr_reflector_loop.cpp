// The SNR technique's reflector model (`snr.method: reflector_model`) in the closed loop: the
// physical multipath moves both antennas' C/N0 with the phases, the software fits its model to
// the C/N0 alone and corrects the phases it predicts. Reduced versions of the 24 h targets.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "run_summary.hpp"

namespace {

using gpsatt::test::summary_of_file;

std::string scenario(const char* name) {
  return std::string(GPSATT_SOURCE_DIR) + "/scenarios/" + name;
}

const std::string kMethod = "receiver.software.snr.method=reflector_model";
const std::string kOff = "receiver.software.snr.enabled=false";

double removed(const nlohmann::ordered_json& s) {
  return s["snr"]["reduction_percent"].get<double>();
}
double raw(const nlohmann::ordered_json& s) {
  return s["metrics"]["raw"]["sigma_deg"].get<double>();
}

}  // namespace

TEST_CASE("reflector model, reduced: one reflector, the facility, LEO") {
  // Seed 1 of each scenario, shortened, with the reflector model, the regions (the scenario as
  // it is) and no compensation. The 20 seeds of each (`gpsatt run scenarios/<s>.yaml --seed N
  // --set duration_s=D --set receiver.software.snr.method=reflector_model`, N = 1 … 20) give
  // the bands, their smallest and largest reduction widened by 3 points (a distribution, not a
  // normal one: one reflector is 83–84 % on the 17 seeds whose first fit publishes at 15 min and
  // 76 % on the 3 whose second does):
  //   one reflector, 6 h: 82.9 % mean, sd 2.8, 76.2 … 84.2 (seed 1: 84.0; regions 67.2);
  //   facility, 6 h: 52.1 %, sd 0.30, 51.45 … 52.54 (seed 1: 52.3; regions 7.1 over 8 h);
  //   LEO, 3 h: 68.4 %, sd 0.07, 68.31 … 68.57 (seed 1: 68.36; regions 24.5).
  // The 24 h figures over 20 seeds (scripts/figures): 90.1, 61.0, 78.9 % against the targets
  // 80, 50, 50.
  struct Expected {
    const char* scenario;
    std::string duration;
    double low, high;  // the 20 seeds' range of the reduction, %, widened by 3 points
    double first_publish_s;
  };
  for (const Expected& x :
       {Expected{"snr_single_reflector.yaml", "duration_s=21600", 73.1, 87.2, 900.0},
        Expected{"snr_facility.yaml", "duration_s=21600", 48.4, 55.6, 1800.0},
        Expected{"snr_leo.yaml", "duration_s=10800", 65.3, 71.6, 900.0}}) {
    const std::vector<std::string> base = {x.duration, "output.timeseries=false",
                                           "output.observations=false"};
    auto with = base;
    with.push_back(kMethod);
    auto off_set = base;
    off_set.push_back(kOff);
    const auto on = summary_of_file(scenario(x.scenario), with);
    const auto regions = summary_of_file(scenario(x.scenario), base);
    const auto off = summary_of_file(scenario(x.scenario), off_set);
    const auto& m = on["snr"]["reflector_model"];
    INFO(x.scenario << ": removed " << removed(on) << " % (regions " << removed(regions)
                    << " %), LS attitude " << raw(off) << " -> " << raw(on) << " deg (regions "
                    << raw(regions) << "), modelled " << m["modelled_share"] << ", abstained "
                    << m["abstained_share"]);
    CHECK(removed(on) > x.low);
    CHECK(removed(on) < x.high);
    // The same observations before; the reflector model well beyond the regions, and the LS
    // attitude better than with either.
    CHECK(on["metrics"]["multipath_phase"]["rms_deg"] ==
          off["metrics"]["multipath_phase"]["rms_deg"]);
    CHECK(removed(on) > removed(regions) + 15.0);
    CHECK(raw(on) < raw(regions));
    CHECK(raw(on) < 0.9 * raw(off));
    // The first published fit (measured: at the first or second scheduled fit on seed 1), and
    // few abstentions where the model holds (measured 1.7, 2.8, 1.1 %).
    double first = -1.0;
    for (const auto& f : m["fits"]) {
      if (f["published"].get<bool>()) {
        first = f["t_s"].get<double>();
        break;
      }
    }
    CHECK(first == x.first_publish_s);
    CHECK(m["abstained_share"].get<double>() < 0.05);
    CHECK(m["modelled_share"].get<double>() > 0.9);
    // The short pass: each pass's first 10 min, after the first published fit (measured on seed
    // 1: 86, 39, 73 %), at least 30 % removed.
    CHECK(m["first_10_min_after_rise"]["observations"].get<double>() > 1000);
    CHECK(m["first_10_min_after_rise"]["reduction_percent"].get<double>() > 30.0);
  }
}

TEST_CASE("reflector model: where the C/N0 shows no reflector it can model, it corrects nothing") {
  // The facility's geometry, 6 h, seed 1, with one reflector the model cannot hold (a point
  // 19 m away, beyond its ±3 m search: fringes of a minute; measured 7.3 deg of multipath) and
  // with the paper's first-order generator on the phase alone (no C/N0 signature at all): no
  // model is published, no phase corrected, the LS attitude is the one without compensation to
  // the last bit.
  for (const std::string& multipath :
       {std::string("multipath=[{type: point, frame: site, position_m: [12, -15, 3], "
                    "coefficient: 0.2}]"),
        std::string("multipath=[{type: phase_ar1, a_mp: 0.98, b_mp_deg: 2}]")}) {
    INFO(multipath);
    const std::vector<std::string> base = {"duration_s=21600", "output.timeseries=false",
                                           "output.observations=false", multipath};
    auto with = base;
    with.push_back(kMethod);
    auto off_set = base;
    off_set.push_back(kOff);
    const auto on = summary_of_file(scenario("snr_facility.yaml"), with);
    const auto off = summary_of_file(scenario("snr_facility.yaml"), off_set);
    CHECK(on["metrics"]["multipath_phase"]["rms_deg"].get<double>() > 5.0);
    CHECK(on["snr"]["corrected_observations"].get<double>() == 0);
    CHECK(removed(on) == 0.0);
    CHECK(raw(on) == raw(off));
    for (const auto& f : on["snr"]["reflector_model"]["fits"])
      CHECK_FALSE(f["published"].get<bool>());
  }
}

TEST_CASE("reflector model: C/N0 in 1 dB steps, a gain pattern 1 dB off") {
  // The facility, 8 h, seed 1: nominal 53.9 % removed; measured 53.6 % with C/N0 in 1 dB steps
  // (the receiver's, against 0.25), 53.7 / 53.9 % with the software's roll-off at 9 / 11 dB
  // (the truth's 10). Each within 6 points of the nominal, none worse than uncompensated.
  const std::vector<std::string> base = {"duration_s=28800", "output.timeseries=false",
                                         "output.observations=false", kMethod};
  const double nominal = removed(summary_of_file(scenario("snr_facility.yaml"), base));
  for (const std::string& change :
       {std::string("receiver.cn0_resolution_db=1"),
        std::string("receiver.software.snr.reflector.gain_roll_off_db=9"),
        std::string("receiver.software.snr.reflector.gain_roll_off_db=11")}) {
    auto set = base;
    set.push_back(change);
    const double r = removed(summary_of_file(scenario("snr_facility.yaml"), set));
    INFO(change << ": " << r << " % against " << nominal);
    CHECK(std::abs(r - nominal) < 6.0);
    CHECK(r > 40.0);
  }
}

TEST_CASE("reflector model: C/N0 jumps (the receiver's estimator) never make the phase worse") {
  // The facility, 8 h, seed 1, the reported C/N0 stepping (receiver.cn0_jump_probability, a
  // normal step of cn0_jump_std_db kept for the pass, each antenna on its own; no truth of it
  // reaches the software). Measured: with a 2 dB step every 6 h of a satellite's track at
  // each antenna 25.0 % of the multipath removed (53.9 % without steps), 11.9 % of the
  // observations abstained; every 2 h the model published at 30 min is retracted at 1 h and
  // none passes the held-out gate after it: 0.1 % removed, the LS attitude 0.1748 against
  // 0.1744 deg without compensation; 1 dB every 2 h: retracted at 2 h, 4.0 % (0.1746 deg).
  // Over seeds 1 … 20 the three remove 19.7 % (0.0 … 50.9), 2.3 % (−0.46 … 13.8) and 20.3 %
  // (0.5 … 44.3): what a seed's jumps leave depends on the passes they fall in (seed 1's first
  // case was 50.9 % with the search, simplex and fits on 1000, 2000 and 4000 samples, at the top
  // of its 20 seeds' −0.9 … 51.1). Each case is held to the promise, a margin of 1 point and the
  // LS attitude at most 1 % worse; the first, seed 1's, also to a floor 10 points below it, 15 %.
  const std::vector<std::string> base = {"duration_s=28800", "output.timeseries=false",
                                         "output.observations=false"};
  auto off_set = base;
  off_set.push_back(kOff);
  const double raw_off = raw(summary_of_file(scenario("snr_facility.yaml"), off_set));
  struct Case {
    std::string probability, size;
    double at_least;  // % removed
  };
  for (const Case& c :
       {Case{"0.0000463", "2", 15.0}, Case{"0.000139", "2", -1.0}, Case{"0.000139", "1", -1.0}}) {
    auto set = base;
    set.push_back(kMethod);
    set.push_back("receiver.cn0_jump_probability=" + c.probability);
    set.push_back("receiver.cn0_jump_std_db=" + c.size);
    const auto on = summary_of_file(scenario("snr_facility.yaml"), set);
    INFO("jumps " << c.probability << " per epoch, " << c.size << " dB: removed " << removed(on)
                  << " %, LS attitude " << raw(on) << " against " << raw_off << " deg");
    CHECK(removed(on) > c.at_least);
    CHECK(raw(on) < 1.01 * raw_off);
  }
}
