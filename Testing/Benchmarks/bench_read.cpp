// bench_read FILE: reads a tractogram with be::readTractogram and prints one line of
// key=value pairs (seconds, counts, peak RSS) for Testing/Benchmarks/bench_tractogram_read.py.
#include "be/Error.h"
#include "be/TractogramIO.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sys/resource.h>

namespace {

/// Peak RSS of this address space (VmHWM). Unlike ru_maxrss, which Linux carries over from the
/// parent across fork+exec, it starts afresh at exec, so a big parent does not inflate it.
double vmHwmMiB()
{
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f)
    return -1;
  char line[256];
  double kib = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmHWM:", 6) == 0)
      kib = std::atof(line + 6);
  std::fclose(f);
  return kib < 0 ? -1 : kib / 1024.0;
}

} // namespace

int main(int argc, char** argv)
{
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FILE.{tck,trk,trx}\n", argv[0]);
    return 2;
  }
  try {
    be::ReadReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const be::Tractogram t = be::readTractogram(argv[1], {}, &report);
    const auto t1 = std::chrono::steady_clock::now();
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    // Linux reports ru_maxrss in KiB.
    std::printf("seconds=%.4f streamlines=%zu points=%zu peak_rss_mb=%.1f hwm_mb=%.1f raw_point_mb=%.1f dropped=%zu\n",
      std::chrono::duration<double>(t1 - t0).count(), t.numStreamlines(), t.numPoints(), ru.ru_maxrss / 1024.0, vmHwmMiB(),
      t.numPoints() * 12.0 / (1024.0 * 1024.0), report.droppedEmpty + report.droppedShort + report.droppedNonFinite);
    if (!report.notes.empty())
      std::fprintf(stderr, "%s\n", report.notes.c_str());
  } catch (const be::FormatError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
