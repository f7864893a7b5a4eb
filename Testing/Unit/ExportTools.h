// File helpers shared by the export tools that hand phantom data and HARDI-model results to
// the Python peer checks (export_hardi, export_csd) and by bench_hardi: raw little-endian
// arrays, the phantom's inputs (dims.txt, FSL bvals/bvecs, signal.f32), the sphere mesh, and
// the per-voxel outputs of HARDIModel::fitVoxel gathered into flat arrays.
#pragma once
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/Phantom.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace be_export {

namespace fs = std::filesystem;

template <typename T>
void writeRaw(const fs::path& p, const std::vector<T>& v) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
  if (!f)
    throw std::runtime_error("cannot write " + p.string());
}

template <typename T>
std::vector<T> readRaw(const fs::path& p, size_t n) {
  std::vector<T> v(n);
  std::ifstream f(p, std::ios::binary);
  f.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T)));
  if (!f)
    throw std::runtime_error("cannot read " + p.string());
  return v;
}

/// dims.txt ("nx ny nz volumes"), bvals.txt / bvecs.txt (FSL) and signal.f32 of a phantom.
inline void writePhantomInputs(const fs::path& dir, const be::PhantomData& d) {
  fs::create_directories(dir);
  std::ofstream(dir / "dims.txt") << d.dimensions[0] << " " << d.dimensions[1] << " " << d.dimensions[2] << " "
                                  << d.numVolumes << "\n";
  be::GradientTable g;
  g.bvalues = d.bvalues;
  g.directions = d.directions;
  be::writeFSLGradients((dir / "bvals.txt").string(), (dir / "bvecs.txt").string(), g);
  writeRaw(dir / "signal.f32", d.signal);
}

/// sphere_vertices.txt, sphere_edges.txt, sphere_faces.txt: one element per line.
inline void writeSphere(const fs::path& dir, const be::SphereMesh& s) {
  std::ofstream fv(dir / "sphere_vertices.txt"), fe(dir / "sphere_edges.txt"), ff(dir / "sphere_faces.txt");
  fv.precision(17);
  for (const auto& v : s.vertices)
    fv << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto& e : s.edges)
    fe << e[0] << " " << e[1] << "\n";
  for (const auto& t : s.faces)
    ff << t[0] << " " << t[1] << " " << t[2] << "\n";
}

/// fitVoxel's results of every voxel, flat: coefficients (c per voxel), 3 peaks (9 floats),
/// their values, GFA, ISMI index and class, peak count, validity.
struct ModelOutputs {
  std::vector<float> sh, gfa, peaks, peakValues, ismiIndex;
  std::vector<uint8_t> peakCount, ismi, valid;
  size_t coefficients = 0;

  void resize(size_t voxels, size_t c) {
    coefficients = c;
    sh.resize(voxels * c);
    gfa.resize(voxels);
    peaks.resize(voxels * 9);
    peakValues.resize(voxels * 3);
    ismiIndex.resize(voxels);
    peakCount.resize(voxels);
    ismi.resize(voxels);
    valid.resize(voxels);
  }
  void store(size_t v, const be::VoxelResult& r) {
    std::copy(r.sh.begin(), r.sh.begin() + std::ptrdiff_t(coefficients), sh.begin() + std::ptrdiff_t(v * coefficients));
    gfa[v] = r.gfa;
    std::copy(r.peaks.begin(), r.peaks.end(), peaks.begin() + std::ptrdiff_t(v * 9));
    std::copy(r.peakValues.begin(), r.peakValues.end(), peakValues.begin() + std::ptrdiff_t(v * 3));
    ismiIndex[v] = r.ismiIndex;
    peakCount[v] = r.peakCount;
    ismi[v] = r.ismi;
    valid[v] = r.valid ? 1 : 0;
  }
};

} // namespace be_export
