// HARDIModel::fitVoxel / fromSH allocate nothing once the Workspace exists (the VTK filter calls
// them per voxel from several threads). A separate executable, because it replaces the global
// operator new to count allocations. Exits 1 on any allocation in the voxel loop.
#include "be/HARDIModel.h"
#include "be/Phantom.h"
#include "be/SingleFiberResponse.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

namespace {
std::atomic<long> g_allocations{ 0 };
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1))
    return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1))
    return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

int main() {
  be::PhantomParams pp;
  pp.snr = 20;
  pp.dimensions = { 20, 20, 4 };
  const be::PhantomData d = be::makePhantom(pp);
  const size_t nt = size_t(d.numVolumes);
  int failures = 0;
  for (int variant = 0; variant < 3; ++variant) {
    be::HARDIModelParams p;
    p.refinePeaks = variant != 0;
    if (variant == 2) { // CSD
      p.shOrder = 8;
      p.csd = true;
      p.csdResponse = be::tensorResponse(3000, 1.7e-3, 0.3e-3, 8);
    }
    const be::HARDIModel model(p, d.bvalues, d.directions);
    be::HARDIModel::Workspace ws(model);
    be::VoxelResult r;
    std::vector<float> bad(nt, 0.0f); // masked voxels take the same path
    std::vector<float> nan(nt, std::numeric_limits<float>::quiet_NaN());
    const long before = g_allocations.load();
    for (size_t v = 0; v < d.numVoxels(); ++v) {
      model.fitVoxel(d.signal.data() + v * nt, ws, r);
      model.fromSH(r.sh.data(), ws, r);
    }
    model.fitVoxel(bad.data(), ws, r);
    model.fitVoxel(nan.data(), ws, r);
    const long n = g_allocations.load() - before;
    std::printf("%s: %ld allocations in %zu voxels\n", variant == 0 ? "CSA, refinePeaks=0" : variant == 1 ? "CSA" : "CSD", n,
      d.numVoxels());
    failures += n != 0;
  }
  return failures ? 1 : 0;
}
