#pragma once
// Helpers shared by the benchmarks: the counters every benchmark reports
// (threads, and how busy the rest of the machine was), GFLOP/s, and the
// process's minor page-fault count.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>

#include "geograd/core/parallel.h"

namespace geograd::bench {

// Minor page faults (pages the kernel had to map in) of this process so far.
inline int64_t minor_faults() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_minflt;
}

// Mean number of cores kept busy by *other* processes while it lives: the
// machine is shared, and a timing taken while this is well above 0 is suspect.
class NoiseProbe {
 public:
  NoiseProbe() : busy0_(machine_busy_seconds()), cpu0_(own_cpu_seconds()), wall0_(Clock::now()) {}
  double other_cores() const {
    const double wall = std::chrono::duration<double>(Clock::now() - wall0_).count();
    const double other = (machine_busy_seconds() - busy0_) - (own_cpu_seconds() - cpu0_);
    return wall > 0 && other > 0 ? other / wall : 0.0;
  }

 private:
  using Clock = std::chrono::steady_clock;
  // Non-idle CPU seconds of all CPUs since boot (first line of /proc/stat).
  static double machine_busy_seconds() {
    std::ifstream f("/proc/stat");
    std::string cpu;
    double v[8] = {};
    f >> cpu;
    for (double& x : v) f >> x;
    const double busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];  // all but idle and iowait
    return busy / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  static double own_cpu_seconds() {
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    return r.ru_utime.tv_sec + r.ru_stime.tv_sec + 1e-6 * (r.ru_utime.tv_usec + r.ru_stime.tv_usec);
  }
  double busy0_, cpu0_;
  Clock::time_point wall0_;
};

// The counters every benchmark reports: "threads" and "other_cores" (the probe
// should be created just before the timed loop).
inline void report_common(benchmark::State& state, const NoiseProbe& probe) {
  state.counters["threads"] = num_threads();
  state.counters["other_cores"] = probe.other_cores();
}

// "GFLOP/s": flops per iteration divided by the benchmark's time. The benchmarks
// use real time: with OpenMP threads the main thread's CPU time means little.
inline void set_flop_counter(benchmark::State& state, double flops_per_iteration) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_iteration * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace geograd::bench
