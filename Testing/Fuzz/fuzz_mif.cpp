// libFuzzer target for the MRtrix .mif reader: any input, written to a scratch file, must either
// be read (header and voxels) or raise be::FormatError. Anything else (crash, sanitizer report,
// another exception escaping, a voxel count that disagrees with the header) is a bug.
#include "be/Error.h"
#include "be/MifFormat.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  // the parser reads files (plain or gzip through zlib), so the input goes through one
  static const std::string path = "/tmp/be_fuzz_mif_" + std::to_string(getpid()) + ".mif";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const be::MifHeader h = be::readMifHeader(path);
    if (h.dataFile != path) return 0; // never follow a header to other files on this machine
    const std::vector<float> v = be::readMifData(path, h);
    long long n = 1;
    for (auto d : h.dim) n *= d;
    if (static_cast<long long>(v.size()) != n) throw std::logic_error("voxel count differs from the header");
  } catch (const be::FormatError&) {
  }
  return 0;
}
