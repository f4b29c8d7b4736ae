#include "sim/campaign/final_files.hpp"

#include <array>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"
#include "sim/io/yaml_reader.hpp"

namespace gpsatt::campaign {
namespace {

std::string number_text(const Json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  return format_double(v.get<double>());
}

Json statistics_json(const SampleStatistics& s) {
  Json j;
  j["n"] = s.n;
  for (const auto& [k, v] : {std::pair{"mean", s.mean},
                             {"std", s.std},
                             {"min", s.min},
                             {"max", s.max},
                             {"p5", s.p5},
                             {"p50", s.p50},
                             {"p95", s.p95}})
    j[k] = v;
  j["ci95_mean"] = {s.ci95_low, s.ci95_high};
  return j;
}

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// runs.csv, summary.json and failures.csv from a complete journal, sorted by run index: read
// twice, a line at a time (the metrics' names, then the rows); what is kept is each metric's
// values for the percentiles, 8 bytes a run and metric.
std::string write_final_files(const Definition& d, const Journal& journal,
                              const std::filesystem::path& folder) {
  const std::vector<std::int64_t> order = journal.runs();
  std::vector<std::string> columns;  // the metrics, in order of first appearance by run
  std::set<std::string> seen;
  std::map<std::string, std::string> types;
  for (const std::int64_t i : order) {
    const Json line = journal.line(i);
    if (line["status"] != "ok") continue;
    for (const auto& [k, v] : line["metrics"].items())
      if (seen.insert(k).second) columns.push_back(k);
    for (const auto& [name, t] : line["types"].items()) types[name] = t.get<std::string>();
  }
  // The ratios' pairs, per variant with one filter of each.
  std::vector<std::array<std::string, 3>> pairs;  // variant, multipath, simple
  for (const char* variant : {"kinematic", "dynamical"}) {
    std::vector<std::string> simple, multipath;
    for (const auto& [name, t] : types) {
      if (t == std::string("simple_") + variant) simple.push_back(name);
      if (t == std::string("multipath_") + variant) multipath.push_back(name);
    }
    if (simple.size() == 1 && multipath.size() == 1)
      pairs.push_back({variant, multipath[0], simple[0]});
  }
  std::vector<std::array<std::vector<double>, 2>> paired(pairs.size());

  OutputFile csv_file(folder, "runs.csv");
  std::string csv = "run,seed,status";
  for (const Dispersion& x : d.dispersions) {
    csv += ',';
    csv += csv_field(x.path);
  }
  for (const auto& c : columns) {
    csv += ',';
    csv += csv_field(c);
  }
  csv += "\n";
  std::string failures = "run,seed,error\n";
  std::map<std::string, std::vector<double>> values;
  Json failure_list = Json::array();
  for (const std::int64_t i : order) {
    const Json line = journal.line(i);
    const bool ok = line["status"] == "ok";
    csv += std::to_string(i) + "," + std::to_string(d.seed) + "," + (ok ? "ok" : "failed");
    for (const Dispersion& x : d.dispersions) {
      const auto& drawn = line["drawn"];
      csv += ',';
      if (drawn.contains(x.path)) csv += csv_field(drawn[x.path].get<std::string>());
    }
    for (const auto& c : columns) {
      csv += ",";
      if (ok && line["metrics"].contains(c) && line["metrics"][c].is_number()) {
        csv += number_text(line["metrics"][c]);
        values[c].push_back(line["metrics"][c].get<double>());
      }
    }
    csv += "\n";
    csv_file.write(csv);
    csv.clear();
    if (ok) {
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        for (std::size_t f = 0; f < 2; ++f) {
          const std::string metric = pairs[p][f + 1] + ".sigma_deg";
          if (!line["metrics"].contains(metric))
            throw InputError(journal.place(i) + ": error: run " + std::to_string(i) + " has no " +
                             metric + ", which other runs of the campaign have");
          paired[p][f].push_back(line["metrics"][metric].get<double>());
        }
      }
    } else {
      failures += std::to_string(i) + "," + std::to_string(d.seed) + "," +
                  csv_field(line["error"].get<std::string>()) + "\n";
      failure_list.push_back({{"run", i}, {"seed", d.seed}, {"error", line["error"]}});
    }
  }
  Json summary;
  summary["schema"] = "gpsatt.campaign_summary.v1";
  summary["gpsatt_version"] = GPSATT_VERSION;
  summary["scenario"] = d.name;
  summary["seed"] = d.seed;
  summary["runs"] = d.runs;
  summary["succeeded"] = d.runs - static_cast<std::int64_t>(failure_list.size());
  summary["failed"] = failure_list.size();
  Json dispersions = Json::array();
  for (const Dispersion& x : d.dispersions)
    dispersions.push_back({{"key", x.path}, {"distribution", x.describe()}});
  summary["dispersions"] = dispersions;
  Json metrics = Json::object();
  for (const auto& c : columns) metrics[c] = statistics_json(sample_statistics(values[c]));
  summary["metrics"] = metrics;
  // The multipath filter over the simple one, per variant, where a run has one of each.
  Json ratios = Json::object();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const RatioEstimate r = ratio_of_means(paired[p][0], paired[p][1]);
    ratios[pairs[p][0]] = {{"multipath", pairs[p][1]}, {"simple", pairs[p][2]},
                           {"metric", "sigma_deg"},    {"n", r.n},
                           {"ratio", r.ratio},         {"ci95", {r.ci95_low, r.ci95_high}}};
  }
  summary["ratio_multipath_over_simple"] = ratios;
  summary["failures"] = failure_list;
  csv_file.commit();
  write_file_atomically(folder, "failures.csv", failures);
  write_file_atomically(folder, "summary.json", summary.dump(2) + "\n");

  // The table printed: per metric the mean with its interval, and the ratios.
  std::ostringstream out;
  char row[512];
  std::snprintf(row, sizeof row, "campaign '%s', master seed %llu: %lld runs, %lld failed\n",
                d.name.c_str(), static_cast<unsigned long long>(d.seed),
                static_cast<long long>(d.runs), static_cast<long long>(failure_list.size()));
  out << row;
  std::snprintf(row, sizeof row, "  %-34s %12s %25s %12s %12s\n", "metric", "mean",
                "95 % interval of the mean", "std", "p95");
  out << row;
  for (const auto& c : columns) {
    if (!c.ends_with(".sigma_deg") && !c.starts_with("snr.") && !c.starts_with("gps.avail"))
      continue;
    const SampleStatistics s = sample_statistics(values[c]);
    std::snprintf(row, sizeof row, "  %-34s %12.6g   [%10.6g, %10.6g] %12.4g %12.6g\n", c.c_str(),
                  s.mean, s.ci95_low, s.ci95_high, s.std, s.p95);
    out << row;
  }
  for (const auto& [variant, r] : ratios.items()) {
    std::snprintf(row, sizeof row, "  ratio %s / %s (%s): %.4f [%.4f, %.4f]\n",
                  r["multipath"].get<std::string>().c_str(), r["simple"].get<std::string>().c_str(),
                  variant.c_str(), r["ratio"].get<double>(), r["ci95"][0].get<double>(),
                  r["ci95"][1].get<double>());
    out << row;
  }
  out << "wrote " << folder.string() << "/: runs.csv summary.json failures.csv runs.jsonl\n";
  return out.str();
}

}  // namespace gpsatt::campaign
