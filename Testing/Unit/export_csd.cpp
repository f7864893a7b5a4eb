// Writes crossing phantoms and this library's CSD results (response, FOD, peaks) for
// Testing/Python/check_csd_peers.py, which runs MRtrix3 and DIPY on the same data.
//
//   export_csd OUTDIR
//
// One folder per case (crossing 45 degrees without noise, 45 and 60 degrees at SNR 30 and 60;
// phantom 40 x 40 x 8, 2 mm, b = 3000, 60 directions + 1 b0, bundles r = 10 mm), each with dims.txt,
// bvals.txt / bvecs.txt (world directions), signal.f32 (voxel-major), truedirs.f32,
// fractions.f32 (nvox x 3), fibercount.u8, and this library's response.txt (zonal
// coefficients, voxels used), sh.f32 (FOD, MRtrix basis, order 8), peaks.f32, peakcount.u8,
// gfa.f32, ismi.u8. A folder "import" holding signal.f32/bvals.txt/bvecs.txt/dims.txt (data
// simulated elsewhere, e.g. by DIPY) is fitted the same way.
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/Phantom.h"
#include "be/SingleFiberResponse.h"
#include "ExportTools.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

using be_export::readRaw;
using be_export::writeRaw;

void fit(const fs::path& dir, const std::vector<double>& bvals, const std::vector<std::array<double, 3>>& dirs,
  const std::vector<float>& signal, size_t nv) {
  be::HARDIModelParams mp;
  mp.shOrder = 8;
  const be::HARDIModel base(mp, bvals, dirs);
  const auto t0 = std::chrono::steady_clock::now();
  const be::SingleFiberResponse r = be::estimateResponse(base, signal.data(), nv, nullptr, be::ResponseParams{});
  const auto t1 = std::chrono::steady_clock::now();
  mp.csd = true;
  mp.csdResponse = r.coefficients;
  const be::HARDIModel model(mp, bvals, dirs);
  const size_t nt = size_t(model.numVolumes()), c = size_t(model.numCoefficients());
  std::vector<float> sh(nv * c), peaks(nv * 9), gfa(nv);
  std::vector<uint8_t> count(nv), ismi(nv);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult out;
  for (size_t v = 0; v < nv; ++v) {
    model.fitVoxel(signal.data() + v * nt, ws, out);
    std::copy(out.sh.begin(), out.sh.begin() + std::ptrdiff_t(c), sh.begin() + std::ptrdiff_t(v * c));
    std::copy(out.peaks.begin(), out.peaks.end(), peaks.begin() + std::ptrdiff_t(v * 9));
    count[v] = out.peakCount;
    gfa[v] = out.gfa;
    ismi[v] = out.ismi;
  }
  const auto t2 = std::chrono::steady_clock::now();
  {
    std::ofstream f(dir / "response.txt");
    f.precision(10);
    for (double x : r.coefficients)
      f << x << " ";
    f << "\nvoxels " << r.voxels << " candidates " << r.candidates << " meanFA " << r.meanFA << " S0 " << r.meanS0
      << "\nseconds_response " << std::chrono::duration<double>(t1 - t0).count() << " seconds_fit "
      << std::chrono::duration<double>(t2 - t1).count() << "\n";
  }
  writeRaw(dir / "sh.f32", sh);
  writeRaw(dir / "peaks.f32", peaks);
  writeRaw(dir / "peakcount.u8", count);
  writeRaw(dir / "gfa.f32", gfa);
  writeRaw(dir / "ismi.u8", ismi);
  std::printf("%s: %zu voxels, response from %zu voxels, fit %.2f s\n", dir.string().c_str(), nv, r.voxels,
    std::chrono::duration<double>(t2 - t1).count());
}

void exportCase(const fs::path& dir, double angle, double snr) {
  be::PhantomParams p;
  p.crossingAngle = angle;
  p.snr = snr;
  p.dimensions = { 40, 40, 8 };
  p.seed = uint64_t(7 + angle + snr);
  const be::PhantomData d = be::makePhantom(p);
  be_export::writePhantomInputs(dir, d);
  writeRaw(dir / "truedirs.f32", d.trueDirections);
  writeRaw(dir / "fractions.f32", d.fractions);
  writeRaw(dir / "fibercount.u8", d.fiberCount);
  fit(dir, d.bvalues, d.directions, d.signal, d.numVoxels());
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: export_csd OUTDIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  try {
    for (double angle : { 45.0, 60.0 })
      for (double snr : { 0.0, 30.0, 60.0 })
        if (snr > 0 || angle == 45)
          exportCase(root / ("crossing" + std::to_string(int(angle)) + "_snr" + std::to_string(int(snr))), angle, snr);
    const fs::path imp = root / "import";
    if (fs::exists(imp / "signal.f32")) {
      std::ifstream dims(imp / "dims.txt");
      size_t nx, ny, nz, nt;
      dims >> nx >> ny >> nz >> nt;
      const be::GradientTable g = be::readFSLGradients((imp / "bvals.txt").string(), (imp / "bvecs.txt").string());
      fit(imp, g.bvalues, g.directions, readRaw<float>(imp / "signal.f32", nx * ny * nz * nt), nx * ny * nz);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_csd: %s\n", e.what());
    return 1;
  }
  return 0;
}
