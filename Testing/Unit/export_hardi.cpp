// Writes phantoms and this library's HARDI model results for Testing/Python/check_hardi_dipy.py.
//
//   export_hardi OUTDIR [--sphere-subdivisions N]
//
// One folder per case under OUTDIR (crossing phantom, 90 degrees, SNR 10, 20, 30; plus a
// 60-degree crossing at SNR 30), each with:
//   dims.txt          nx ny nz nvol
//   params.txt        model and phantom parameters, "name value..." per line
//   bvals.txt, bvecs.txt   FSL files, bvecs = world directions (3 rows)
//   signal.f32        nvox x nvol, voxel-major, x fastest        (little-endian float32)
//   truedirs.f32      nvox x 9 ground-truth directions; fibercount.u8  nvox
//   sphere_vertices.txt / sphere_edges.txt / sphere_faces.txt   the hemisphere mesh used
//   sh.f32 (nvox x C, MRtrix basis), gfa.f32, peaks.f32 (nvox x 9), peakvalues.f32 (nvox x 3),
//   peakcount.u8, ismi.u8, ismiindex.f32, valid.u8          this library, default parameters
//   peaks_discrete.f32, peakvalues_discrete.f32, peakcount_discrete.u8   refinePeaks = false
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/Phantom.h"
#include "ExportTools.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using be_export::ModelOutputs;
using be_export::writeRaw;

ModelOutputs run(const be::HARDIModel& model, const be::PhantomData& d) {
  const size_t nv = d.numVoxels(), nt = size_t(d.numVolumes);
  ModelOutputs o;
  o.resize(nv, size_t(model.numCoefficients()));
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  for (size_t v = 0; v < nv; ++v) {
    model.fitVoxel(d.signal.data() + v * nt, ws, r);
    o.store(v, r);
  }
  return o;
}

void exportCase(const fs::path& dir, double snr, double angle, int subdivisions) {
  be::PhantomParams p; // 40 x 40 x 20, 2 mm, b = 3000, 60 directions + 1 b0, bundles r = 10 mm
  p.configuration = be::PhantomConfiguration::Crossing;
  p.crossingAngle = angle;
  p.snr = snr;
  p.seed = uint64_t(snr * 100 + angle);
  const be::PhantomData d = be::makePhantom(p);

  be::HARDIModelParams mp;
  mp.sphereSubdivisions = subdivisions;
  const auto t0 = std::chrono::steady_clock::now();
  const be::HARDIModel model(mp, d.bvalues, d.directions);
  const ModelOutputs o = run(model, d);
  const auto t1 = std::chrono::steady_clock::now();
  be::HARDIModelParams dp = mp;
  dp.refinePeaks = false;
  const be::HARDIModel discrete(dp, d.bvalues, d.directions);
  const ModelOutputs od = run(discrete, d);

  be_export::writePhantomInputs(dir, d);
  {
    std::ofstream f(dir / "params.txt");
    f.precision(17);
    f << "shOrder " << mp.shOrder << "\nlambda " << mp.lambda << "\nminSeparationAngle " << mp.minSeparationAngle
      << "\nrelativePeakThreshold " << mp.relativePeakThreshold << "\nmaxPeaks " << mp.maxPeaks
      << "\nb0Threshold " << mp.b0Threshold << "\nismiGFAThreshold " << mp.ismiGFAThreshold
      << "\nismiMultipleRatio " << mp.ismiMultipleRatio << "\nsphereSubdivisions " << subdivisions
      << "\nsnr " << snr << "\ncrossingAngle " << angle << "\nbValue " << p.bValue << "\nnumDirections "
      << p.numDirections << "\nseconds " << std::chrono::duration<double>(t1 - t0).count() << "\n";
  }
  writeRaw(dir / "truedirs.f32", d.trueDirections);
  writeRaw(dir / "fibercount.u8", d.fiberCount);
  be_export::writeSphere(dir, model.sphere());
  writeRaw(dir / "sh.f32", o.sh);
  writeRaw(dir / "gfa.f32", o.gfa);
  writeRaw(dir / "peaks.f32", o.peaks);
  writeRaw(dir / "peakvalues.f32", o.peakValues);
  writeRaw(dir / "peakcount.u8", o.peakCount);
  writeRaw(dir / "ismi.u8", o.ismi);
  writeRaw(dir / "ismiindex.f32", o.ismiIndex);
  writeRaw(dir / "valid.u8", o.valid);
  writeRaw(dir / "peaks_discrete.f32", od.peaks);
  writeRaw(dir / "peakvalues_discrete.f32", od.peakValues);
  writeRaw(dir / "peakcount_discrete.u8", od.peakCount);
  std::printf("%s: %zu voxels, %zu-vertex sphere, %.3f s\n", dir.string().c_str(), d.numVoxels(),
    model.sphere().vertices.size(), std::chrono::duration<double>(t1 - t0).count());
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: export_hardi OUTDIR [--sphere-subdivisions N]\n");
    return 2;
  }
  const fs::path root = argv[1];
  int subdivisions = be::HARDIModelParams{}.sphereSubdivisions;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--sphere-subdivisions") == 0 && i + 1 < argc)
      subdivisions = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "export_hardi: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  try {
    for (double snr : { 10.0, 20.0, 30.0 })
      exportCase(root / ("crossing90_snr" + std::to_string(int(snr))), snr, 90.0, subdivisions);
    exportCase(root / "crossing60_snr30", 30.0, 60.0, subdivisions);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_hardi: %s\n", e.what());
    return 1;
  }
  return 0;
}
