// The errors of the application, and what each means to the gpsatt command (sim/main.cpp):
//   InputError      bad input: a scenario, an option, a file given; exit 2, nothing written
//   OutputError     the output folder cannot be made or written; exit 2, found before any work
//   NumericalError  a numerical failure (an integrator's), with the simulated time; exit 1
//   Interrupted     SIGINT, SIGTERM or SIGHUP (sim/io/interrupt.hpp); exit 130, what the
//                   command had not finished removed
// The estimators' RiccatiError (estimators/riccati.hpp) and the almanac readers' DataFileError
// (models/gps/almanac.hpp) are the libraries' own; the scenario loader turns both into
// InputError at the key or file that caused them.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace gpsatt {

// Bad input: the message is complete ("file:line:column: error: ..."); the program exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The output folder cannot be made or written: bad input (exit 2), found before any work.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical failure of an integrator, with the simulated time at which it happened.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(double t_s, const std::string& what) : std::runtime_error(what), t_s_(t_s) {}
  double time_s() const { return t_s_; }

 private:
  double t_s_;
};

// A signal stopped the command. Not a std::exception, so that no handler of failures (a
// campaign's failed run, a study's error) takes it for one: it reaches main(), which exits 130.
class Interrupted {
 public:
  explicit Interrupted(std::string what) : what_(std::move(what)) {}
  const std::string& what() const { return what_; }

 private:
  std::string what_;
};

}  // namespace gpsatt
