// Tractogram consistency checks and the extension dispatch shared by all formats.
#include "be/Tractogram.h"
#include "be/Error.h"
#include "be/TractogramIO.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace be {

namespace {

void checkArrays(const std::vector<NamedArray>& arrays, size_t tuples, const char* kind)
{
  for (const NamedArray& a : arrays) {
    if (a.components < 1)
      throw std::logic_error(std::string("Tractogram: ") + kind + " array '" + a.name + "' has " +
        std::to_string(a.components) + " components");
    if (a.values.size() != tuples * static_cast<size_t>(a.components))
      throw std::logic_error(std::string("Tractogram: ") + kind + " array '" + a.name + "' has " +
        std::to_string(a.values.size()) + " values, expected " + std::to_string(tuples) + " x " +
        std::to_string(a.components));
  }
}

} // namespace

void Tractogram::validate() const
{
  if (points.size() % 3 != 0)
    throw std::logic_error("Tractogram: points size " + std::to_string(points.size()) + " is not a multiple of 3");
  if (offsets.empty() || offsets.front() != 0)
    throw std::logic_error("Tractogram: offsets must start with 0");
  for (size_t i = 1; i < offsets.size(); ++i)
    if (offsets[i] < offsets[i - 1])
      throw std::logic_error("Tractogram: offsets decrease at streamline " + std::to_string(i - 1));
  if (static_cast<uint64_t>(offsets.back()) != numPoints())
    throw std::logic_error("Tractogram: last offset " + std::to_string(offsets.back()) + " != number of points " +
      std::to_string(numPoints()));
  checkArrays(pointData, numPoints(), "point");
  checkArrays(cellData, numStreamlines(), "cell");
}

Tractogram readTractogram(const std::string& path, const TractogramReadOptions& opt, ReadReport* report)
{
  // A directory given as "bundle.trx/" still names a TRX directory.
  std::string trimmed = path;
  while (trimmed.size() > 1 && trimmed.back() == '/')
    trimmed.pop_back();
  const size_t slash = trimmed.find_last_of('/');
  const std::string base = trimmed.substr(slash == std::string::npos ? 0 : slash + 1);
  std::string ext;
  const size_t dot = base.find_last_of('.');
  if (dot != std::string::npos)
    ext = base.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "tck")
    return readTck(path, opt, report);
  if (ext == "trk")
    return readTrk(path, opt, report);
  if (ext == "trx")
    return readTrx(path, opt, report);
  throw FormatError(path, "unknown tractogram extension '" + ext + "' (expected .tck, .trk or .trx)");
}

} // namespace be
