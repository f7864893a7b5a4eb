// HARDI model speed: CSA fit + GFA + peaks + ISMI over a whole phantom volume, on N threads
// (one Workspace each, voxels handed out in chunks, as the VTK filter does). Driven by
// Testing/Benchmarks/bench_hardi.py, which times DIPY on the same data.
//
//   bench_hardi [--dims NX NY NZ] [--directions N] [--snr S] [--threads T] [--runs R]
//               [--write DIR] [--sphere-subdivisions S] [--model csa|csd] [--no-peak-fit]
//
// --model csd: constrained spherical deconvolution (order 8) with the response estimated by
// be::estimateResponse before the timed part (its own time is printed as response_seconds);
// the timed part is then CSD fit + CSA GFA + peaks + ISMI. --write also saves response.txt.
// --no-peak-fit: CSD without the overlap correction of the peaks (peakOverlapFit = false).
//
// --write DIR saves what DIPY needs (dims.txt, signal.f32, bvals.txt, bvecs.txt,
// sphere_vertices/edges/faces.txt) and this library's GFA and peak count for a cross-check.
// Prints one line: "seconds=<min wall> median=<median wall> cpu_seconds=<min CPU, all threads> ...".
// The timed part is model construction plus the voxel loop; making the phantom is not timed.
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/SingleFiberResponse.h"
#include "be/Phantom.h"
#include "../Unit/ExportTools.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

using be_export::writeRaw;

} // namespace

int main(int argc, char** argv) {
  be::PhantomParams p;
  p.dimensions = { 96, 96, 60 };
  p.numDirections = 64;
  p.numB0 = 1;
  p.snr = 30;
  p.bundleRadius = 30; // bundles over a good part of the volume, not mostly background
  int threads = 2, runs = 3, subdivisions = be::HARDIModelParams{}.sphereSubdivisions;
  bool csd = false, peakFit = true;
  std::string writeDir;
  for (int i = 1; i < argc; ++i) {
    auto need = [&](int n) {
      if (i + n >= argc) {
        std::fprintf(stderr, "bench_hardi: %s needs %d value(s)\n", argv[i], n);
        std::exit(2);
      }
    };
    if (!std::strcmp(argv[i], "--dims")) {
      need(3);
      for (int a = 0; a < 3; ++a)
        p.dimensions[size_t(a)] = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--directions")) {
      need(1);
      p.numDirections = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--snr")) {
      need(1);
      p.snr = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--threads")) {
      need(1);
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--runs")) {
      need(1);
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--sphere-subdivisions")) {
      need(1);
      subdivisions = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--model")) {
      need(1);
      csd = !std::strcmp(argv[++i], "csd");
    } else if (!std::strcmp(argv[i], "--no-peak-fit")) {
      peakFit = false;
    } else if (!std::strcmp(argv[i], "--write")) {
      need(1);
      writeDir = argv[++i];
    } else {
      std::fprintf(stderr, "bench_hardi: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  try {
    const be::PhantomData d = be::makePhantom(p);
    const size_t nv = d.numVoxels(), nt = size_t(d.numVolumes);
    be::HARDIModelParams mp;
    mp.sphereSubdivisions = subdivisions;
    double responseSeconds = 0;
    if (csd) {
      mp.shOrder = 8;
      const be::HARDIModel shell(mp, d.bvalues, d.directions);
      const auto t0 = std::chrono::steady_clock::now();
      mp.csdResponse = be::estimateResponse(shell, d.signal.data(), nv, nullptr, be::ResponseParams{}).coefficients;
      responseSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      mp.csd = true;
      mp.peakOverlapFit = peakFit;
    }

    be_export::ModelOutputs o;
    std::vector<double> times, cpuTimes;
    auto cpuNow = [] {
      timespec ts{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
      return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
    };
    size_t sphereVertices = 0;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpuNow();
      const be::HARDIModel model(mp, d.bvalues, d.directions);
      const size_t c = size_t(model.numCoefficients());
      sphereVertices = model.sphere().vertices.size();
      o.resize(nv, c);
      std::atomic<size_t> next{ 0 };
      const size_t chunk = 512;
      auto work = [&] {
        be::HARDIModel::Workspace ws(model);
        be::VoxelResult res;
        for (;;) {
          const size_t first = next.fetch_add(chunk);
          if (first >= nv)
            break;
          const size_t last = std::min(nv, first + chunk);
          for (size_t v = first; v < last; ++v) {
            model.fitVoxel(d.signal.data() + v * nt, ws, res);
            o.store(v, res);
          }
        }
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t)
        pool.emplace_back(work);
      work();
      for (auto& t : pool)
        t.join();
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      cpuTimes.push_back(cpuNow() - c0);
    }
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const double best = sorted.front(), median = sorted[sorted.size() / 2];
    const double bestCpu = *std::min_element(cpuTimes.begin(), cpuTimes.end());

    if (!writeDir.empty()) {
      const fs::path dir = writeDir;
      be_export::writePhantomInputs(dir, d);
      writeRaw(dir / "gfa.f32", o.gfa);
      writeRaw(dir / "peakcount.u8", o.peakCount);
      if (csd) {
        std::ofstream fr(dir / "response.txt");
        fr.precision(10);
        for (double x : mp.csdResponse)
          fr << x << " ";
        fr << "\n";
      }
      const be::HARDIModel model(mp, d.bvalues, d.directions);
      be_export::writeSphere(dir, model.sphere());
    }
    std::printf("seconds=%.4f median=%.4f cpu_seconds=%.4f voxels=%zu threads=%d cpu_us_per_voxel=%.3f "
                "sphere_vertices=%zu runs=%d model=%s response_seconds=%.4f\n",
      best, median, bestCpu, nv, threads, bestCpu / double(nv) * 1e6, sphereVertices, runs, csd ? "csd" : "csa",
      responseSeconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_hardi: %s\n", e.what());
    return 1;
  }
  return 0;
}
