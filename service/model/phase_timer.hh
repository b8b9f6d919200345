// PhaseTimings: wall seconds spent in each named phase of the step, accumulated
// since construction (like LAMMPS's Verlet timers). ScopedPhase adds the time
// of one scope to one phase.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace granflow {

class PhaseTimings {
 public:
  /// Index of phase `name`, created on first use (order of first use is kept).
  int phase(const std::string& name);
  void add(int phase, double seconds) { seconds_[phase] += seconds; }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& seconds() const { return seconds_; }
  double total() const;

 private:
  std::vector<std::string> names_;
  std::vector<double> seconds_;
};

class ScopedPhase {
 public:
  ScopedPhase(PhaseTimings& t, int phase)
      : timings_(t), phase_(phase), start_(std::chrono::steady_clock::now()) {}
  ~ScopedPhase() {
    timings_.add(phase_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  PhaseTimings& timings_;
  int phase_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace granflow
