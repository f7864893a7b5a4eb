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

template <typename T>
void writeRaw(const fs::path& p, const std::vector<T>& v) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
  if (!f)
    throw std::runtime_error("cannot write " + p.string());
}

struct Outputs {
  std::vector<float> sh, gfa, peaks, peakValues, ismiIndex;
  std::vector<uint8_t> peakCount, ismi, valid;
};

Outputs run(const be::HARDIModel& model, const be::PhantomData& d) {
  const size_t nv = d.numVoxels(), nt = size_t(d.numVolumes), c = size_t(model.numCoefficients());
  Outputs o;
  o.sh.resize(nv * c);
  o.gfa.resize(nv);
  o.peaks.resize(nv * 9);
  o.peakValues.resize(nv * 3);
  o.ismiIndex.resize(nv);
  o.peakCount.resize(nv);
  o.ismi.resize(nv);
  o.valid.resize(nv);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  for (size_t v = 0; v < nv; ++v) {
    model.fitVoxel(d.signal.data() + v * nt, ws, r);
    std::copy(r.sh.begin(), r.sh.begin() + std::ptrdiff_t(c), o.sh.begin() + std::ptrdiff_t(v * c));
    o.gfa[v] = r.gfa;
    std::copy(r.peaks.begin(), r.peaks.end(), o.peaks.begin() + std::ptrdiff_t(v * 9));
    std::copy(r.peakValues.begin(), r.peakValues.end(), o.peakValues.begin() + std::ptrdiff_t(v * 3));
    o.ismiIndex[v] = r.ismiIndex;
    o.peakCount[v] = r.peakCount;
    o.ismi[v] = r.ismi;
    o.valid[v] = r.valid ? 1 : 0;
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
  const Outputs o = run(model, d);
  const auto t1 = std::chrono::steady_clock::now();
  be::HARDIModelParams dp = mp;
  dp.refinePeaks = false;
  const be::HARDIModel discrete(dp, d.bvalues, d.directions);
  const Outputs od = run(discrete, d);

  fs::create_directories(dir);
  std::ofstream(dir / "dims.txt") << d.dimensions[0] << " " << d.dimensions[1] << " " << d.dimensions[2] << " "
                                  << d.numVolumes << "\n";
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
  be::GradientTable g;
  g.bvalues = d.bvalues;
  g.directions = d.directions;
  be::writeFSLGradients((dir / "bvals.txt").string(), (dir / "bvecs.txt").string(), g);
  writeRaw(dir / "signal.f32", d.signal);
  writeRaw(dir / "truedirs.f32", d.trueDirections);
  writeRaw(dir / "fibercount.u8", d.fiberCount);
  {
    const be::SphereMesh& s = model.sphere();
    std::ofstream fv(dir / "sphere_vertices.txt"), fe(dir / "sphere_edges.txt"), ff(dir / "sphere_faces.txt");
    fv.precision(17);
    for (const auto& v : s.vertices)
      fv << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const auto& e : s.edges)
      fe << e[0] << " " << e[1] << "\n";
    for (const auto& t : s.faces)
      ff << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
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
