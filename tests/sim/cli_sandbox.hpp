// The gpsatt command run as a user runs it, in a temporary folder of its own.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../temp_dir.hpp"

namespace gpsatt::test {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string out;
  std::string err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// One statistic of a metric in a summary.json's text: metrics.<metric>.<field>.
inline double metric_of(const std::string& summary_json, const std::string& metric,
                        const std::string& field) {
  return nlohmann::json::parse(summary_json).at("metrics").at(metric).at(field).get<double>();
}

class Sandbox {
 public:
  Sandbox() : temp_("gpsatt-cli"), dir_(temp_.path()) {}
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path path(const std::string& name) const { return dir_ / name; }

  Result gpsatt(const std::string& args) const { return run(std::string(GPSATT_EXE) + " " + args); }
  // The same with the sandbox as the current folder (for what a command writes there).
  Result gpsatt_inside(const std::string& args) const {
    return run("cd " + dir_.string() + " && " + std::string(GPSATT_EXE) + " " + args);
  }

  // The same with the file-size limit (ulimit -f, KiB) standing for a disk that fills: writes
  // past it fail with EFBIG as they would with ENOSPC (SIGXFSZ ignored, as the shell's trap
  // leaves it).
  Result gpsatt_on_small_disk(int kib, const std::string& args) const {
    return run("bash -c \"trap '' XFSZ; ulimit -f " + std::to_string(kib) + "; " +
               std::string(GPSATT_EXE) + " " + args + "\"");
  }

 private:
  Result run(const std::string& command_line) const {
    const std::string command =
        command_line + " >" + (dir_ / "stdout").string() + " 2>" + (dir_ / "stderr").string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "stdout"),
            slurp(dir_ / "stderr")};
  }

  TempDir temp_;
  fs::path dir_;
};

}  // namespace gpsatt::test
