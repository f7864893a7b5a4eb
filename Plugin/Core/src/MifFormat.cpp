#include "be/MifFormat.h"
#include "be/Error.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <sstream>

#include <sys/stat.h>

namespace be {
namespace {

struct GzFile {
  gzFile f = nullptr;
  explicit GzFile(const std::string& p) : f(gzopen(p.c_str(), "rb")) {}
  ~GzFile() { if (f) gzclose(f); }
};

std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> splitComma(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  return out;
}

double toDouble(const std::string& path, const std::string& key, const std::string& v)
{
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(d))
    throw FormatError(path, "bad number '" + v + "' in '" + key + "'");
  return d;
}

// bytes per value and whether the type is floating point, signed, big-endian
struct Type {
  int bytes = 0;
  bool isFloat = false, isSigned = false, big = false;
};

Type parseType(const std::string& path, const std::string& t)
{
  Type r;
  std::string s = t;
  auto endsWith = [&](const char* e) {
    const size_t n = std::strlen(e);
    return s.size() >= n && s.compare(s.size() - n, n, e) == 0;
  };
  if (endsWith("LE")) s.resize(s.size() - 2);
  else if (endsWith("BE")) { r.big = true; s.resize(s.size() - 2); }
  if (s == "Float32") { r.bytes = 4; r.isFloat = true; }
  else if (s == "Float64") { r.bytes = 8; r.isFloat = true; }
  else if (s == "Int8") { r.bytes = 1; r.isSigned = true; }
  else if (s == "UInt8") r.bytes = 1;
  else if (s == "Int16") { r.bytes = 2; r.isSigned = true; }
  else if (s == "UInt16") r.bytes = 2;
  else if (s == "Int32") { r.bytes = 4; r.isSigned = true; }
  else if (s == "UInt32") r.bytes = 4;
  else if (s == "Int64") { r.bytes = 8; r.isSigned = true; }
  else if (s == "UInt64") r.bytes = 8;
  else throw FormatError(path, "unsupported MRtrix datatype '" + t + "' (complex and bit images are not read)");
  if (r.bytes > 1 && t.size() >= 2 && t.compare(t.size() - 2, 2, "LE") != 0 &&
      t.compare(t.size() - 2, 2, "BE") != 0)
    throw FormatError(path, "datatype '" + t + "' names no byte order (LE/BE)");
  return r;
}

double decode(const unsigned char* p, const Type& t)
{
  unsigned char b[8];
  std::memcpy(b, p, t.bytes);
  const uint16_t one = 1;
  const bool hostLittle = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (t.bytes > 1 && hostLittle == t.big) std::reverse(b, b + t.bytes);
  if (t.isFloat) {
    if (t.bytes == 4) { float f; std::memcpy(&f, b, 4); return f; }
    double d; std::memcpy(&d, b, 8); return d;
  }
  switch (t.bytes) {
    case 1: return t.isSigned ? double(int8_t(b[0])) : double(b[0]);
    case 2: { uint16_t u; std::memcpy(&u, b, 2); return t.isSigned ? double(int16_t(u)) : double(u); }
    case 4: { uint32_t u; std::memcpy(&u, b, 4); return t.isSigned ? double(int32_t(u)) : double(u); }
    default: { uint64_t u; std::memcpy(&u, b, 8); return t.isSigned ? double(int64_t(u)) : double(u); }
  }
}

} // namespace

MifHeader readMifHeader(const std::string& path)
{
  GzFile in(path);
  if (!in.f) throw FormatError(path, "cannot open the file");
  std::string text;
  char buf[4096];
  // the header is text up to a line "END"; read in chunks until it is there
  while (text.find("\nEND") == std::string::npos) {
    const int got = gzread(in.f, buf, sizeof buf);
    if (got <= 0) break;
    text.append(buf, got);
    if (text.size() > (16u << 20)) throw FormatError(path, "no END line in the first 16 MB (not an MRtrix image?)");
  }
  std::stringstream ss(text);
  std::string line;
  if (!std::getline(ss, line) || trim(line) != "mrtrix image")
    throw FormatError(path, "not an MRtrix image (first line is not 'mrtrix image')");
  MifHeader h;
  std::vector<std::string> layout;
  int transformRows = 0;
  bool ended = false, haveFile = false;
  while (std::getline(ss, line)) {
    line = trim(line);
    if (line == "END") { ended = true; break; }
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon)), val = trim(line.substr(colon + 1));
    if (key == "dim") {
      for (const auto& v : splitComma(val)) {
        const double d = toDouble(path, key, v);
        if (d < 1 || d != std::floor(d) || d > 1e9) throw FormatError(path, "dimension '" + v + "' is not a positive integer (up to 1e9)");
        h.dim.push_back(static_cast<long long>(d));
      }
    } else if (key == "vox") {
      for (const auto& v : splitComma(val)) h.vox.push_back(v == "nan" || v == "NaN" ? 1.0 : toDouble(path, key, v));
    } else if (key == "layout") {
      layout = splitComma(val);
    } else if (key == "datatype") {
      h.datatype = val;
    } else if (key == "transform") {
      const auto v = splitComma(val);
      if (v.size() != 4 || transformRows >= 3) throw FormatError(path, "bad transform line '" + val + "'");
      for (int c = 0; c < 4; ++c) h.transform[4 * transformRows + c] = toDouble(path, key, v[c]);
      ++transformRows;
    } else if (key == "scaling") {
      const auto v = splitComma(val);
      if (v.size() != 2) throw FormatError(path, "bad scaling '" + val + "'");
      h.scaleOffset = toDouble(path, key, v[0]);
      h.scaleMultiplier = toDouble(path, key, v[1]);
    } else if (key == "file") {
      if (haveFile) throw FormatError(path, "several 'file:' entries (multi-file images are not read)");
      haveFile = true;
      std::stringstream fs(val);
      std::string name;
      fs >> name;
      if (!(fs >> h.dataOffset)) h.dataOffset = 0;
      if (h.dataOffset < 0) throw FormatError(path, "negative data offset");
      if (name.empty()) throw FormatError(path, "'file:' names no file");
      if (name == ".") h.dataFile = path;
      else {
        const auto slash = path.find_last_of('/');
        h.dataFile = (name.front() == '/' || slash == std::string::npos) ? name : path.substr(0, slash + 1) + name;
      }
    } else if (key == "dw_scheme") {
      const auto v = splitComma(val);
      if (v.size() == 4)
        h.dwScheme.push_back({ toDouble(path, key, v[0]), toDouble(path, key, v[1]),
                               toDouble(path, key, v[2]), toDouble(path, key, v[3]) });
    }
  }
  if (!ended) throw FormatError(path, "the header has no END line");
  if (h.dim.size() < 3) throw FormatError(path, "needs at least 3 dimensions ('dim' has " + std::to_string(h.dim.size()) + ")");
  if (h.vox.size() != h.dim.size()) throw FormatError(path, "'vox' and 'dim' differ in length");
  if (layout.size() != h.dim.size()) throw FormatError(path, "'layout' and 'dim' differ in length");
  if (h.datatype.empty()) throw FormatError(path, "no datatype");
  parseType(path, h.datatype);
  if (!haveFile) throw FormatError(path, "no 'file:' entry");
  if (transformRows != 0 && transformRows != 3) throw FormatError(path, "transform needs 3 rows");
  std::vector<bool> used(h.dim.size(), false);
  for (const auto& l : layout) {
    if (l.size() < 2 || (l[0] != '+' && l[0] != '-')) throw FormatError(path, "bad layout entry '" + l + "'");
    const double r = toDouble(path, "layout", l.substr(1));
    if (r < 0 || r >= h.dim.size() || r != std::floor(r) || used[int(r)])
      throw FormatError(path, "layout is not a permutation of the axes");
    used[int(r)] = true;
    h.rank.push_back(int(r));
    h.reversed.push_back(l[0] == '-');
  }
  for (size_t a = 4; a < h.dim.size(); ++a)
    if (h.dim[a] != 1) throw FormatError(path, "images with more than 4 non-trivial dimensions are not read");
  double bytes = parseType(path, h.datatype).bytes;
  for (auto d : h.dim) bytes *= double(d);
  if (bytes > double(1LL << 38)) throw FormatError(path, "the header promises more than 256 GiB of voxels (not plausible)");
  for (int a = 0; a < 3; ++a)
    if (!(h.vox[a] > 0) || !std::isfinite(h.vox[a])) throw FormatError(path, "voxel size must be positive");
  return h;
}

std::array<double, 16> mifVoxelToRAS(const MifHeader& h)
{
  std::array<double, 16> m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[4 * r + c] = h.transform[4 * r + c] * h.vox[c];
    m[4 * r + 3] = h.transform[4 * r + 3];
  }
  m[15] = 1;
  return m;
}

std::vector<float> readMifData(const std::string& path, const MifHeader& h)
{
  const Type t = parseType(path, h.datatype);
  const size_t n = h.dim.size();
  // file stride of each axis: the product of the sizes of the axes with a lower rank
  std::vector<long long> stride(n, 1);
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b)
      if (h.rank[b] < h.rank[a]) stride[a] *= h.dim[b];
  long long total = 1;
  for (auto d : h.dim) total *= d;
  const long long nv = n > 3 ? h.dim[3] : 1;
  const size_t need = size_t(total) * t.bytes;
  const bool gz = h.dataFile.size() > 3 && h.dataFile.compare(h.dataFile.size() - 3, 3, ".gz") == 0;
  struct stat st;
  if (!gz && stat(h.dataFile.c_str(), &st) == 0 && double(h.dataOffset) + double(need) > double(st.st_size))
    throw FormatError(path, "truncated: the header promises " + std::to_string(need) + " bytes of voxels at offset " +
                              std::to_string(h.dataOffset) + ", the file has " + std::to_string(st.st_size) + " bytes");
  GzFile in(h.dataFile);
  if (!in.f) throw FormatError(path, "cannot open the data file " + h.dataFile);
  if (gzseek(in.f, h.dataOffset, SEEK_SET) != h.dataOffset)
    throw FormatError(path, "data offset " + std::to_string(h.dataOffset) + " is past the end of " + h.dataFile);
  std::vector<unsigned char> raw(need);
  size_t got = 0;
  while (got < raw.size()) {
    const unsigned chunk = unsigned(std::min<size_t>(raw.size() - got, 1u << 30));
    const int r = gzread(in.f, raw.data() + got, chunk);
    if (r <= 0) break;
    got += size_t(r);
  }
  if (got != raw.size())
    throw FormatError(path, "truncated: the header promises " + std::to_string(raw.size()) +
                              " bytes of voxels, the file has " + std::to_string(got));
  std::vector<float> out(static_cast<size_t>(total));
  const long long nx = h.dim[0], ny = h.dim[1], nz = h.dim[2];
  for (long long v = 0; v < nv; ++v)
    for (long long k = 0; k < nz; ++k)
      for (long long j = 0; j < ny; ++j)
        for (long long i = 0; i < nx; ++i) {
          const long long idx[4] = { i, j, k, v };
          long long off = 0;
          for (size_t a = 0; a < std::min<size_t>(n, 4); ++a)
            off += (h.reversed[a] ? h.dim[a] - 1 - idx[a] : idx[a]) * stride[a];
          const double val = h.scaleOffset + h.scaleMultiplier * decode(raw.data() + off * t.bytes, t);
          out[size_t((i + nx * (j + ny * k)) * nv + v)] = static_cast<float>(val);
        }
  return out;
}

} // namespace be
