// Progress and abort plumbing shared by the geometry algorithms, and the adapter that lets
// OpenVDB's long operations (which take an interrupter) report into the same callback.
#pragma once
#include "be/GeometryTypes.h"

#include <openvdb/util/NullInterrupter.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace be {
namespace detail {

/// Maps sub-steps onto [lo, hi] of the caller's progress bar. The callback is only ever
/// called from the thread that created this object (VTK progress events are not thread
/// safe); other threads only read the abort flag.
class Progress : public openvdb::util::NullInterrupter {
public:
  explicit Progress(const ProgressCallback& cb)
    : cb_(cb), owner_(std::this_thread::get_id()), timing_(std::getenv("BE_GEOMETRY_TIMING") != nullptr),
      last_(std::chrono::steady_clock::now()) {}

  /// With BE_GEOMETRY_TIMING set in the environment, prints the time since the last stage.
  void stage(const char* name) {
    if (!timing_) {
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    // and, where /proc reports them, the resident and peak resident sizes
    long rss = 0, hwm = 0;
    if (FILE* f = std::fopen("/proc/self/status", "r")) {
      char line[256];
      while (std::fgets(line, sizeof line, f)) {
        std::sscanf(line, "VmRSS: %ld", &rss);
        std::sscanf(line, "VmHWM: %ld", &hwm);
      }
      std::fclose(f);
    }
    std::fprintf(stderr, "[beGeometry] %-28s %8.3f s  rss %7.1f MB hwm %7.1f MB\n", name, std::chrono::duration<double>(now - last_).count(), rss / 1024.0, hwm / 1024.0);
    last_ = now;
  }

  /// Subsequent fractions (0..1) map onto [lo, hi] of the whole.
  void setRange(double lo, double hi) { lo_ = lo; hi_ = hi; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  /// Reports fraction of the current range; throws Aborted when asked to stop.
  void report(double fraction) {
    if (!poll(fraction)) {
      throw Aborted();
    }
  }
  /// Throws Aborted when an abort was requested (any thread may call it).
  void check() const {
    if (aborted_.load(std::memory_order_relaxed)) {
      throw Aborted();
    }
  }
  bool aborted() const { return aborted_.load(std::memory_order_relaxed); }
  /// Non-throwing report for worker loops: false once an abort was requested. Only the
  /// owner thread reaches the callback; others just read the flag.
  bool update(double fraction) { return poll(fraction); }

  // openvdb::util::NullInterrupter
  void start(const char* = nullptr) override {}
  void end() override {}
  bool wasInterrupted(int percent = -1) override {
    return !poll(percent >= 0 ? percent / 100.0 : -1.0);
  }

private:
  // OpenVDB polls wasInterrupted() very often (meshToLevelSet: thousands of times): the
  // callback (a VTK progress event each) is reached only when the bar moved by half a percent,
  // 100 ms passed, or at the end; reported values never go back.
  bool poll(double fraction) {
    if (aborted_.load(std::memory_order_relaxed)) {
      return false;
    }
    if (cb_ && std::this_thread::get_id() == owner_) {
      double f = fraction < 0 ? lo_ : lo_ + (hi_ - lo_) * std::min(1.0, fraction);
      f = std::max(f, lastReported_);
      const auto now = std::chrono::steady_clock::now();
      if (lastReported_ < 0 || f >= 1.0 || f - lastReported_ >= 0.005 ||
        now - lastCall_ >= std::chrono::milliseconds(100)) {
        lastReported_ = f;
        lastCall_ = now;
        if (!cb_(f)) {
          aborted_.store(true);
          return false;
        }
      }
    }
    return true;
  }

  const ProgressCallback& cb_;
  std::thread::id owner_;
  std::atomic<bool> aborted_{ false };
  double lo_ = 0, hi_ = 1;
  bool timing_ = false;
  std::chrono::steady_clock::time_point last_;
  double lastReported_ = -1;
  std::chrono::steady_clock::time_point lastCall_;
};

} // namespace detail
} // namespace be
