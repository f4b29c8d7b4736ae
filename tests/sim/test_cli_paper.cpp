// gpsatt paper, reduced (3 h runs, 3 runs a campaign, a 1-day table survey): every table entry
// present and finite, every figure a valid PNG, the entries the numbers of the studies' own
// files, and the output folder's rules.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_sandbox.hpp"

using Catch::Matchers::Contains;
using gpsatt::test::Sandbox;
using gpsatt::test::slurp;
namespace fs = std::filesystem;

namespace {

// A PNG: the signature, an IHDR chunk first (13 bytes, width and height > 0), IEND last.
// (From the PNG specification, ISO/IEC 15948, sections 5.2 and 11.2.)
bool valid_png(const fs::path& p, std::string* why) {
  const std::string b = slurp(p);
  auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]));
  };
  if (b.size() < 8 + 25 + 12) return *why = "too short", false;
  if (b.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) return *why = "signature", false;
  if (be32(8) != 13 || b.compare(12, 4, "IHDR") != 0) return *why = "no IHDR first", false;
  if (be32(16) == 0 || be32(20) == 0) return *why = "zero size", false;
  const std::string iend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  if (b.compare(b.size() - 12, 12, iend) != 0) return *why = "no IEND last", false;
  return true;
}

// One entry of paper.json's tables held against a band: mean ± 4 sd of the entry over seeds
// (an exact figure, sd 0, to 1e-5 relative), and, where every seed gave the same verdict,
// that verdict.
struct Band {
  std::size_t table;
  const char* quantity;  // the entry's quantity, or its start
  double mean;
  double sd;
  const char* verdict;  // "" where the seeds disagree (or the paper gives nothing)
};

const nlohmann::json& paper_entry(const nlohmann::json& paper, std::size_t table,
                                  const std::string& starts) {
  for (const auto& e : paper["tables"][table]["entries"])
    if (e["quantity"].get<std::string>().rfind(starts, 0) == 0) return e;
  throw std::runtime_error("no entry '" + starts + "' in table " + std::to_string(table));
}

void check_bands(const nlohmann::json& paper, const std::vector<Band>& bands) {
  for (const Band& b : bands) {
    const auto& e = paper_entry(paper, b.table, b.quantity);
    const double ours = e["ours"].get<double>();
    // An exact figure (sd 0) to the 6 digits its mean is written with.
    const double half_width = b.sd > 0.0 ? 4.0 * b.sd : 1e-5 * std::abs(b.mean);
    INFO("table " << b.table << ", " << b.quantity << ": " << ours << " against " << b.mean << " ± "
                  << half_width << ", verdict " << e["verdict"]);
    CHECK(std::abs(ours - b.mean) <= half_width);
    if (*b.verdict != '\0') CHECK(e["verdict"].get<std::string>() == b.verdict);
  }
}
}  // namespace

TEST_CASE("gpsatt paper, reduced: every table entry finite, every figure a PNG") {
  Sandbox box;
  const fs::path out = box.path("paper");
  const auto r =
      box.gpsatt("paper --out " + out.string() + " --runs 3 --duration-s 10800 --threads 2 -q");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json paper = nlohmann::json::parse(slurp(out / "paper.json"));
  const std::string report = slurp(out / "report.md");
  CHECK(paper["schema"] == "gpsatt.paper.v1");
  CHECK(paper["runs"] == 3);

  // The six tables, each entry with a finite figure of ours; where the paper gives one, an
  // interval; where ours differs, a reason. Every entry is in the printed tables and report.
  REQUIRE(paper["tables"].size() == 6);
  std::size_t entries = 0, figures = 0;
  std::set<std::string> pngs;
  for (const auto& t : paper["tables"]) {
    INFO(t["title"].get<std::string>());
    CHECK_THAT(report, Contains("## " + t["title"].get<std::string>()));
    CHECK_THAT(r.out, Contains(t["title"].get<std::string>()));
    REQUIRE(t["entries"].size() >= 4);
    for (const auto& e : t["entries"]) {
      const std::string q = e["quantity"].get<std::string>();
      INFO(q);
      ++entries;
      REQUIRE(e["ours"].is_number());  // a NaN or an infinity is written as null
      CHECK_THAT(report, Contains("| " + q));
      CHECK_THAT(r.out, Contains(q));
      if (!e["ci95"][0].is_null()) {
        CHECK(e["ci95"][0].get<double>() <= e["ours"].get<double>());
        CHECK(e["ours"].get<double>() <= e["ci95"][1].get<double>());
      }
      if (!e["paper_interval"][0].is_null())
        CHECK(e["paper_interval"][0].get<double>() <= e["paper_interval"][1].get<double>());
      const std::string verdict = e["verdict"].get<std::string>();
      CHECK((verdict == "agrees" || verdict == "close" || verdict == "differs" ||
             (verdict.empty() && e["paper_interval"][0].is_null())));
      if (verdict == "close" || verdict == "differs") {
        REQUIRE(e.contains("why"));
        CHECK_FALSE(e["why"].get<std::string>().empty());
      }
    }
    REQUIRE(t["figures"].is_array());
    for (const auto& f : t["figures"]) {
      ++figures;
      pngs.insert(f["path"].get<std::string>());
    }
  }
  CHECK(entries >= 50);
  // The paper's Figs. 2, 7, 10, 11, 12, 15 and 17 and the sweep's, each a valid PNG, each in
  // the report.
  for (const char* needed :
       {"fig2_", "fig7_", "fig10_", "fig11_", "fig12_", "fig15_", "fig17_", "sweep_ratio"}) {
    INFO(needed);
    CHECK(std::any_of(pngs.begin(), pngs.end(),
                      [&](const std::string& p) { return p.find(needed) != std::string::npos; }));
  }
  CHECK(figures == pngs.size());
  for (const auto& p : pngs) {
    INFO(p);
    std::string why;
    REQUIRE(fs::exists(out / p));
    CHECK(valid_png(out / p, &why));
    INFO(why);
    CHECK_THAT(report, Contains("](" + p + ")"));
  }
  // and every image the report shows is one of them.
  const std::regex image(R"(!\[[^\]]*\]\(([^)]+)\))");
  for (auto m = std::sregex_iterator(report.begin(), report.end(), image);
       m != std::sregex_iterator(); ++m)
    CHECK(pngs.count((*m)[1].str()) == 1);

  // The entries are the studies' own numbers (the files beside the report), one per table.
  auto entry = [&](std::size_t table, const std::string& starts) {
    return paper_entry(paper, table, starts)["ours"].get<double>();
  };
  const auto json = [&](const std::string& file) {
    return nlohmann::json::parse(slurp(out / file));
  };
  const auto ground = json("ground/summary.json");
  const auto kinematic = json("kinematic/summary.json");
  const auto dynamical = json("dynamical/summary.json");
  CHECK(entry(0, "differential-phase error") ==
        ground["metrics"]["phase"]["sigma_deg"].get<double>());
  CHECK(entry(0, "raw attitude error") ==
        json("leo/summary.json")["metrics"]["raw"]["sigma_deg"].get<double>());
  CHECK(entry(1, "… after") == json("lut/summary.json")["budget_deg"]["after"].get<double>());
  CHECK(entry(2, "multipath KF") ==
        kinematic["metrics"]["multipath_kf.sigma_deg"]["mean"].get<double>());
  CHECK(entry(3, "multipath / simple") ==
        dynamical["ratio_multipath_over_simple"]["dynamical"]["ratio"].get<double>());
  CHECK(entry(4, "facility: share of time in R1") ==
        100.0 * json("snr_facility/summary.json")["snr"]["regions"]["R1"]["share"].get<double>());
  {  // the +10 % gain under the paper's tuning, time-varying gain, from sweep.csv's ratio
    std::ifstream sweep(out / "inertia" / "sweep.csv");
    std::string line, header;
    std::getline(sweep, header);
    std::size_t column = 0;
    for (std::size_t at = 0, c = 0; at != std::string::npos; at = header.find(',', at + 1), ++c)
      if (header.compare(at == 0 ? 0 : at + 1, 16, "ratio_dynamical,") == 0) column = c;
    REQUIRE(column > 0);
    double ratio = -1.0;
    while (std::getline(sweep, line)) {
      std::vector<std::string> f;
      std::stringstream row(line);
      for (std::string x; std::getline(row, x, ',');) f.push_back(x);
      // Columns: point, inertia_error_percent, tuning, gain (time_varying, steady_state).
      if (f[1] == "10" && f[2] == "paper" && f[3] == "time_varying") ratio = std::stod(f[column]);
    }
    REQUIRE(ratio > 0.0);
    CHECK(entry(5, "gain, J' error +10 %, paper") == Approx(100.0 * (1.0 - ratio)).epsilon(1e-12));
  }
  CHECK(kinematic["runs"] == 3);
  CHECK(ground["duration_s"].get<double>() == 10800.0);

  // The headline figures and their verdicts. Bands: each entry's mean ± 4 sd over 20 seeds of
  // this very reduced run (tests/reference/paper_bands.sh 20, whose output gives the numbers
  // below: mean, sd). A verdict is asserted where all 20 seeds gave it. At 3 h some verdicts
  // are not the 24 h ones (the inertia claim holds at −20 and −50 % here); the slow label
  // checks those at full length.
  check_bands(paper, {
                         {0, "differential-phase error, ground facility", 10.987, 0.0209, "close"},
                         {0, "… of which receiver noise", 4.73268, 0.0153, "agrees"},
                         {0, "… of which multipath", 9.88098, 0.0, ""},  // geometry alone
                         {0, "raw attitude error", 0.211384, 0.000632, "close"},
                         {1, "differential-phase error before", 11.3109, 0.0119, "close"},
                         {1, "… after, 1 × 1 deg cells", 5.52658, 0.0135, "differs"},
                         {1, "… reduction", 51.1394, 0.106, "differs"},
                         {2, "raw measurements", 0.19909, 0.00348, "agrees"},
                         {2, "simple KF", 0.154036, 0.00399, "agrees"},
                         {2, "multipath KF", 0.107774, 0.00385, ""},
                         {2, "multipath / simple", 0.699562, 0.0123, ""},
                         {2, "GPS chain: simple KF", 0.177699, 0.00073, "differs"},
                         {2, "GPS chain: multipath KF", 0.102191, 0.00145, ""},
                         {3, "simple KF", 0.112861, 0.00633, ""},
                         {3, "multipath KF", 0.0753739, 0.0057, ""},
                         {3, "multipath / simple", 0.667567, 0.0285, "agrees"},
                         {3, "GPS chain: simple KF", 0.118771, 0.00126, "agrees"},
                         {3, "GPS chain: multipath KF", 0.0780993, 0.00158, ""},
                         {4, "one reflector: fitted k", 1.06196, 0.0243, "agrees"},
                         {4, "one reflector: multipath removed", 62.9719, 0.612, "agrees"},
                         {4, "facility: share of time in R1", 12.1137, 0.603, "differs"},
                         {4, "facility: multipath removed overall", 7.53252, 0.612, "differs"},
                         {5, "gain, J' error -50 %, paper tuning", 30.5163, 2.04, "agrees"},
                         {5, "gain, J' error +10 %, paper tuning", 33.2433, 2.85, "agrees"},
                         {5, "gain, J' error +50 %, paper tuning", 33.0226, 3.12, "agrees"},
                         {5, "gain, J' error +10 %, best-each tuning", 4.76672, 3.53, ""},
                         {5, "gain, J' error +10 %, best-each tuning, steady", -97.198, 0.532, ""},
                     });

  // A folder with other files is refused before any work; a run too short for the
  // identification too.
  fs::create_directories(box.path("other"));
  const auto other = box.write("other/notes.txt", "mine");
  const auto refused = box.gpsatt("paper --out " + box.path("other").string() + " --runs 3");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Contains("holds other files"));
  CHECK(slurp(other) == "mine");
  CHECK(box.gpsatt("paper --out " + box.path("short").string() + " --duration-s 600").exit_code ==
        2);
  // A bad --seed is refused before the earlier reproduction is touched.
  const auto bad_seed = box.gpsatt("paper --out " + out.string() + " --seed abc");
  CHECK(bad_seed.exit_code == 2);
  CHECK_THAT(bad_seed.err, Contains("--seed must be a whole number"));
  CHECK(fs::exists(out / "paper.json"));
  CHECK_FALSE(fs::exists(box.path("short")));

  // An earlier reproduction is replaced: its study folders go, anything else stays. (Scenarios
  // that do not parse stop the new one at its first study, after the folder was prepared.)
  fs::create_directories(box.path("broken"));
  for (const char* f : {"ground_facility.yaml", "leo_filters.yaml", "lut_ground.yaml",
                        "paper_kinematic.yaml", "paper_dynamical.yaml", "snr_single_reflector.yaml",
                        "snr_facility.yaml", "inertia_mismatch.yaml"})
    box.write(std::string("broken/") + f, "name: [\n");
  box.write("paper/mine.txt", "kept");
  const auto again = box.gpsatt("paper --out " + out.string() + " --scenarios " +
                                box.path("broken").string() + " --threads 1 -q");
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("YAML syntax"));
  for (const char* gone :
       {"ground", "leo", "lut", "kinematic", "inertia", "report.md", "paper.json"})
    CHECK_FALSE(fs::exists(out / gone));
  CHECK(slurp(out / "mine.txt") == "kept");
  CHECK(fs::exists(out / ".gpsatt-paper"));
}

TEST_CASE("gpsatt paper at full length: the README's headline figures in their bands", "[.slow]") {
  // The slow label (scripts/test --full, 1–1.5 min on two cores): gpsatt paper --runs 20
  // at the scenarios' own 24 h. Bands: mean ± 4 sd over 10 seeds of this very command
  // (tests/reference/paper_bands.sh 10 DIR full); verdicts where all 10 seeds agree. The
  // README's headline comes from --runs 200, whose narrower intervals make the −20 % inertia
  // claim fail; at 20 runs it holds.
  Sandbox box;
  const fs::path out = box.path("paper");
  const auto r = box.gpsatt("paper --out " + out.string() + " --runs 20 --threads 2 -q");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json paper = nlohmann::json::parse(slurp(out / "paper.json"));
  check_bands(paper,
              {
                  {0, "differential-phase error, ground facility", 10.8882, 0.00572, "close"},
                  {0, "… of which receiver noise", 4.72646, 0.00446, "agrees"},
                  {0, "… of which multipath", 9.80244, 0.0, ""},
                  {0, "raw attitude error", 0.205118, 0.000301, ""},
                  {0, "identified generator: 1 − a_mp", 0.0122091, 0.000192, "differs"},
                  {0, "identified generator b_mp", 0.0366041, 0.000389, "differs"},
                  {1, "differential-phase error before", 10.8973, 0.0069, "close"},
                  {1, "… after, 1 × 1 deg cells", 5.35915, 0.00458, "differs"},
                  {1, "… reduction", 50.8214, 0.0437, "differs"},
                  {2, "raw measurements", 0.200277, 0.000598, "agrees"},
                  {2, "simple KF", 0.155653, 0.000723, "agrees"},
                  {2, "multipath KF", 0.109925, 0.000724, "close"},
                  {2, "multipath / simple", 0.706212, 0.0025, "close"},
                  {2, "GPS chain: simple KF", 0.171089, 0.000258, "close"},
                  {2, "GPS chain: multipath KF", 0.094911, 0.000224, ""},
                  {3, "simple KF", 0.112802, 0.00117, ""},
                  {3, "multipath KF", 0.0728713, 0.00127, "differs"},
                  {3, "multipath / simple", 0.646, 0.00819, ""},
                  {3, "the multipath KF's gain, dynamical minus", 6.02124, 0.684, "differs"},
                  {3, "GPS chain: simple KF", 0.101373, 0.000397, "differs"},
                  {3, "GPS chain: multipath KF", 0.060016, 0.00035, "differs"},
                  {4, "one reflector: fitted k", 1.07152, 0.0, "agrees"},
                  {4, "one reflector: multipath removed", 60.9941, 0.141, "agrees"},
                  {4, "facility: share of time in R1", 15.0995, 0.167, "differs"},
                  {4, "facility: multipath removed overall", 8.04349, 0.092, "differs"},
                  {5, "gain, J' error -50 %, paper tuning", 31.3689, 0.57, "differs"},
                  {5, "gain, J' error -20 %, paper tuning", 34.1774, 0.721, "agrees"},
                  {5, "gain, J' error +20 %, paper tuning", 35.6507, 0.844, "agrees"},
                  {5, "gain, J' error +50 %, paper tuning", 36.152, 0.899, "agrees"},
                  {5, "gain, J' error +10 %, best-each tuning", 6.58696, 1.07, "differs"},
              });
}
