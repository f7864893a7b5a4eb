// libFuzzer target for the .trx reader: any input must either parse into a consistent
// Tractogram or raise be::FormatError. Anything else (crash, sanitizer report, another
// exception escaping, a Tractogram failing validate()) is a bug.
#include "be/Error.h"
#include "be/TractogramIO.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  be::TractogramReadOptions opt;
  // Vary the options with the input length: the leading bytes are a fixed magic.
  opt.minPoints = 1 + static_cast<int>(size % 3);
  opt.dropNonFinite = (size / 3) % 2 == 0;
  try {
    be::ReadReport report;
    const be::Tractogram t = be::readTrxBuffer(data, size, "<fuzz>", opt, &report);
    t.validate(); // throws std::logic_error (uncaught: reported) on an inconsistent result
  } catch (const be::FormatError&) {
  }
  return 0;
}
