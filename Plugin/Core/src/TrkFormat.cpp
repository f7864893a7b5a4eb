// TrackVis .trk reader/writer (header v1/v2, either byte order).
//
// Points in a .trk are in "voxmm" space: voxel indices times voxel size, with (0,0,0) at the
// corner of the first voxel, along the axes named by the header's voxel_order. The conversion
// to world RAS mm follows nibabel (streamlines/trk.py, get_affine_trackvis_to_rasmm) so that
// files round-trip with the Python tools:
//     ras = vox_to_ras * M * T(-0.5) * S(1/voxel_size) * voxmm
// where M re-orders/flips voxel axes from voxel_order to the orientation of vox_to_ras
// (nibabel's ornt_transform + inv_ornt_aff, which flips about the centre of `dim`). A v1 header
// or a vox_to_ras whose [3][3] is 0 means "not recorded": identity is used, as nibabel does.
// An empty voxel_order means LPS (TrackVis' default). n_count 0 means "unknown": read to EOF.
//
// Writing uses voxel_order = axis codes of the reference so that M is the identity, and the
// exact inverse of the reader's affine. Without a valid reference (e.g. data from a .tck) the
// writer uses 1 mm voxels and an identity vox_to_ras, translated only when points have
// negative coordinates (the grid origin moves to floor(min) so every point lies inside the
// grid); dims cover the points' bounds.
#include "BinaryIO.h"
#include "be/TractogramIO.h"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <limits>

namespace be {

namespace {

using namespace detail;

constexpr size_t kHeaderSize = 1000;
constexpr int kMaxNames = 10;
constexpr size_t kNameLen = 20;

// Byte offsets of the v2 header fields.
enum : size_t {
  kOffDim = 6,
  kOffVoxelSize = 12,
  kOffOrigin = 24,
  kOffNScalars = 36,
  kOffScalarNames = 38,
  kOffNProperties = 238,
  kOffPropertyNames = 240,
  kOffVoxToRas = 440,
  kOffVoxelOrder = 948,
  kOffNCount = 988,
  kOffVersion = 992,
  kOffHdrSize = 996,
};

/// Orientation of voxel axes in RAS terms: axis[i] is the RAS axis voxel axis i runs along,
/// flip[i] is +1 when it runs towards R/A/S.
struct Ornt {
  std::array<int, 3> axis{ 0, 1, 2 };
  std::array<int, 3> flip{ 1, 1, 1 };
};

/// nibabel.orientations.io_orientation for a 4x4: the closest shear-free rotation (polar
/// decomposition through the SVD), then the dominant output axis per input axis, greedily.
/// Returns false when an axis cannot be determined (degenerate matrix).
bool ioOrientation(const std::array<double, 16>& aff, Ornt& o)
{
  Eigen::Matrix3d rs;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d col(aff[c], aff[4 + c], aff[8 + c]);
    double zoom = col.norm();
    if (zoom == 0)
      zoom = 1;
    rs.col(c) = col / zoom;
  }
  if (!rs.allFinite())
    return false;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(rs, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  // The header matrix is float32 and nibabel runs the SVD in float32: use that epsilon.
  const double tol = s.maxCoeff() * 3 * std::numeric_limits<float>::epsilon();
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (s[k] > tol)
      r += svd.matrixU().col(k) * svd.matrixV().col(k).transpose();
  for (int in = 0; in < 3; ++in) {
    int best = -1;
    double bestAbs = 0;
    for (int out = 0; out < 3; ++out) {
      const double a = std::fabs(r(out, in));
      if (a > 1e-8 && a > bestAbs) {
        bestAbs = a;
        best = out;
      }
    }
    if (best < 0)
      return false;
    o.axis[in] = best;
    o.flip[in] = r(best, in) < 0 ? -1 : 1;
    r.row(best).setZero();
  }
  return true;
}

bool axcodesToOrnt(const std::string& codes, Ornt& o)
{
  if (codes.size() != 3)
    return false;
  for (int i = 0; i < 3; ++i) {
    switch (codes[i]) {
      case 'L': o.axis[i] = 0; o.flip[i] = -1; break;
      case 'R': o.axis[i] = 0; o.flip[i] = 1; break;
      case 'P': o.axis[i] = 1; o.flip[i] = -1; break;
      case 'A': o.axis[i] = 1; o.flip[i] = 1; break;
      case 'I': o.axis[i] = 2; o.flip[i] = -1; break;
      case 'S': o.axis[i] = 2; o.flip[i] = 1; break;
      default: return false;
    }
  }
  return true;
}

std::string orntToAxcodes(const Ornt& o)
{
  static const char neg[] = "LPI", pos[] = "RAS";
  std::string s;
  for (int i = 0; i < 3; ++i)
    s += o.flip[i] > 0 ? pos[o.axis[i]] : neg[o.axis[i]];
  return s;
}

using Mat4 = Eigen::Matrix4d;

/// nibabel's get_affine_trackvis_to_rasmm. Throws (via the bool) when voxel_order and the
/// matrix cannot be reconciled.
bool trackvisToRas(const std::array<double, 16>& voxToRas, const std::string& voxelOrder,
  const std::array<int, 3>& dims, const std::array<float, 3>& voxelSize, Mat4& out, std::string& why)
{
  Mat4 scale = Mat4::Identity();
  for (int i = 0; i < 3; ++i)
    scale(i, i) = 1.0 / static_cast<double>(voxelSize[i]);
  Mat4 offset = Mat4::Identity();
  for (int i = 0; i < 3; ++i)
    offset(i, 3) = -0.5;

  Ornt headerOrnt, affineOrnt;
  if (!axcodesToOrnt(voxelOrder, headerOrnt)) {
    why = "invalid voxel_order '" + voxelOrder + "'";
    return false;
  }
  if (!ioOrientation(voxToRas, affineOrnt)) {
    why = "vox_to_ras is degenerate (cannot determine the axis directions)";
    return false;
  }
  // ornt_transform(header, affine): where each header axis goes in the affine's order.
  Ornt tr;
  std::array<bool, 3> found{ false, false, false };
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      if (headerOrnt.axis[i] == affineOrnt.axis[j]) {
        tr.axis[i] = j;
        tr.flip[i] = headerOrnt.flip[i] == affineOrnt.flip[j] ? 1 : -1;
        found[i] = true;
        break;
      }
    }
  }
  if (!found[0] || !found[1] || !found[2]) {
    why = "invalid voxel_order '" + voxelOrder + "' (an axis appears twice)";
    return false;
  }
  // inv_ornt_aff: undo the transpose, then undo the flips about the centre of the grid.
  Mat4 reorder = Mat4::Zero();
  Mat4 flip = Mat4::Identity();
  for (int r = 0; r < 3; ++r) {
    reorder(r, tr.axis[r]) = 1;
    const double centre = -(static_cast<double>(dims[r]) - 1.0) / 2.0;
    flip(r, r) = tr.flip[r];
    flip(r, 3) = tr.flip[r] * centre - centre;
  }
  reorder(3, 3) = 1;
  Mat4 v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      v(r, c) = voxToRas[4 * r + c];
  out = v * (flip * reorder) * offset * scale;
  return out.allFinite();
}

struct Slice {
  std::string name;
  int first = 0;
  int count = 0;
};

/// nibabel's decode_value_from_name: "name" is one value, "name\0N" is N values, an empty field
/// is none. Values past the ones named become one array "<prefix>_<first index>".
std::vector<Slice> decodeNames(const uint8_t* fields, int nValues, const char* prefix, const std::string& file,
  ReadReport& rep)
{
  std::vector<Slice> out;
  if (nValues <= 0)
    return out; // names without values are ignored, as nibabel does
  int cpt = 0;
  bool clipped = false;
  for (int i = 0; i < kMaxNames; ++i) {
    std::string s(reinterpret_cast<const char*>(fields + i * kNameLen), kNameLen);
    while (!s.empty() && s.back() == '\0')
      s.pop_back();
    if (s.empty())
      continue;
    std::string name = s;
    long count = 1;
    const size_t nul = s.find('\0');
    if (nul != std::string::npos) {
      name = s.substr(0, nul);
      const std::string num = s.substr(nul + 1);
      if (num.empty() || num.size() > 6 || num.find('\0') != std::string::npos ||
          num.find_first_not_of("0123456789") != std::string::npos)
        throw FormatError(file, std::string("invalid ") + prefix + " name field " + std::to_string(i) +
          " (expected 'name' or 'name\\0count')");
      count = std::stol(num);
    }
    if (count == 0)
      continue;
    if (cpt >= nValues) {
      clipped = true;
      continue;
    }
    const int c = static_cast<int>(std::min<long>(count, nValues - cpt));
    clipped |= c != count;
    out.push_back({ name.empty() ? std::string(prefix) + "_" + std::to_string(cpt) : name, cpt, c });
    cpt += c;
  }
  if (clipped)
    addNote(rep, file + ": " + prefix + " names describe more values than the header's count; extra names ignored");
  // Like nibabel's catch-all "scalars"/"properties" slice, the unnamed rest is one array
  // (also keeps a header claiming 32767 unnamed values from making 32767 arrays).
  if (cpt < nValues)
    out.push_back({ std::string(prefix) + "_" + std::to_string(cpt), cpt, nValues - cpt });
  return out;
}

struct TrkHeader {
  bool swap = false;
  std::array<int, 3> dims{};
  std::array<float, 3> voxelSize{};
  int nScalars = 0;
  int nProperties = 0;
  std::array<double, 16> voxToRas{};
  std::string voxelOrder;
  int32_t nCount = 0;
  int32_t version = 0;
  Mat4 toRas;
};

TrkHeader parseHeader(const uint8_t* h, size_t avail, const std::string& name, ReadReport& rep)
{
  if (avail < kHeaderSize)
    throw FormatError(name, "too small for a TrackVis header (" + std::to_string(avail) + " of 1000 bytes)");
  if (std::memcmp(h, "TRACK", 5) != 0)
    throw FormatError(name, "not a TrackVis .trk file (magic is not 'TRACK')");
  TrkHeader r;
  const int32_t hdrSizeNative = loadI32(h + kOffHdrSize, false);
  if (hdrSizeNative == 1000)
    r.swap = false;
  else if (loadI32(h + kOffHdrSize, true) == 1000)
    r.swap = true; // the header tells the byte order: hdr_size must read as 1000
  else
    throw FormatError(name, "invalid hdr_size " + std::to_string(hdrSizeNative) + " (expected 1000 in either byte order)");
  const bool sw = r.swap;

  for (int i = 0; i < 3; ++i) {
    r.dims[i] = loadI16(h + kOffDim + 2 * i, sw);
    r.voxelSize[i] = loadF32(h + kOffVoxelSize + 4 * i, sw);
    if (!std::isfinite(r.voxelSize[i]) || r.voxelSize[i] == 0.f)
      throw FormatError(name, "invalid voxel_size[" + std::to_string(i) + "] = " + std::to_string(r.voxelSize[i]));
  }
  r.nScalars = loadI16(h + kOffNScalars, sw);
  r.nProperties = loadI16(h + kOffNProperties, sw);
  if (r.nScalars < 0)
    throw FormatError(name, "negative n_scalars " + std::to_string(r.nScalars));
  if (r.nProperties < 0)
    throw FormatError(name, "negative n_properties " + std::to_string(r.nProperties));
  r.nCount = loadI32(h + kOffNCount, sw);
  if (r.nCount < 0)
    throw FormatError(name, "negative n_count " + std::to_string(r.nCount));
  r.version = loadI32(h + kOffVersion, sw);
  if (r.version != 1 && r.version != 2 && r.version != 3)
    throw FormatError(name, "unsupported TrackVis header version " + std::to_string(r.version) + " (expected 1 or 2)");
  if (r.version == 3)
    addNote(rep, name + ": TrackVis v3 header read as v2");

  bool recorded = false;
  if (r.version != 1) {
    for (int i = 0; i < 16; ++i) {
      r.voxToRas[i] = loadF32(h + kOffVoxToRas + 4 * i, sw);
      if (!std::isfinite(r.voxToRas[i]))
        throw FormatError(name, "vox_to_ras holds a non-finite value");
    }
    recorded = r.voxToRas[15] != 0;
  }
  if (!recorded) {
    r.voxToRas = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    addNote(rep, name + (r.version == 1 ? ": TrackVis v1 header has no vox_to_ras; assuming identity"
                                         : ": vox_to_ras not recorded (element [3][3] is 0); assuming identity"));
  }

  const char* vo = reinterpret_cast<const char*>(h + kOffVoxelOrder);
  r.voxelOrder.assign(vo, strnlen(vo, 4));
  for (char& c : r.voxelOrder)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (r.voxelOrder.empty()) {
    r.voxelOrder = "LPS";
    addNote(rep, name + ": voxel_order not set; assuming LPS (TrackVis' default)");
  }
  std::string why;
  if (!trackvisToRas(r.voxToRas, r.voxelOrder, r.dims, r.voxelSize, r.toRas, why))
    throw FormatError(name, why);
  return r;
}

/// Applies the 3x4 affine m to k points at p (stride bytes apart) into out; returns true when a
/// coordinate is NaN/Inf (tested on the exponent bits, before any arithmetic).
template <bool Swap>
bool transformPoints(const uint8_t* p, size_t k, size_t stride, const float* m, float* out)
{
  const float m0 = m[0], m1 = m[1], m2 = m[2], m3 = m[3], m4 = m[4], m5 = m[5], m6 = m[6], m7 = m[7], m8 = m[8],
              m9 = m[9], m10 = m[10], m11 = m[11];
  constexpr uint32_t kExp = 0x7f800000u;
  uint32_t nonFinite = 0;
  for (size_t j = 0; j < k; ++j, p += stride, out += 3) {
    const uint32_t ux = loadU32(p, Swap), uy = loadU32(p + 4, Swap), uz = loadU32(p + 8, Swap);
    nonFinite |= ((ux & kExp) == kExp) | ((uy & kExp) == kExp) | ((uz & kExp) == kExp);
    float x, y, z;
    std::memcpy(&x, &ux, 4);
    std::memcpy(&y, &uy, 4);
    std::memcpy(&z, &uz, 4);
    out[0] = m0 * x + m1 * y + m2 * z + m3;
    out[1] = m4 * x + m5 * y + m6 * z + m7;
    out[2] = m8 * x + m9 * y + m10 * z + m11;
  }
  return nonFinite != 0;
}

Tractogram readTrkSource(ByteSource& src, const std::string& name, const TractogramReadOptions& opt, ReadReport* report)
{
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  const size_t got = src.fill(kHeaderSize);
  const TrkHeader h = parseHeader(src.ptr(), got, name, rep);
  const bool sw = h.swap;
  const std::vector<Slice> scalars = decodeNames(src.ptr() + kOffScalarNames, h.nScalars, "scalar", name, rep);
  const std::vector<Slice> props = decodeNames(src.ptr() + kOffPropertyNames, h.nProperties, "property", name, rep);
  src.consume(kHeaderSize);

  Tractogram t;
  t.reference.valid = true;
  t.reference.voxelToRAS = h.voxToRas;
  t.reference.dimensions = h.dims;
  t.reference.voxelSize = h.voxelSize;

  const size_t recFloats = 3 + static_cast<size_t>(h.nScalars);
  const size_t recBytes = 4 * recFloats;
  const size_t propBytes = 4 * static_cast<size_t>(h.nProperties);
  const uint64_t total = src.totalSize();
  const uint64_t dataBytes = total - kHeaderSize;

  // Reservations are bounded by the bytes present; the header's n_count is only a hint.
  const uint64_t maxPoints = dataBytes / recBytes;
  const uint64_t maxKept = dataBytes / (4 + recBytes + propBytes);
  const size_t streamlineHint = static_cast<size_t>(h.nCount > 0 ? std::min<uint64_t>(h.nCount, maxKept) : 0);
  t.points.reserve(static_cast<size_t>(maxPoints) * 3);
  BackgroundPrefault prefault(t.points.data(), t.points.capacity() * sizeof(float));
  t.offsets.reserve(streamlineHint + 1);
  for (const Slice& s : scalars) {
    NamedArray a;
    a.name = uniqueName(t.pointData, s.name);
    a.components = s.count;
    a.values.reserve(static_cast<size_t>(maxPoints) * s.count);
    t.pointData.push_back(std::move(a));
  }
  for (const Slice& s : props) {
    NamedArray a;
    a.name = uniqueName(t.cellData, s.name);
    a.components = s.count;
    a.values.reserve(streamlineHint * s.count);
    t.cellData.push_back(std::move(a));
  }

  // float32 like nibabel, which casts the affine to float32 and applies it in float32.
  float m[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      m[4 * r + c] = static_cast<float>(h.toRas(r, c));

  const int minPoints = std::max(1, opt.minPoints);
  std::vector<float> propValues(static_cast<size_t>(h.nProperties));
  std::vector<size_t> pdStart(t.pointData.size());
  uint64_t index = 0;
  const bool bounded = h.nCount > 0;
  while (!bounded || index < static_cast<uint64_t>(h.nCount)) {
    const size_t a = src.fill(4);
    if (a == 0)
      break;
    if (a < 4)
      throw FormatError(name, "truncated: the file ends inside the point count of streamline " + std::to_string(index));
    const int32_t n = loadI32(src.ptr(), sw);
    if (n < 0)
      throw FormatError(name, "streamline " + std::to_string(index) + " has a negative point count (" + std::to_string(n) + ")");
    const uint64_t need = 4 + static_cast<uint64_t>(n) * recBytes + propBytes;
    const uint64_t remaining = total - src.position();
    if (need > remaining)
      throw FormatError(name, "truncated: streamline " + std::to_string(index) + " declares " + std::to_string(n) +
        " points (" + std::to_string(need) + " bytes) but only " + std::to_string(remaining) + " bytes remain");
    src.consume(4);

    const size_t p0 = t.points.size();
    prefault.progress(p0 * sizeof(float));
    t.points.resize(p0 + 3 * static_cast<size_t>(n));
    for (size_t k = 0; k < t.pointData.size(); ++k) {
      pdStart[k] = t.pointData[k].values.size();
      t.pointData[k].values.resize(pdStart[k] + static_cast<size_t>(n) * t.pointData[k].components);
    }
    float* out = t.points.data() + p0;
    bool bad = false;
    size_t done = 0;
    while (done < static_cast<size_t>(n)) {
      const size_t av = src.fill(recBytes);
      if (av < recBytes)
        throw FormatError(name, "file shrank while reading streamline " + std::to_string(index));
      const size_t k = std::min(static_cast<size_t>(n) - done, av / recBytes);
      const uint8_t* p = src.ptr();
      bad |= sw ? transformPoints<true>(p, k, recBytes, m, out) : transformPoints<false>(p, k, recBytes, m, out);
      out += 3 * k;
      for (size_t q = 0; q < scalars.size(); ++q) {
        NamedArray& arr = t.pointData[q];
        const size_t c = static_cast<size_t>(arr.components);
        float* dst = arr.values.data() + pdStart[q] + done * c;
        const uint8_t* from = p + 4 * (3 + static_cast<size_t>(scalars[q].first));
        for (size_t j = 0; j < k; ++j, from += recBytes, dst += c)
          for (size_t e = 0; e < c; ++e)
            dst[e] = loadF32(from + 4 * e, sw);
      }
      src.consume(k * recBytes);
      done += k;
    }
    if (propBytes) {
      if (src.fill(propBytes) < propBytes)
        throw FormatError(name, "file shrank while reading streamline " + std::to_string(index));
      for (size_t q = 0; q < propValues.size(); ++q)
        propValues[q] = loadF32(src.ptr() + 4 * q, sw);
      src.consume(propBytes);
    }

    bool keep = false;
    if (n == 0)
      ++rep.droppedEmpty;
    else if (bad) {
      if (!opt.dropNonFinite)
        throw FormatError(name, "streamline " + std::to_string(index) + " has a non-finite coordinate");
      ++rep.droppedNonFinite;
    } else if (n < minPoints)
      ++rep.droppedShort;
    else
      keep = true;
    if (keep) {
      t.offsets.push_back(static_cast<int64_t>(t.points.size() / 3));
      for (size_t q = 0; q < props.size(); ++q)
        for (int c = 0; c < props[q].count; ++c)
          t.cellData[q].values.push_back(propValues[static_cast<size_t>(props[q].first + c)]);
    } else {
      t.points.resize(p0);
      for (size_t k = 0; k < t.pointData.size(); ++k)
        t.pointData[k].values.resize(pdStart[k]);
    }
    ++index;
  }
  if (bounded && index < static_cast<uint64_t>(h.nCount))
    addNote(rep, name + ": header n_count is " + std::to_string(h.nCount) + " but the file holds " +
      std::to_string(index) + " streamlines");
  else if (bounded && src.position() < total)
    addNote(rep, name + ": " + std::to_string(total - src.position()) + " bytes after the " +
      std::to_string(h.nCount) + " streamlines of n_count ignored");
  return t;
}

/// nibabel's encode_value_in_name, truncating the name instead of refusing it.
void encodeName(uint8_t* field, std::string name, int components)
{
  for (char& c : name)
    if (c == '\0')
      c = '_';
  const std::string suffix = components > 1 ? std::to_string(components) : std::string();
  const size_t room = suffix.empty() ? kNameLen : kNameLen - 1 - suffix.size();
  if (name.size() > room)
    name.resize(room);
  std::memset(field, 0, kNameLen);
  std::memcpy(field, name.data(), name.size());
  if (!suffix.empty())
    std::memcpy(field + name.size() + 1, suffix.data(), suffix.size());
}

} // namespace

Tractogram readTrk(const std::string& path, const TractogramReadOptions& opt, ReadReport* report)
{
  ByteSource src(path);
  return readTrkSource(src, path, opt, report);
}

Tractogram readTrkBuffer(const uint8_t* data, size_t size, const std::string& name, const TractogramReadOptions& opt,
  ReadReport* report)
{
  ByteSource src(data, size);
  return readTrkSource(src, name, opt, report);
}

void writeTrk(const std::string& path, const Tractogram& t)
{
  t.validate();
  if (t.pointData.size() > static_cast<size_t>(kMaxNames) || t.cellData.size() > static_cast<size_t>(kMaxNames))
    throw FormatError(path, "a .trk holds at most 10 per-point and 10 per-streamline arrays (got " +
      std::to_string(t.pointData.size()) + " and " + std::to_string(t.cellData.size()) + ")");
  int nScalars = 0, nProperties = 0;
  for (const NamedArray& a : t.pointData)
    nScalars += a.components;
  for (const NamedArray& a : t.cellData)
    nProperties += a.components;
  if (nScalars > 32767 || nProperties > 32767)
    throw FormatError(path, "too many scalar/property values per point/streamline for .trk");
  if (t.numStreamlines() > static_cast<size_t>(std::numeric_limits<int32_t>::max()))
    throw FormatError(path, "too many streamlines for .trk");

  std::array<double, 16> v = t.reference.voxelToRAS;
  std::array<int, 3> dims = t.reference.dimensions;
  std::array<float, 3> vs = t.reference.voxelSize;
  if (!t.reference.valid) {
    std::array<double, 3> lo{ 0, 0, 0 }, hi{ 0, 0, 0 };
    bool any = false;
    for (size_t i = 0; i + 2 < t.points.size(); i += 3) {
      if (!isFinite3(t.points[i], t.points[i + 1], t.points[i + 2]))
        continue;
      for (int c = 0; c < 3; ++c) {
        const double x = t.points[i + c];
        lo[c] = any ? std::min(lo[c], x) : x;
        hi[c] = any ? std::max(hi[c], x) : x;
      }
      any = true;
    }
    v = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    for (int c = 0; c < 3; ++c) {
      const double origin = any ? std::min(0.0, std::floor(lo[c])) : 0.0;
      v[4 * c + 3] = origin;
      vs[c] = 1.f;
      const double extent = any ? std::floor(hi[c] - origin + 0.5) + 1 : 1;
      dims[c] = static_cast<int>(std::min(extent, 40000.0));
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (dims[c] < 1 || dims[c] > 32767)
      throw FormatError(path, "dimension " + std::to_string(dims[c]) + " does not fit a .trk header (1..32767)");
    if (!std::isfinite(vs[c]) || vs[c] == 0.f)
      throw FormatError(path, "invalid voxel size for .trk");
  }
  // The reader sees the float32 matrix: derive everything from the rounded values.
  std::array<double, 16> v32;
  for (int i = 0; i < 16; ++i)
    v32[i] = static_cast<float>(v[i]);
  Ornt o;
  if (!ioOrientation(v32, o))
    throw FormatError(path, "reference vox_to_ras is degenerate");
  const std::string order = orntToAxcodes(o);
  Mat4 toRas;
  std::string why;
  if (!trackvisToRas(v32, order, dims, vs, toRas, why))
    throw FormatError(path, why);
  const Mat4 toVox = toRas.inverse();
  if (!toVox.allFinite())
    throw FormatError(path, "reference vox_to_ras is not invertible");

  uint8_t h[kHeaderSize] = {};
  std::memcpy(h, "TRACK", 5);
  for (int c = 0; c < 3; ++c) {
    storeI16LE(h + kOffDim + 2 * c, static_cast<int16_t>(dims[c]));
    storeF32LE(h + kOffVoxelSize + 4 * c, vs[c]);
    storeF32LE(h + kOffOrigin + 4 * c, 0.f);
  }
  storeI16LE(h + kOffNScalars, static_cast<int16_t>(nScalars));
  storeI16LE(h + kOffNProperties, static_cast<int16_t>(nProperties));
  for (size_t i = 0; i < t.pointData.size(); ++i)
    encodeName(h + kOffScalarNames + i * kNameLen,
      t.pointData[i].name.empty() ? "scalar_" + std::to_string(i) : t.pointData[i].name, t.pointData[i].components);
  for (size_t i = 0; i < t.cellData.size(); ++i)
    encodeName(h + kOffPropertyNames + i * kNameLen,
      t.cellData[i].name.empty() ? "property_" + std::to_string(i) : t.cellData[i].name, t.cellData[i].components);
  for (int i = 0; i < 16; ++i)
    storeF32LE(h + kOffVoxToRas + 4 * i, static_cast<float>(v32[i]));
  std::memcpy(h + kOffVoxelOrder, order.data(), 3);
  storeI32LE(h + kOffNCount, static_cast<int32_t>(t.numStreamlines()));
  storeI32LE(h + kOffVersion, 2);
  storeI32LE(h + kOffHdrSize, 1000);

  FileWriter out(path);
  out.write(h, kHeaderSize);
  double m[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      m[4 * r + c] = toVox(r, c);
  const size_t recBytes = 4 * (3 + static_cast<size_t>(nScalars));
  std::vector<uint8_t> rec;
  for (size_t s = 0; s < t.numStreamlines(); ++s) {
    const size_t b = static_cast<size_t>(t.offsets[s]), e = static_cast<size_t>(t.offsets[s + 1]);
    rec.resize(4 + (e - b) * recBytes + 4 * static_cast<size_t>(nProperties));
    uint8_t* p = rec.data();
    storeI32LE(p, static_cast<int32_t>(e - b));
    p += 4;
    for (size_t i = b; i < e; ++i) {
      const double x = t.points[3 * i], y = t.points[3 * i + 1], z = t.points[3 * i + 2];
      storeF32LE(p, static_cast<float>(m[0] * x + m[1] * y + m[2] * z + m[3]));
      storeF32LE(p + 4, static_cast<float>(m[4] * x + m[5] * y + m[6] * z + m[7]));
      storeF32LE(p + 8, static_cast<float>(m[8] * x + m[9] * y + m[10] * z + m[11]));
      p += 12;
      for (const NamedArray& a : t.pointData)
        for (int c = 0; c < a.components; ++c, p += 4)
          storeF32LE(p, a.values[i * a.components + c]);
    }
    for (const NamedArray& a : t.cellData)
      for (int c = 0; c < a.components; ++c, p += 4)
        storeF32LE(p, a.values[s * a.components + c]);
    out.write(rec.data(), rec.size());
  }
  out.close();
}

} // namespace be
