// Multi-tensor HARDI phantom with ground truth (bundle masks, fiber directions).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "be/Tractogram.h"

namespace be {

enum class PhantomConfiguration { Crossing = 0, Kissing = 1, Fanning = 2, ThreeWayCrossing = 3 };

struct PhantomParams {
  PhantomConfiguration configuration = PhantomConfiguration::Crossing;
  std::array<int, 3> dimensions{ 40, 40, 20 };
  double voxelSize = 2.0;          ///< mm, isotropic
  double crossingAngle = 90.0;     ///< degrees, between bundle 0 and bundle 1 (and 2 for 3-way)
  double bundleRadius = 10.0;      ///< mm
  double bValue = 3000.0;          ///< s/mm^2
  int numDirections = 60;          ///< diffusion-weighted volumes
  int numB0 = 1;                   ///< b=0 volumes, placed first
  double snr = 25.0;               ///< S0/sigma of Rician noise; <= 0 or inf: noise-free
  uint64_t seed = 1;
  double S0 = 100.0;
  std::array<double, 3> fiberEigenvalues{ 1.7e-3, 0.3e-3, 0.3e-3 }; ///< mm^2/s
  double backgroundDiffusivity = 0.8e-3; ///< isotropic tensor outside bundles (grey-matter-like)
};

/// Voxel data are x-fastest (i + nx*(j + ny*k)). World position of voxel (i,j,k):
/// origin + voxelSize*(i,j,k); the phantom is centred on the world origin, axes = RAS.
struct PhantomData {
  std::array<int, 3> dimensions{};
  double voxelSize = 0;
  std::array<double, 3> origin{};
  int numVolumes = 0;
  std::vector<double> bvalues;                     ///< numVolumes
  std::vector<std::array<double, 3>> directions;   ///< numVolumes, world (RAS) unit vectors
  std::vector<float> signal;                       ///< numVoxels*numVolumes, voxel-major
  std::vector<uint8_t> bundleMask;                 ///< numVoxels, bit b set when bundle b covers the voxel
  std::vector<float> trueDirections;               ///< numVoxels*9: up to 3 unit directions (bundle 0,1,2), zero if absent
  std::vector<uint8_t> fiberCount;                 ///< numVoxels, number of bundles present
  std::vector<float> fractions;                    ///< numVoxels*3: volume fraction of each bundle
  int numBundles = 0;
  size_t numVoxels() const { return size_t(dimensions[0]) * dimensions[1] * dimensions[2]; }
};

/// Throws std::invalid_argument on out-of-range parameters (message names the parameter).
PhantomData makePhantom(const PhantomParams& p);

/// Ground-truth streamlines of the same phantom: perBundle fibers per bundle, seeded on a
/// sunflower pattern over 85% of the bundle's cross-section where it passes the volume centre,
/// traced both ways along the bundle's true direction field (RK2, step mm; 0 = half a voxel)
/// until they leave the bundle or the volume. Cell array "Bundle" holds the bundle index.
/// Deterministic. Throws std::invalid_argument like makePhantom.
Tractogram makePhantomStreamlines(const PhantomParams& p, int perBundle = 100, double step = 0);

/// Noise-free multi-tensor signal for one direction: S0 * sum_i f_i exp(-b g^T D_i g), D_i with
/// principal axis e_i and the given eigenvalues (cylindrically symmetric).
double multiTensorSignal(double S0, double b, const std::array<double, 3>& g,
  const std::vector<std::array<double, 3>>& axes, const std::vector<double>& fractions,
  const std::array<double, 3>& eigenvalues, double isoFraction, double isoDiffusivity);

} // namespace be
