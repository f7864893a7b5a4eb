// FSL bvals/bvecs I/O, the FSL <-> world direction convention, and HARDI direction sets.
#include "be/GradientTable.h"
#include "be/Error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

// Keep a*b+c as two roundings even where the target has FMA: fused results differ in the
// last bit, and this file promises the same numbers on every platform.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace be {
namespace {

// Vectors shorter than this are "zero" (b=0 rows are often written as 0 0 0, sometimes as
// 1e-17 noise from a tool's float formatting); anything between this and 1-1e-2 is an error.
constexpr double kZeroLength = 1e-6;
constexpr double kUnitTolerance = 1e-2;

struct Row {
  int line = 0;               // 1-based line number in the file, for messages
  std::vector<double> values;
};

std::string formatValue(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

bool isSeparator(char c) {
  // Commas are accepted because spreadsheet exports of gradient tables use them; '\r' covers
  // files written on Windows.
  return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\v' || c == '\f';
}

// Splits into non-blank rows of numbers. std::from_chars is used rather than strtod because it
// ignores the C locale, which a GUI host may have set to one with decimal commas.
std::vector<Row> parseRows(const std::string& text, const std::string& name) {
  std::vector<Row> rows;
  int line = 1;
  size_t pos = 0;
  const size_t n = text.size();
  while (pos <= n) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos)
      eol = n;
    Row row;
    row.line = line;
    size_t i = pos;
    while (i < eol) {
      if (isSeparator(text[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < eol && !isSeparator(text[j]))
        ++j;
      const char* first = text.data() + i;
      const char* last = text.data() + j;
      // from_chars rejects a leading '+', which some writers emit for positive components.
      if (last - first > 1 && *first == '+' && first[1] != '-' && first[1] != '+')
        ++first;
      double v = 0;
      auto res = std::from_chars(first, last, v);
      const std::string token(text.data() + i, j - i);
      const std::string where =
        "line " + std::to_string(line) + ", value " + std::to_string(row.values.size() + 1);
      if (res.ec == std::errc::result_out_of_range)
        throw FormatError(name, where + ": value out of range '" + token + "'");
      if (res.ec != std::errc() || res.ptr != last)
        throw FormatError(name, where + ": non-numeric token '" + token + "'");
      if (!std::isfinite(v))
        throw FormatError(name, where + ": non-finite value '" + token + "'");
      row.values.push_back(v);
      i = j;
    }
    if (!row.values.empty())
      rows.push_back(std::move(row));
    if (eol == n)
      break;
    pos = eol + 1;
    ++line;
  }
  return rows;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FormatError(path, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad())
    throw FormatError(path, "read error");
  return ss.str();
}

// Column-normalised 3x3 of a row-major 4x4; normalising removes the voxel size so only the
// orientation (including any flip) acts on directions.
Eigen::Matrix3d orientation(const std::array<double, 16>& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r(i, j) = m[size_t(4 * i + j)];
  if (!r.allFinite())
    throw std::invalid_argument("voxelToWorld: non-finite matrix entries");
  for (int j = 0; j < 3; ++j) {
    const double len = r.col(j).norm();
    if (!(len > 0))
      throw std::invalid_argument("voxelToWorld: zero column " + std::to_string(j));
    r.col(j) /= len;
  }
  if (std::abs(r.determinant()) < 1e-9)
    throw std::invalid_argument("voxelToWorld: singular 3x3 part");
  return r;
}

std::array<double, 3> normalisedOrZero(const Eigen::Vector3d& v) {
  const double len = v.norm();
  if (!(len > kZeroLength))
    return { 0.0, 0.0, 0.0 };
  return { v.x() / len, v.y() / len, v.z() / len };
}

} // namespace

GradientTable parseFSLGradients(const std::string& bvalsText, const std::string& bvecsText,
  const std::string& bvalsName, const std::string& bvecsName) {
  GradientTable g;

  // bvals: one row. A single column (one value per line) is accepted too since it is
  // unambiguous and some converters write it.
  const std::vector<Row> brows = parseRows(bvalsText, bvalsName);
  if (brows.empty())
    throw FormatError(bvalsName, "no b-values");
  if (brows.size() == 1) {
    g.bvalues = brows[0].values;
  } else {
    for (const Row& r : brows) {
      if (r.values.size() != 1)
        throw FormatError(bvalsName, "expected a single row of b-values, but line " +
            std::to_string(r.line) + " is one of " + std::to_string(brows.size()) +
            " non-blank lines and has " + std::to_string(r.values.size()) + " values");
      g.bvalues.push_back(r.values[0]);
    }
  }
  for (size_t i = 0; i < g.bvalues.size(); ++i)
    if (g.bvalues[i] < 0)
      throw FormatError(bvalsName, "negative b-value " + formatValue(g.bvalues[i]) +
          " at position " + std::to_string(i + 1));

  // bvecs: 3 rows of N (FSL's layout) or N rows of 3. 3x3 is read as 3 rows of N, as FSL does.
  const std::vector<Row> vrows = parseRows(bvecsText, bvecsName);
  if (vrows.empty())
    throw FormatError(bvecsName, "no gradient directions");
  const size_t firstCount = vrows[0].values.size();
  const bool threeRows = vrows.size() == 3;
  if (!threeRows && firstCount != 3)
    throw FormatError(bvecsName, "expected 3 rows or 3 columns, got " +
        std::to_string(vrows.size()) + " rows, the first with " + std::to_string(firstCount) + " values");
  for (const Row& r : vrows)
    if (r.values.size() != firstCount)
      throw FormatError(bvecsName, "ragged rows: line " + std::to_string(r.line) + " has " +
          std::to_string(r.values.size()) + " values but line " + std::to_string(vrows[0].line) +
          " has " + std::to_string(firstCount));
  std::vector<Eigen::Vector3d> raw;
  if (threeRows) {
    for (size_t i = 0; i < firstCount; ++i)
      raw.emplace_back(vrows[0].values[i], vrows[1].values[i], vrows[2].values[i]);
  } else {
    for (const Row& r : vrows)
      raw.emplace_back(r.values[0], r.values[1], r.values[2]);
  }

  if (raw.size() != g.bvalues.size())
    throw FormatError(bvecsName, "has " + std::to_string(raw.size()) + " directions but " +
        bvalsName + " has " + std::to_string(g.bvalues.size()) + " b-values");

  g.directions.resize(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    // The direction of a b=0 volume carries no information (tools write anything there), so it
    // is neither checked nor kept: the header promises zero directions for b=0.
    if (g.bvalues[i] == 0) {
      g.directions[i] = { 0.0, 0.0, 0.0 };
      continue;
    }
    const double len = raw[i].norm();
    if (len <= kZeroLength) {
      g.directions[i] = { 0.0, 0.0, 0.0 };
      continue;
    }
    if (std::abs(len - 1.0) > kUnitTolerance)
      throw FormatError(bvecsName, "direction " + std::to_string(i + 1) + " has length " +
          formatValue(len) + " (expected 0 or 1 within 1e-2)");
    g.directions[i] = { raw[i].x() / len, raw[i].y() / len, raw[i].z() / len };
  }
  return g;
}

GradientTable readFSLGradients(const std::string& bvalsPath, const std::string& bvecsPath) {
  return parseFSLGradients(readFile(bvalsPath), readFile(bvecsPath), bvalsPath, bvecsPath);
}

std::vector<std::array<double, 3>> fslToWorld(const std::vector<std::array<double, 3>>& bvecs,
  const std::array<double, 16>& voxelToWorld) {
  const Eigen::Matrix3d r = orientation(voxelToWorld);
  Eigen::Matrix3d m = r;
  // FSL assumes radiological (left-handed) voxel storage; for a neurological (det > 0) image it
  // stores bvecs with x negated so they stay right in its flipped view.
  if (r.determinant() > 0)
    m.col(0) = -m.col(0);
  std::vector<std::array<double, 3>> out;
  out.reserve(bvecs.size());
  for (const auto& v : bvecs)
    out.push_back(normalisedOrZero(m * Eigen::Vector3d(v[0], v[1], v[2])));
  return out;
}

std::vector<std::array<double, 3>> worldToFSL(const std::vector<std::array<double, 3>>& dirs,
  const std::array<double, 16>& voxelToWorld) {
  const Eigen::Matrix3d r = orientation(voxelToWorld);
  Eigen::Matrix3d m = r;
  if (r.determinant() > 0)
    m.col(0) = -m.col(0);
  // A general inverse rather than the transpose: sheared affines leave r non-orthogonal.
  const Eigen::Matrix3d inv = m.inverse();
  std::vector<std::array<double, 3>> out;
  out.reserve(dirs.size());
  for (const auto& v : dirs)
    out.push_back(normalisedOrZero(inv * Eigen::Vector3d(v[0], v[1], v[2])));
  return out;
}

void writeFSLGradients(const std::string& bvalsPath, const std::string& bvecsPath, const GradientTable& g) {
  if (g.bvalues.size() != g.directions.size())
    throw std::invalid_argument("writeFSLGradients: " + std::to_string(g.bvalues.size()) +
      " b-values but " + std::to_string(g.directions.size()) + " directions");
  // Shortest round-trip formatting: exact on re-read and as short as hand-written tables.
  auto writeText = [](const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out)
      throw FormatError(path, "cannot open file for writing");
    out << text;
    out.flush();
    if (!out)
      throw FormatError(path, "write error");
  };
  std::string bvals;
  for (size_t i = 0; i < g.bvalues.size(); ++i)
    bvals += (i ? " " : "") + formatValue(g.bvalues[i]);
  bvals += '\n';
  std::string bvecs;
  for (int c = 0; c < 3; ++c) {
    for (size_t i = 0; i < g.directions.size(); ++i)
      bvecs += (i ? " " : "") + formatValue(g.directions[i][size_t(c)]);
    bvecs += '\n';
  }
  writeText(bvalsPath, bvals);
  writeText(bvecsPath, bvecs);
}

std::vector<std::array<double, 3>> hemisphereDirections(int n) {
  // The refinement is O(n^2) per iteration: 512 take 0.25 s, 4096 would take ~15 s.
  if (n < 1 || n > 4096)
    throw std::invalid_argument("hemisphereDirections: n must be in [1, 4096], got " + std::to_string(n));

  // Only +, -, *, / and sqrt are used (all correctly rounded in IEEE 754), written out in a
  // fixed evaluation order, and the golden-angle rotation is applied by recurrence from literal
  // constants instead of calling cos/sin: the set is then the same on every platform, and so
  // are phantoms built from it.
  constexpr double kCosGolden = -0.73736887807831990; // cos(pi*(3-sqrt(5)))
  constexpr double kSinGolden = 0.67549029426152364;  // sin(pi*(3-sqrt(5)))
  using V = std::array<double, 3>;
  std::vector<V> p(static_cast<size_t>(n));
  double c = 1.0, s = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = (k + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    const double len = std::sqrt(c * c + s * s); // undo the recurrence's slow drift
    p[size_t(k)] = { rho * (c / len), rho * (s / len), z };
    const double cn = c * kCosGolden - s * kSinGolden;
    s = s * kCosGolden + c * kSinGolden;
    c = cn;
  }

  // Electrostatic repulsion between every point and every other point and its antipode: the
  // antipodal copies make the hemisphere set behave like a full-sphere set (a gradient and its
  // negation measure the same thing), which keeps points near the equator from crowding.
  // Steps are normalised to a fraction of the mean spacing and shrink geometrically, which
  // converges without line searches.
  const int iterations = 300;
  const double spacing = std::sqrt(2.0 * 3.14159265358979323846 / n);
  double step = 0.1 * spacing;
  const double decay = 0.985;
  std::vector<V> force(static_cast<size_t>(n));
  for (int it = 0; it < iterations && n > 1; ++it) {
    for (auto& f : force)
      f = { 0.0, 0.0, 0.0 };
    for (int i = 0; i < n; ++i) {
      const V& pi = p[size_t(i)];
      V& fi = force[size_t(i)];
      for (int j = i + 1; j < n; ++j) {
        const V& pj = p[size_t(j)];
        V& fj = force[size_t(j)];
        const double dx = pi[0] - pj[0], dy = pi[1] - pj[1], dz = pi[2] - pj[2];
        const double ax = pi[0] + pj[0], ay = pi[1] + pj[1], az = pi[2] + pj[2];
        const double d2 = (dx * dx + dy * dy) + dz * dz;
        const double a2 = (ax * ax + ay * ay) + az * az;
        const double id3 = 1.0 / (d2 * std::sqrt(d2)), ia3 = 1.0 / (a2 * std::sqrt(a2));
        // d*id3 pushes i away from j, a*ia3 pushes i away from -j; j gets the mirror image.
        const double fdx = dx * id3, fdy = dy * id3, fdz = dz * id3;
        const double fax = ax * ia3, fay = ay * ia3, faz = az * ia3;
        fi[0] += fdx + fax; fi[1] += fdy + fay; fi[2] += fdz + faz;
        fj[0] += fax - fdx; fj[1] += fay - fdy; fj[2] += faz - fdz;
      }
    }
    double maxF2 = 0;
    for (int i = 0; i < n; ++i) {
      V& f = force[size_t(i)];
      const V& q = p[size_t(i)];
      const double radial = (f[0] * q[0] + f[1] * q[1]) + f[2] * q[2];
      f[0] -= radial * q[0]; f[1] -= radial * q[1]; f[2] -= radial * q[2];
      maxF2 = std::max(maxF2, (f[0] * f[0] + f[1] * f[1]) + f[2] * f[2]);
    }
    if (!(maxF2 > 0))
      break;
    const double scale = step / std::sqrt(maxF2);
    for (int i = 0; i < n; ++i) {
      V& q = p[size_t(i)];
      const V& f = force[size_t(i)];
      const double x = q[0] + scale * f[0], y = q[1] + scale * f[1], z = q[2] + scale * f[2];
      const double len = std::sqrt((x * x + y * y) + z * z);
      q = { x / len, y / len, z / len };
    }
    step *= decay;
  }

  for (V& q : p)
    if (q[2] < 0)
      q = { -q[0], -q[1], -q[2] };
  return p;
}

} // namespace be
