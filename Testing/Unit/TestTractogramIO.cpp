// Tractogram file formats: hand-built byte-exact inputs with coordinates computed by hand,
// round trips, and one test per kind of bad input for each format.
#include "be/Error.h"
#include "be/Tractogram.h"
#include "be/TractogramIO.h"

#include <gtest/gtest.h>
#include <zip.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

std::string tmpPath(const std::string& name)
{
  fs::create_directories(BE_TEST_TMP_DIR);
  return std::string(BE_TEST_TMP_DIR) + "/" + name;
}

void writeFile(const std::string& path, const std::vector<uint8_t>& bytes)
{
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(f.good()) << path;
}

std::vector<uint8_t> readFile(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// Byte builder with an explicit byte order, independent of the host's.
struct Bytes {
  std::vector<uint8_t> b;
  bool bigEndian = false;

  void uint(uint64_t v, int n)
  {
    for (int i = 0; i < n; ++i) {
      const int shift = bigEndian ? 8 * (n - 1 - i) : 8 * i;
      b.push_back(static_cast<uint8_t>(v >> shift));
    }
  }
  void i16(int16_t v) { uint(static_cast<uint16_t>(v), 2); }
  void i32(int32_t v) { uint(static_cast<uint32_t>(v), 4); }
  void u32(uint32_t v) { uint(v, 4); }
  void u64(uint64_t v) { uint(v, 8); }
  void f32(float f)
  {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    uint(u, 4);
  }
  void f64(double d)
  {
    uint64_t u;
    std::memcpy(&u, &d, 8);
    uint(u, 8);
  }
  void str(const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }
  void zeros(size_t n) { b.insert(b.end(), n, 0); }
};

std::string bytesToString(const std::vector<uint8_t>& v) { return std::string(v.begin(), v.end()); }

/// Runs f, expects a FormatError whose message names `file` and contains `needle`.
template <class F>
void expectFormatError(F&& f, const std::string& file, const std::string& needle)
{
  try {
    f();
    ADD_FAILURE() << "no FormatError; expected one mentioning '" << needle << "'";
  } catch (const be::FormatError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << "message '" << msg << "' lacks '" << needle << "'";
  }
}

void expectPoint(const be::Tractogram& t, size_t i, float x, float y, float z, float tol = 1e-5f)
{
  ASSERT_LT(i, t.numPoints());
  EXPECT_NEAR(t.points[3 * i], x, tol) << "point " << i;
  EXPECT_NEAR(t.points[3 * i + 1], y, tol) << "point " << i;
  EXPECT_NEAR(t.points[3 * i + 2], z, tol) << "point " << i;
}

be::Tractogram sampleTractogram()
{
  be::Tractogram t;
  t.points = { 1, 2, 3, 4, 5, 6, /**/ 7, 8, 9, 10, 11, 12, 13, 14, 15, /**/ -1.5f, 0.25f, 100 };
  t.offsets = { 0, 2, 5, 6 };
  return t;
}

// =========================================== tck ============================================

enum class TckDT { F32LE, F32BE, F64LE, F64BE };

const char* tckTypeName(TckDT d)
{
  switch (d) {
    case TckDT::F32LE: return "Float32LE";
    case TckDT::F32BE: return "Float32BE";
    case TckDT::F64LE: return "Float64LE";
    default: return "Float64BE";
  }
}

struct TckSpec {
  TckDT type = TckDT::F32LE;
  std::string datatypeLine; ///< overrides "datatype: <type>" when set ("-" omits it)
  std::string countLine = "count: 2";
  bool withEnd = true;
  long offsetDelta = 0; ///< added to the true data offset in the file: line
  bool omitFile = false;
  std::vector<std::array<float, 3>> triplets;
};

std::vector<uint8_t> makeTck(const TckSpec& s)
{
  std::string head = "mrtrix tracks\n";
  if (s.datatypeLine != "-")
    head += (s.datatypeLine.empty() ? std::string("datatype: ") + tckTypeName(s.type) : s.datatypeLine) + "\n";
  if (!s.countLine.empty())
    head += s.countLine + "\n";
  std::string tail = s.withEnd ? "END\n" : "";
  size_t offset = 0;
  std::string fileLine;
  for (int iter = 0; iter < 4; ++iter) {
    fileLine = s.omitFile ? "" : "file: . " + std::to_string(static_cast<long>(offset) + s.offsetDelta) + "\n";
    offset = head.size() + fileLine.size() + tail.size();
  }
  Bytes b;
  b.bigEndian = s.type == TckDT::F32BE || s.type == TckDT::F64BE;
  b.str(head + fileLine + tail);
  EXPECT_EQ(b.b.size(), offset);
  const bool f64 = s.type == TckDT::F64LE || s.type == TckDT::F64BE;
  for (const auto& p : s.triplets)
    for (float v : p)
      f64 ? b.f64(v) : b.f32(v);
  return b.b;
}

const std::vector<std::array<float, 3>> kTwoStreamlines = {
  { 1, 2, 3 }, { 4, 5, 6 }, { kNaN, kNaN, kNaN }, { 7.5f, -8, 9 }, { 10, 11, 12 }, { 13, 14, -15.25f },
  { kNaN, kNaN, kNaN }, { kInf, kInf, kInf }
};

void expectTwoStreamlines(const be::Tractogram& t)
{
  ASSERT_EQ(t.numStreamlines(), 2u);
  ASSERT_EQ(t.numPoints(), 5u);
  EXPECT_EQ(t.offsets, (std::vector<int64_t>{ 0, 2, 5 }));
  const std::vector<float> expected = { 1, 2, 3, 4, 5, 6, 7.5f, -8, 9, 10, 11, 12, 13, 14, -15.25f };
  EXPECT_EQ(t.points, expected);
  EXPECT_FALSE(t.reference.valid);
  EXPECT_NO_THROW(t.validate());
}

TEST(TckFormat, ReadsEveryDatatypeByteExact)
{
  for (TckDT type : { TckDT::F32LE, TckDT::F32BE, TckDT::F64LE, TckDT::F64BE }) {
    SCOPED_TRACE(tckTypeName(type));
    TckSpec s;
    s.type = type;
    s.triplets = kTwoStreamlines;
    const std::vector<uint8_t> buf = makeTck(s);
    be::ReadReport rep;
    const be::Tractogram t = be::readTckBuffer(buf.data(), buf.size(), "x.tck", {}, &rep);
    expectTwoStreamlines(t);
    EXPECT_EQ(rep.notes, "");
    EXPECT_EQ(rep.droppedEmpty + rep.droppedShort + rep.droppedNonFinite, 0u);

    const std::string path = tmpPath(std::string("dt_") + tckTypeName(type) + ".tck");
    writeFile(path, buf);
    expectTwoStreamlines(be::readTck(path));
  }
}

TEST(TckFormat, LyingCountTrustsDataAndNotesIt)
{
  TckSpec s;
  s.countLine = "count: 0000000007";
  s.triplets = kTwoStreamlines;
  const auto buf = makeTck(s);
  be::ReadReport rep;
  expectTwoStreamlines(be::readTckBuffer(buf.data(), buf.size(), "c.tck", {}, &rep));
  EXPECT_NE(rep.notes.find("count: 7"), std::string::npos) << rep.notes;
  EXPECT_NE(rep.notes.find("2 streamlines"), std::string::npos) << rep.notes;
}

TEST(TckFormat, MissingInfTerminatorAcceptsEof)
{
  TckSpec s;
  s.triplets = kTwoStreamlines;
  s.triplets.pop_back();
  const auto buf = makeTck(s);
  be::ReadReport rep;
  expectTwoStreamlines(be::readTckBuffer(buf.data(), buf.size(), "e.tck", {}, &rep));
  EXPECT_EQ(rep.notes, "");
}

TEST(TckFormat, UnterminatedLastStreamlineIsKeptWithNote)
{
  TckSpec s;
  s.triplets = kTwoStreamlines;
  s.triplets.resize(6); // drop NaN + Inf after the second streamline
  const auto buf = makeTck(s);
  be::ReadReport rep;
  expectTwoStreamlines(be::readTckBuffer(buf.data(), buf.size(), "u.tck", {}, &rep));
  EXPECT_NE(rep.notes.find("not terminated"), std::string::npos) << rep.notes;
}

TEST(TckFormat, BytesAfterEndMarkerAreNoted)
{
  TckSpec s;
  s.triplets = kTwoStreamlines;
  s.triplets.push_back({ 99, 99, 99 });
  const auto buf = makeTck(s);
  be::ReadReport rep;
  expectTwoStreamlines(be::readTckBuffer(buf.data(), buf.size(), "a.tck", {}, &rep));
  EXPECT_NE(rep.notes.find("12 bytes after the end-of-data marker"), std::string::npos) << rep.notes;
}

TEST(TckFormat, MissingDatatypeAssumesFloat32LE)
{
  TckSpec s;
  s.datatypeLine = "-";
  s.triplets = kTwoStreamlines;
  const auto buf = makeTck(s);
  be::ReadReport rep;
  expectTwoStreamlines(be::readTckBuffer(buf.data(), buf.size(), "d.tck", {}, &rep));
  EXPECT_NE(rep.notes.find("Float32LE"), std::string::npos);
}

TEST(TckFormat, BadHeadersRaiseFormatError)
{
  auto read = [](const std::vector<uint8_t>& b) { return be::readTckBuffer(b.data(), b.size(), "bad.tck"); };
  TckSpec s;
  s.triplets = kTwoStreamlines;

  std::vector<uint8_t> wrongMagic = makeTck(s);
  wrongMagic[0] = 'M';
  expectFormatError([&] { read(wrongMagic); }, "bad.tck", "mrtrix tracks");

  const std::string tsf = "mrtrix tracks v2\ndatatype: Float32LE\nfile: . 60\nEND\n";
  expectFormatError([&] { read(std::vector<uint8_t>(tsf.begin(), tsf.end())); }, "bad.tck", "first line");

  TckSpec noEnd = s;
  noEnd.withEnd = false;
  expectFormatError([&] { read(makeTck(noEnd)); }, "bad.tck", "END");

  TckSpec unknownType = s;
  unknownType.datatypeLine = "datatype: Int16LE";
  expectFormatError([&] { read(makeTck(unknownType)); }, "bad.tck", "datatype 'Int16LE'");

  TckSpec pastEof = s;
  pastEof.offsetDelta = 100000;
  expectFormatError([&] { read(makeTck(pastEof)); }, "bad.tck", "past the end");

  TckSpec insideHeader = s;
  insideHeader.offsetDelta = -20;
  expectFormatError([&] { read(makeTck(insideHeader)); }, "bad.tck", "inside the header");

  const std::string otherFile = "mrtrix tracks\ndatatype: Float32LE\nfile: tracks.dat 0\nEND\n";
  expectFormatError([&] { read(std::vector<uint8_t>(otherFile.begin(), otherFile.end())); }, "bad.tck", "separate file");

  const std::string badOffset = "mrtrix tracks\ndatatype: Float32LE\nfile: . 12abc\nEND\n";
  expectFormatError([&] { read(std::vector<uint8_t>(badOffset.begin(), badOffset.end())); }, "bad.tck", "invalid data offset");

  expectFormatError([&] { be::readTckBuffer(nullptr, 0, "empty.tck"); }, "empty.tck", "mrtrix tracks");
  expectFormatError([&] { be::readTck(tmpPath("does_not_exist.tck")); }, tmpPath("does_not_exist.tck"), "cannot open");
}

TEST(TckFormat, TruncatedInsideAPointRaises)
{
  TckSpec s;
  s.triplets = kTwoStreamlines;
  s.triplets.resize(5);
  std::vector<uint8_t> buf = makeTck(s);
  buf.resize(buf.size() - 5);
  expectFormatError([&] { be::readTckBuffer(buf.data(), buf.size(), "t.tck"); }, "t.tck", "truncated");
  const std::string path = tmpPath("truncated.tck");
  writeFile(path, buf);
  expectFormatError([&] { be::readTck(path); }, path, "truncated");
}

TEST(TckFormat, NonFiniteCoordinatesDropOrFail)
{
  TckSpec s;
  s.countLine = "count: 3";
  s.triplets = { { 1, 2, 3 }, { 4, kNaN, 6 }, { kNaN, kNaN, kNaN }, { 1, 1, 1 }, { 2, 2, 2 }, { kNaN, kNaN, kNaN },
    { 5, 5, kInf }, { kNaN, kNaN, kNaN }, { kInf, kInf, kInf } };
  const auto buf = makeTck(s);
  be::ReadReport rep;
  const be::Tractogram t = be::readTckBuffer(buf.data(), buf.size(), "n.tck", {}, &rep);
  ASSERT_EQ(t.numStreamlines(), 1u);
  EXPECT_EQ(t.points, (std::vector<float>{ 1, 1, 1, 2, 2, 2 }));
  EXPECT_EQ(rep.droppedNonFinite, 2u);
  EXPECT_EQ(rep.notes, ""); // count 3 matches the data

  be::TractogramReadOptions strict;
  strict.dropNonFinite = false;
  expectFormatError([&] { be::readTckBuffer(buf.data(), buf.size(), "n.tck", strict); }, "n.tck", "non-finite");
}

TEST(TckFormat, EmptyAndShortStreamlines)
{
  TckSpec s;
  s.countLine = "";
  s.triplets = { { kNaN, kNaN, kNaN }, { 1, 2, 3 }, { kNaN, kNaN, kNaN }, { kNaN, kNaN, kNaN }, { 4, 5, 6 }, { 7, 8, 9 },
    { kNaN, kNaN, kNaN }, { kInf, kInf, kInf } };
  const auto buf = makeTck(s);
  be::ReadReport rep;
  be::Tractogram t = be::readTckBuffer(buf.data(), buf.size(), "s.tck", {}, &rep);
  EXPECT_EQ(t.numStreamlines(), 2u); // the one-point streamline is kept with minPoints=1
  EXPECT_EQ(rep.droppedEmpty, 2u);
  EXPECT_EQ(rep.droppedShort, 0u);

  be::TractogramReadOptions opt;
  opt.minPoints = 2;
  be::ReadReport rep2;
  t = be::readTckBuffer(buf.data(), buf.size(), "s.tck", opt, &rep2);
  ASSERT_EQ(t.numStreamlines(), 1u);
  EXPECT_EQ(t.points, (std::vector<float>{ 4, 5, 6, 7, 8, 9 }));
  EXPECT_EQ(rep2.droppedEmpty, 2u);
  EXPECT_EQ(rep2.droppedShort, 1u);
}

TEST(TckFormat, WriterProducesMrtrixLayout)
{
  be::Tractogram t = sampleTractogram();
  t.offsets = { 0, 2, 2, 5, 6 }; // includes an empty streamline, which is not written
  const std::string path = tmpPath("written.tck");
  be::writeTck(path, t);
  const std::vector<uint8_t> bytes = readFile(path);
  const std::string text = bytesToString(bytes);
  ASSERT_EQ(text.rfind("mrtrix tracks\n", 0), 0u);
  EXPECT_NE(text.find("\ntimestamp: "), std::string::npos);
  EXPECT_NE(text.find("\ndatatype: Float32LE\n"), std::string::npos);
  EXPECT_NE(text.find("\ncount: 0000000003\n"), std::string::npos);
  const size_t endPos = text.find("\nEND\n");
  ASSERT_NE(endPos, std::string::npos);
  const size_t filePos = text.find("\nfile: . ");
  ASSERT_NE(filePos, std::string::npos);
  const size_t offset = std::stoul(text.substr(filePos + 9));
  EXPECT_EQ(offset, endPos + 5);
  // 6 points + 3 NaN separators + the Inf terminator, 12 bytes each.
  ASSERT_EQ(bytes.size(), offset + 12 * 10);
  auto f = [&](size_t k) {
    float v;
    std::memcpy(&v, bytes.data() + offset + 4 * k, 4);
    return v;
  };
  EXPECT_EQ(f(0), 1.f);
  EXPECT_EQ(f(5), 6.f);
  EXPECT_TRUE(std::isnan(f(6)) && std::isnan(f(7)) && std::isnan(f(8)));
  EXPECT_EQ(f(9), 7.f);
  EXPECT_TRUE(std::isinf(f(27)) && std::isinf(f(28)) && std::isinf(f(29)));

  be::ReadReport rep;
  const be::Tractogram back = be::readTck(path, {}, &rep);
  EXPECT_EQ(back.points, t.points);
  EXPECT_EQ(back.offsets, (std::vector<int64_t>{ 0, 2, 5, 6 }));
  EXPECT_EQ(rep.notes, "");
}

TEST(TckFormat, WriterRejectsNonFinite)
{
  be::Tractogram t = sampleTractogram();
  t.points[4] = kNaN;
  const std::string path = tmpPath("nonfinite.tck");
  expectFormatError([&] { be::writeTck(path, t); }, path, "non-finite");
}

TEST(TckFormat, LargeFileStreamsAcrossReadWindows)
{
  // ~3M points (36 MB of data) spans several 8 MiB read windows, with streamlines and
  // triplets straddling window boundaries, and is large enough for the background prefault.
  be::Tractogram t;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> len(1, 400);
  std::uniform_real_distribution<float> coord(-100, 100);
  while (t.numPoints() < 3000000) {
    const int n = len(rng);
    for (int i = 0; i < 3 * n; ++i)
      t.points.push_back(coord(rng));
    t.offsets.push_back(static_cast<int64_t>(t.numPoints()));
  }
  const std::string path = tmpPath("large.tck");
  be::writeTck(path, t);
  be::ReadReport rep;
  const be::Tractogram back = be::readTck(path, {}, &rep);
  EXPECT_EQ(back.offsets, t.offsets);
  EXPECT_TRUE(back.points == t.points);
  EXPECT_EQ(rep.notes, "");
}

// =========================================== trk ============================================

struct TrkHdr {
  std::string magic = "TRACK";
  std::array<int16_t, 3> dims{ 10, 10, 10 };
  std::array<float, 3> vs{ 1, 1, 1 };
  int16_t nScalars = 0;
  std::array<std::string, 10> scalarNames;
  int16_t nProps = 0;
  std::array<std::string, 10> propNames;
  std::array<float, 16> v2r{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  std::string voxelOrder = "RAS";
  int32_t nCount = 0;
  int32_t version = 2;
  int32_t hdrSize = 1000;
  bool bigEndian = false;
};

Bytes trkHeader(const TrkHdr& h)
{
  Bytes b;
  b.bigEndian = h.bigEndian;
  std::string magic = h.magic;
  magic.resize(6, '\0');
  b.str(magic);
  for (int16_t d : h.dims)
    b.i16(d);
  for (float v : h.vs)
    b.f32(v);
  for (int i = 0; i < 3; ++i)
    b.f32(0); // origin: ignored by readers
  b.i16(h.nScalars);
  for (const std::string& n : h.scalarNames) {
    std::string f = n;
    f.resize(20, '\0');
    b.str(f);
  }
  b.i16(h.nProps);
  for (const std::string& n : h.propNames) {
    std::string f = n;
    f.resize(20, '\0');
    b.str(f);
  }
  for (float v : h.v2r)
    b.f32(v);
  b.zeros(444);
  std::string vo = h.voxelOrder;
  vo.resize(4, '\0');
  b.str(vo);
  b.zeros(4 + 24 + 2 + 6);
  b.i32(h.nCount);
  b.i32(h.version);
  b.i32(h.hdrSize);
  EXPECT_EQ(b.b.size(), 1000u);
  return b;
}

/// One track: n points of (x,y,z,scalars...) followed by the properties.
void addTrack(Bytes& b, int32_t n, const std::vector<float>& pointValues, const std::vector<float>& props = {})
{
  b.i32(n);
  for (float v : pointValues)
    b.f32(v);
  for (float v : props)
    b.f32(v);
}

be::Tractogram readTrkBytes(const Bytes& b, be::ReadReport* rep = nullptr, const be::TractogramReadOptions& opt = {})
{
  return be::readTrkBuffer(b.b.data(), b.b.size(), "h.trk", opt, rep);
}

TEST(TrkFormat, RasVoxelOrderScaledAffineBothEndiannesses)
{
  // vox_to_ras = diag(2,3,4) + (10,20,30), voxel size (2,3,4): voxmm p -> voxel p/vs - 0.5.
  // (5,9,2) -> voxel (2, 2.5, 0) -> RAS (14, 27.5, 30); (0,0,0) -> voxel -0.5 -> (9, 18.5, 28).
  for (bool big : { false, true }) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    TrkHdr h;
    h.bigEndian = big;
    h.vs = { 2, 3, 4 };
    h.v2r = { 2, 0, 0, 10, 0, 3, 0, 20, 0, 0, 4, 30, 0, 0, 0, 1 };
    h.nCount = 2;
    Bytes b = trkHeader(h);
    addTrack(b, 2, { 5, 9, 2, 0, 0, 0 });
    addTrack(b, 1, { 2, 1.5f, 4 });
    be::ReadReport rep;
    const be::Tractogram t = readTrkBytes(b, &rep);
    ASSERT_EQ(t.numStreamlines(), 2u);
    EXPECT_EQ(t.offsets, (std::vector<int64_t>{ 0, 2, 3 }));
    expectPoint(t, 0, 14, 27.5f, 30);
    expectPoint(t, 1, 9, 18.5f, 28);
    expectPoint(t, 2, 2 * 0.5f + 10, 3 * 0 + 20, 4 * 0.5f + 30);
    EXPECT_EQ(rep.notes, "");
    EXPECT_TRUE(t.reference.valid);
    EXPECT_EQ(t.reference.dimensions, (std::array<int, 3>{ 10, 10, 10 }));
    EXPECT_EQ(t.reference.voxelSize, (std::array<float, 3>{ 2, 3, 4 }));
    EXPECT_EQ(t.reference.voxelToRAS[3], 10);
    EXPECT_EQ(t.reference.voxelToRAS[5], 3);
  }
}

TEST(TrkFormat, LpsVoxelOrderFlipsAboutGridCentre)
{
  // Identity vox_to_ras is RAS; an LPS header flips x and y about the grid centre:
  // voxel (1,2,3) in a 10x20x30 grid -> (9-1, 19-2, 3) = (8, 17, 3).
  TrkHdr h;
  h.dims = { 10, 20, 30 };
  h.voxelOrder = "LPS";
  Bytes b = trkHeader(h);
  addTrack(b, 1, { 1.5f, 2.5f, 3.5f });
  const be::Tractogram t = readTrkBytes(b);
  ASSERT_EQ(t.numPoints(), 1u);
  expectPoint(t, 0, 8, 17, 3);
}

TEST(TrkFormat, RotatedAffineMatchingAndMismatchedVoxelOrder)
{
  // Columns: i -> +A (x2), j -> -R (x2), k -> +S (x2): axis codes "ALS".
  const std::array<float, 16> v2r = { 0, -2, 0, 50, 2, 0, 0, -10, 0, 0, 2, 5, 0, 0, 0, 1 };
  {
    TrkHdr h;
    h.vs = { 2, 2, 2 };
    h.v2r = v2r;
    h.voxelOrder = "ALS";
    Bytes b = trkHeader(h);
    addTrack(b, 1, { 3, 5, 7 }); // voxel (1,2,3) -> (-4+50, 2-10, 6+5)
    expectPoint(readTrkBytes(b), 0, 46, -8, 11);
  }
  {
    // Header says RAS, the matrix says ALS: nibabel re-orders voxel (v0,v1,v2) of the RAS
    // header into (dims0-1-v1, v0, v2) before applying vox_to_ras. With dims (10,12,14):
    // voxel (1,2,3) -> (7,1,3) -> (-2+50, 14-10, 6+5).
    TrkHdr h;
    h.dims = { 10, 12, 14 };
    h.vs = { 2, 2, 2 };
    h.v2r = v2r;
    h.voxelOrder = "RAS";
    Bytes b = trkHeader(h);
    addTrack(b, 1, { 3, 5, 7 });
    expectPoint(readTrkBytes(b), 0, 48, 4, 11);
  }
}

TEST(TrkFormat, V1AndUnrecordedAffineUseIdentity)
{
  // v1: the vox_to_ras bytes are not part of the header (garbage here) -> identity.
  TrkHdr h;
  h.version = 1;
  h.vs = { 2, 2, 2 };
  h.v2r = { 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5 };
  Bytes b = trkHeader(h);
  addTrack(b, 1, { 5, 9, 2 }); // voxel (2, 4, 0.5)
  be::ReadReport rep;
  be::Tractogram t = readTrkBytes(b, &rep);
  expectPoint(t, 0, 2, 4, 0.5f);
  EXPECT_NE(rep.notes.find("v1"), std::string::npos) << rep.notes;
  EXPECT_EQ(t.reference.voxelToRAS[0], 1);
  EXPECT_EQ(t.reference.voxelToRAS[1], 0);

  TrkHdr h2 = h;
  h2.version = 2;
  h2.v2r = {}; // [3][3] == 0: not recorded
  Bytes b2 = trkHeader(h2);
  addTrack(b2, 1, { 5, 9, 2 });
  be::ReadReport rep2;
  t = readTrkBytes(b2, &rep2);
  expectPoint(t, 0, 2, 4, 0.5f);
  EXPECT_NE(rep2.notes.find("not recorded"), std::string::npos) << rep2.notes;
}

TEST(TrkFormat, EmptyVoxelOrderMeansLps)
{
  TrkHdr h;
  h.dims = { 10, 20, 30 };
  h.voxelOrder = "";
  Bytes b = trkHeader(h);
  addTrack(b, 1, { 1.5f, 2.5f, 3.5f });
  be::ReadReport rep;
  expectPoint(readTrkBytes(b, &rep), 0, 8, 17, 3);
  EXPECT_NE(rep.notes.find("LPS"), std::string::npos);
}

TEST(TrkFormat, ScalarsAndPropertiesWithNibabelNameEncoding)
{
  TrkHdr h;
  h.nScalars = 5; // fa (1) + rgb (3) + one unnamed
  h.scalarNames[0] = "fa";
  h.scalarNames[1] = std::string("rgb\0" "3", 5);
  h.nProps = 3; // "len" + 2 unnamed values, which become one 2-component array
  h.propNames[0] = "len";
  h.nCount = 2;
  Bytes b = trkHeader(h);
  addTrack(b, 2, { 0.5f, 0.5f, 0.5f, 0.1f, 1, 2, 3, 9, /**/ 1.5f, 0.5f, 0.5f, 0.2f, 4, 5, 6, 8 }, { 42, 7, 6 });
  addTrack(b, 1, { 0.5f, 0.5f, 0.5f, 0.3f, 7, 8, 9, 7 }, { 43, 5, 4 });
  const be::Tractogram t = readTrkBytes(b);
  ASSERT_EQ(t.numStreamlines(), 2u);
  expectPoint(t, 0, 0, 0, 0);
  expectPoint(t, 1, 1, 0, 0);
  ASSERT_EQ(t.pointData.size(), 3u);
  EXPECT_EQ(t.pointData[0].name, "fa");
  EXPECT_EQ(t.pointData[0].components, 1);
  EXPECT_EQ(t.pointData[0].values, (std::vector<float>{ 0.1f, 0.2f, 0.3f }));
  EXPECT_EQ(t.pointData[1].name, "rgb");
  EXPECT_EQ(t.pointData[1].components, 3);
  EXPECT_EQ(t.pointData[1].values, (std::vector<float>{ 1, 2, 3, 4, 5, 6, 7, 8, 9 }));
  EXPECT_EQ(t.pointData[2].name, "scalar_4");
  EXPECT_EQ(t.pointData[2].values, (std::vector<float>{ 9, 8, 7 }));
  ASSERT_EQ(t.cellData.size(), 2u);
  EXPECT_EQ(t.cellData[0].name, "len");
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 42, 43 }));
  EXPECT_EQ(t.cellData[1].name, "property_1");
  EXPECT_EQ(t.cellData[1].components, 2);
  EXPECT_EQ(t.cellData[1].values, (std::vector<float>{ 7, 6, 5, 4 }));
  EXPECT_NO_THROW(t.validate());
}

TEST(TrkFormat, UnnamedScalarsBecomeOneArray)
{
  TrkHdr h;
  h.nScalars = 2;
  h.nProps = 1;
  Bytes b = trkHeader(h);
  addTrack(b, 1, { 0.5f, 0.5f, 0.5f, 3, 4 }, { 9 });
  const be::Tractogram t = readTrkBytes(b);
  ASSERT_EQ(t.pointData.size(), 1u);
  EXPECT_EQ(t.pointData[0].name, "scalar_0");
  EXPECT_EQ(t.pointData[0].components, 2);
  EXPECT_EQ(t.pointData[0].values, (std::vector<float>{ 3, 4 }));
  ASSERT_EQ(t.cellData.size(), 1u);
  EXPECT_EQ(t.cellData[0].name, "property_0");
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 9 }));
}

TEST(TrkFormat, NCountZeroReadsToEofAndLyingCountsAreNoted)
{
  auto build = [](int32_t nCount) {
    TrkHdr h;
    h.nCount = nCount;
    Bytes b = trkHeader(h);
    for (int i = 0; i < 3; ++i)
      addTrack(b, 2, { 0.5f, 0.5f, 0.5f, 1.5f, 1.5f, 1.5f });
    return b;
  };
  be::ReadReport rep;
  EXPECT_EQ(readTrkBytes(build(0), &rep).numStreamlines(), 3u);
  EXPECT_EQ(rep.notes, "");

  be::ReadReport more;
  EXPECT_EQ(readTrkBytes(build(5), &more).numStreamlines(), 3u);
  EXPECT_NE(more.notes.find("n_count is 5 but the file holds 3"), std::string::npos) << more.notes;

  be::ReadReport fewer; // like nibabel, stop after n_count streamlines
  EXPECT_EQ(readTrkBytes(build(2), &fewer).numStreamlines(), 2u);
  EXPECT_NE(fewer.notes.find("28 bytes after the 2 streamlines"), std::string::npos) << fewer.notes;
}

TEST(TrkFormat, BadHeadersRaiseFormatError)
{
  auto expectBad = [](const TrkHdr& h, const std::string& needle, bool withTrack = true) {
    Bytes b = trkHeader(h);
    if (withTrack)
      addTrack(b, 1, { 1, 1, 1 });
    expectFormatError([&] { readTrkBytes(b); }, "h.trk", needle);
  };
  TrkHdr h;
  h.magic = "TRACX";
  expectBad(h, "magic");
  h = TrkHdr();
  h.hdrSize = 999;
  expectBad(h, "hdr_size 999");
  h = TrkHdr();
  h.version = 7;
  expectBad(h, "version 7");
  h = TrkHdr();
  h.nScalars = -1;
  expectBad(h, "negative n_scalars");
  h = TrkHdr();
  h.nProps = -3;
  expectBad(h, "negative n_properties");
  h = TrkHdr();
  h.nCount = -1;
  expectBad(h, "negative n_count");
  h = TrkHdr();
  h.vs = { 1, 0, 1 };
  expectBad(h, "voxel_size");
  h = TrkHdr();
  h.v2r = { 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 1 };
  expectBad(h, "degenerate");
  h = TrkHdr();
  h.voxelOrder = "XYZ";
  expectBad(h, "voxel_order 'XYZ'");
  h = TrkHdr();
  h.voxelOrder = "LLS";
  expectBad(h, "appears twice");
  h = TrkHdr();
  h.nScalars = 1;
  h.scalarNames[0] = std::string("a\0x", 3);
  expectBad(h, "scalar name field 0");

  std::vector<uint8_t> small(999, 0);
  std::memcpy(small.data(), "TRACK", 5);
  expectFormatError([&] { be::readTrkBuffer(small.data(), small.size(), "small.trk"); }, "small.trk", "too small");
  expectFormatError([&] { be::readTrk(tmpPath("missing.trk")); }, tmpPath("missing.trk"), "cannot open");
}

TEST(TrkFormat, TruncatedAndLyingPointCountsRaise)
{
  TrkHdr h;
  h.nScalars = 1;
  h.nProps = 1;
  {
    Bytes b = trkHeader(h);
    addTrack(b, 2, { 1, 1, 1, 0, 2, 2, 2, 0 }, { 5 });
    b.b.resize(b.b.size() - 3); // cut inside the properties
    expectFormatError([&] { readTrkBytes(b); }, "h.trk", "truncated");
    const std::string path = tmpPath("truncated.trk");
    writeFile(path, b.b);
    expectFormatError([&] { be::readTrk(path); }, path, "truncated");
  }
  {
    Bytes b = trkHeader(h);
    addTrack(b, 1000000000, { 1, 1, 1, 0 }, { 5 }); // n_points lies: must fail before allocating
    expectFormatError([&] { readTrkBytes(b); }, "h.trk", "declares 1000000000 points");
  }
  {
    Bytes b = trkHeader(h);
    addTrack(b, -4, {});
    expectFormatError([&] { readTrkBytes(b); }, "h.trk", "negative point count");
  }
  {
    Bytes b = trkHeader(h);
    addTrack(b, 1, { 1, 1, 1, 0 }, { 5 });
    b.b.push_back(0); // 1..3 stray bytes where a point count should be
    b.b.push_back(0);
    expectFormatError([&] { readTrkBytes(b); }, "h.trk", "point count of streamline 1");
  }
}

TEST(TrkFormat, NonFiniteEmptyAndShortStreamlines)
{
  TrkHdr h;
  h.nScalars = 1;
  h.nProps = 1;
  Bytes b = trkHeader(h);
  addTrack(b, 2, { 0.5f, 0.5f, 0.5f, 1, kNaN, 0.5f, 0.5f, 2 }, { 10 }); // dropped: NaN
  addTrack(b, 0, {}, { 20 });                                          // dropped: empty
  addTrack(b, 1, { 1.5f, 0.5f, 0.5f, 3 }, { 30 });                     // short if minPoints=2
  addTrack(b, 2, { 2.5f, 0.5f, 0.5f, 4, 3.5f, 0.5f, 0.5f, 5 }, { 40 }); // kept
  addTrack(b, 1, { kInf, 0.5f, 0.5f, 6 }, { 50 });                     // dropped: Inf

  be::ReadReport rep;
  be::Tractogram t = readTrkBytes(b, &rep);
  EXPECT_EQ(t.numStreamlines(), 2u);
  EXPECT_EQ(rep.droppedNonFinite, 2u);
  EXPECT_EQ(rep.droppedEmpty, 1u);
  EXPECT_EQ(t.pointData[0].values, (std::vector<float>{ 3, 4, 5 }));
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 30, 40 }));

  be::TractogramReadOptions opt;
  opt.minPoints = 2;
  be::ReadReport rep2;
  t = readTrkBytes(b, &rep2, opt);
  ASSERT_EQ(t.numStreamlines(), 1u);
  EXPECT_EQ(rep2.droppedShort, 1u);
  expectPoint(t, 0, 2, 0, 0);
  expectPoint(t, 1, 3, 0, 0);
  EXPECT_EQ(t.pointData[0].values, (std::vector<float>{ 4, 5 }));
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 40 }));
  EXPECT_NO_THROW(t.validate());

  opt.dropNonFinite = false;
  expectFormatError([&] { readTrkBytes(b, nullptr, opt); }, "h.trk", "streamline 0 has a non-finite");
}

void expectSameArrays(const std::vector<be::NamedArray>& a, const std::vector<be::NamedArray>& b)
{
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].components, b[i].components);
    EXPECT_EQ(a[i].values, b[i].values) << a[i].name;
  }
}

be::Tractogram sampleWithData()
{
  be::Tractogram t = sampleTractogram();
  t.pointData.push_back({ "fa", 1, { 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f } });
  be::NamedArray dir{ "direction", 3, {} };
  for (int i = 0; i < 18; ++i)
    dir.values.push_back(static_cast<float>(i) * 0.5f);
  t.pointData.push_back(dir);
  t.cellData.push_back({ "weight", 1, { 1.5f, 2.5f, 3.5f } });
  t.cellData.push_back({ "color", 3, { 1, 0, 0, 0, 1, 0, 0, 0, 1 } });
  return t;
}

TEST(TrkFormat, RoundTripWithReferenceAndData)
{
  be::Tractogram t = sampleWithData();
  t.reference.valid = true;
  t.reference.voxelToRAS = { 0, -2, 0, 50, 2, 0, 0, -10, 0, 0, 2, 5, 0, 0, 0, 1 };
  t.reference.dimensions = { 40, 50, 60 };
  t.reference.voxelSize = { 2, 2, 2 };
  const std::string path = tmpPath("roundtrip.trk");
  be::writeTrk(path, t);

  const std::vector<uint8_t> bytes = readFile(path);
  ASSERT_GE(bytes.size(), 1000u);
  EXPECT_EQ(std::string(bytes.begin() + 948, bytes.begin() + 951), "ALS");
  int32_t hdrSize, version, nCount;
  std::memcpy(&nCount, bytes.data() + 988, 4);
  std::memcpy(&version, bytes.data() + 992, 4);
  std::memcpy(&hdrSize, bytes.data() + 996, 4);
  EXPECT_EQ(hdrSize, 1000);
  EXPECT_EQ(version, 2);
  EXPECT_EQ(nCount, 3);
  // "direction" carries its component count the nibabel way.
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data()) + 58, 12), std::string("direction\0" "3\0", 12));

  be::ReadReport rep;
  const be::Tractogram back = be::readTrk(path, {}, &rep);
  EXPECT_EQ(rep.notes, "");
  EXPECT_EQ(back.offsets, t.offsets);
  ASSERT_EQ(back.points.size(), t.points.size());
  for (size_t i = 0; i < t.points.size(); ++i)
    EXPECT_NEAR(back.points[i], t.points[i], 1e-4f) << i;
  expectSameArrays(back.pointData, t.pointData);
  expectSameArrays(back.cellData, t.cellData);
  EXPECT_TRUE(back.reference.valid);
  EXPECT_EQ(back.reference.voxelToRAS, t.reference.voxelToRAS);
  EXPECT_EQ(back.reference.dimensions, t.reference.dimensions);
  EXPECT_EQ(back.reference.voxelSize, t.reference.voxelSize);

  // The on-disk voxmm value of point 0 (1,2,3): inverse of RAS = V*(p/2 - 0.5):
  // voxel = (( y+10)/2, (50-x)/2, (z-5)/2) = (6, 24.5, -1) -> voxmm = 2*(voxel+0.5) = (13, 50, -1).
  float vx[3];
  std::memcpy(vx, bytes.data() + 1004, 12);
  EXPECT_NEAR(vx[0], 13, 1e-4);
  EXPECT_NEAR(vx[1], 50, 1e-4);
  EXPECT_NEAR(vx[2], -1, 1e-4);
}

TEST(TrkFormat, RoundTripWithoutReference)
{
  // Negative coordinates: the identity grid is shifted to floor(min) so all points are inside.
  be::Tractogram t = sampleTractogram();
  const std::string path = tmpPath("noref.trk");
  be::writeTrk(path, t);
  const be::Tractogram back = be::readTrk(path);
  ASSERT_EQ(back.points.size(), t.points.size());
  for (size_t i = 0; i < t.points.size(); ++i)
    EXPECT_NEAR(back.points[i], t.points[i], 1e-4f) << i;
  EXPECT_TRUE(back.reference.valid);
  EXPECT_EQ(back.reference.voxelToRAS[3], -2); // floor(-1.5)
  EXPECT_EQ(back.reference.voxelToRAS[7], 0);
  EXPECT_EQ(back.reference.voxelToRAS[0], 1);
  EXPECT_EQ(back.reference.voxelSize, (std::array<float, 3>{ 1, 1, 1 }));
  EXPECT_EQ(back.reference.dimensions, (std::array<int, 3>{ 16, 15, 101 }));

  // Non-negative points: a plain identity reference.
  be::Tractogram pos = sampleTractogram();
  pos.points[15] = 1.5f;
  be::writeTrk(path, pos);
  const be::Tractogram back2 = be::readTrk(path);
  EXPECT_EQ(back2.reference.voxelToRAS, (std::array<double, 16>{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 }));
  EXPECT_EQ(back2.reference.dimensions, (std::array<int, 3>{ 14, 15, 101 }));
}

TEST(TrkFormat, WriterLimits)
{
  be::Tractogram t = sampleTractogram();
  for (int i = 0; i < 11; ++i)
    t.cellData.push_back({ "p" + std::to_string(i), 1, { 0, 0, 0 } });
  const std::string path = tmpPath("limits.trk");
  expectFormatError([&] { be::writeTrk(path, t); }, path, "at most 10");
}

TEST(TrkFormat, LargeFileStreamsAcrossReadWindows)
{
  be::Tractogram t;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> len(1, 300);
  std::uniform_real_distribution<float> coord(0, 200);
  be::NamedArray fa{ "fa", 1, {} };
  be::NamedArray w{ "w", 1, {} };
  while (t.numPoints() < 1500000) {
    const int n = len(rng);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c)
        t.points.push_back(coord(rng));
      fa.values.push_back(static_cast<float>(t.numPoints() % 1000));
    }
    t.offsets.push_back(static_cast<int64_t>(t.numPoints()));
    w.values.push_back(static_cast<float>(n));
  }
  t.pointData.push_back(fa);
  t.cellData.push_back(w);
  const std::string path = tmpPath("large.trk");
  be::writeTrk(path, t);
  const be::Tractogram back = be::readTrk(path);
  EXPECT_EQ(back.offsets, t.offsets);
  ASSERT_EQ(back.points.size(), t.points.size());
  float maxErr = 0;
  for (size_t i = 0; i < t.points.size(); ++i)
    maxErr = std::max(maxErr, std::fabs(back.points[i] - t.points[i]));
  EXPECT_LT(maxErr, 1e-4f);
  expectSameArrays(back.pointData, t.pointData);
  expectSameArrays(back.cellData, t.cellData);
}

// =========================================== trx ============================================

struct ZipItem {
  std::string name;
  std::vector<uint8_t> data;
};

void makeZip(const std::string& path, const std::vector<ZipItem>& items, bool deflate = false)
{
  fs::remove(path);
  int err = 0;
  zip_t* za = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(za, nullptr);
  for (const ZipItem& it : items) {
    zip_source_t* src = zip_source_buffer(za, it.data.data(), it.data.size(), 0);
    ASSERT_NE(src, nullptr);
    const zip_int64_t idx = zip_file_add(za, it.name.c_str(), src, ZIP_FL_OVERWRITE);
    ASSERT_GE(idx, 0) << zip_strerror(za);
    zip_set_file_compression(za, static_cast<zip_uint64_t>(idx), deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
  }
  ASSERT_EQ(zip_close(za), 0);
}

std::vector<uint8_t> toBytes(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

std::string trxHeaderJson(uint64_t nbStreamlines, uint64_t nbVertices)
{
  return "{\"DIMENSIONS\": [20, 30, 40], \"VOXEL_TO_RASMM\": [[1.5, 0.0, 0.0, -10.0], [0.0, 2.0, 0.0, -20.0], "
         "[0.0, 0.0, 2.5, -30.0], [0.0, 0.0, 0.0, 1.0]], \"NB_STREAMLINES\": " +
    std::to_string(nbStreamlines) + ", \"NB_VERTICES\": " + std::to_string(nbVertices) + "}";
}

// 3 streamlines: 2 + 3 + 1 points, coordinates exactly representable as float16.
const std::vector<float> kTrxPoints = { 1, 2, 3, 4, 5, 6, /**/ -1.5f, 0.25f, 1024, 7, 8, 9, 10, 11, 12, /**/ 0.5f, -0.125f, 2048 };

std::vector<uint8_t> positionsBytes(const std::string& dtype, const std::vector<float>& pts = kTrxPoints)
{
  Bytes b;
  for (float v : pts) {
    if (dtype == "float32")
      b.f32(v);
    else if (dtype == "float64")
      b.f64(v);
    else { // float16 by hand for exactly representable values (tests the reader, not this)
      if (std::isnan(v)) {
        b.uint(0x7e00, 2);
        continue;
      }
      uint16_t h = 0;
      if (v != 0) {
        const float a = std::fabs(v);
        int e = static_cast<int>(std::floor(std::log2(a)));
        const float m = a / std::ldexp(1.0f, e) - 1.0f;
        h = static_cast<uint16_t>(((e + 15) << 10) | static_cast<int>(std::lround(m * 1024)));
        if (v < 0)
          h |= 0x8000;
      }
      b.uint(h, 2);
    }
  }
  return b.b;
}

std::vector<uint8_t> offsetsBytes(const std::vector<uint64_t>& offs, int bytes)
{
  Bytes b;
  for (uint64_t o : offs)
    b.uint(o, bytes);
  return b.b;
}

std::vector<ZipItem> basicTrx(const std::string& posType = "float32", bool sentinel = false, int offBytes = 8)
{
  std::vector<uint64_t> offs = { 0, 2, 5 };
  if (sentinel)
    offs.push_back(6);
  return { { "header.json", toBytes(trxHeaderJson(3, 6)) }, { "positions.3." + posType, positionsBytes(posType) },
    { offBytes == 8 ? "offsets.uint64" : "offsets.uint32", offsetsBytes(offs, offBytes) } };
}

void expectTrxBasics(const be::Tractogram& t)
{
  ASSERT_EQ(t.numStreamlines(), 3u);
  EXPECT_EQ(t.offsets, (std::vector<int64_t>{ 0, 2, 5, 6 }));
  EXPECT_EQ(t.points, kTrxPoints);
  EXPECT_TRUE(t.reference.valid);
  EXPECT_EQ(t.reference.dimensions, (std::array<int, 3>{ 20, 30, 40 }));
  EXPECT_EQ(t.reference.voxelSize, (std::array<float, 3>{ 1.5f, 2, 2.5f }));
  EXPECT_EQ(t.reference.voxelToRAS[3], -10);
  EXPECT_EQ(t.reference.voxelToRAS[10], 2.5);
  EXPECT_NO_THROW(t.validate());
}

TEST(TrxFormat, ReadsFloat16Float32Float64Positions)
{
  int k = 0;
  for (const std::string type : { "float16", "float32", "float64" }) {
    for (bool sentinel : { false, true }) {
      SCOPED_TRACE(type + (sentinel ? " with sentinel" : " without sentinel"));
      const std::string path = tmpPath("pos" + std::to_string(k++) + ".trx");
      makeZip(path, basicTrx(type, sentinel, sentinel ? 4 : 8));
      be::ReadReport rep;
      expectTrxBasics(be::readTrx(path, {}, &rep));
      EXPECT_EQ(rep.notes, "");
    }
  }
}

TEST(TrxFormat, ReadsFromBufferAndDeflatedZip)
{
  const std::string path = tmpPath("deflate.trx");
  makeZip(path, basicTrx("float32"), /*deflate=*/true);
  const std::vector<uint8_t> bytes = readFile(path);
  expectTrxBasics(be::readTrxBuffer(bytes.data(), bytes.size(), "mem.trx"));
  expectTrxBasics(be::readTrx(path));
  expectTrxBasics(be::readTractogram(path));
}

TEST(TrxFormat, DpsDpvAndGroups)
{
  std::vector<ZipItem> items = basicTrx("float32");
  Bytes weight; // dps without a component count: 1 component
  for (float v : { 0.5f, 1.5f, 2.5f })
    weight.f32(v);
  Bytes color; // dps 3 x uint8
  for (int v : { 255, 0, 0, 0, 255, 0, 0, 0, 255 })
    color.uint(static_cast<uint64_t>(v), 1);
  Bytes fa; // dpv float16: 0.5, 0.25, 1, 2, 0.75, 1.5
  for (uint16_t h : { 0x3800, 0x3400, 0x3c00, 0x4000, 0x3a00, 0x3e00 })
    fa.uint(h, 2);
  Bytes dir; // dpv 2 x float64
  for (int i = 0; i < 12; ++i)
    dir.f64(i * 0.25);
  Bytes cst; // streamlines 0 and 2
  cst.u32(0);
  cst.u32(2);
  items.push_back({ "dps/weight.float32", weight.b });
  items.push_back({ "dps/color.3.uint8", color.b });
  items.push_back({ "dps/algo.json", toBytes("{}") });
  items.push_back({ "dpv/fa.float16", fa.b });
  items.push_back({ "dpv/dir.2.float64", dir.b });
  items.push_back({ "groups/CST.uint32", cst.b });
  items.push_back({ "dpg/CST/mean_fa.float32", weight.b });
  const std::string path = tmpPath("arrays.trx");
  makeZip(path, items);

  be::ReadReport rep;
  const be::Tractogram t = be::readTrx(path, {}, &rep);
  expectTrxBasics(t);
  ASSERT_EQ(t.cellData.size(), 3u);
  EXPECT_EQ(t.cellData[0].name, "color");
  EXPECT_EQ(t.cellData[0].components, 3);
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 255, 0, 0, 0, 255, 0, 0, 0, 255 }));
  EXPECT_EQ(t.cellData[1].name, "weight");
  EXPECT_EQ(t.cellData[1].components, 1);
  EXPECT_EQ(t.cellData[1].values, (std::vector<float>{ 0.5f, 1.5f, 2.5f }));
  EXPECT_EQ(t.cellData[2].name, "group_CST");
  EXPECT_EQ(t.cellData[2].values, (std::vector<float>{ 1, 0, 1 }));
  ASSERT_EQ(t.pointData.size(), 2u);
  EXPECT_EQ(t.pointData[0].name, "dir");
  EXPECT_EQ(t.pointData[0].components, 2);
  EXPECT_EQ(t.pointData[0].values[11], 2.75f);
  EXPECT_EQ(t.pointData[1].name, "fa");
  EXPECT_EQ(t.pointData[1].values, (std::vector<float>{ 0.5f, 0.25f, 1, 2, 0.75f, 1.5f }));
  EXPECT_NE(rep.notes.find("algo.json ignored"), std::string::npos) << rep.notes;
  EXPECT_NE(rep.notes.find("dpg"), std::string::npos) << rep.notes;

  // The same layout as a plain directory.
  const std::string dir2 = tmpPath("arrays_dir.trx");
  fs::remove_all(dir2);
  for (const ZipItem& it : items) {
    fs::create_directories(fs::path(dir2 + "/" + it.name).parent_path());
    writeFile(dir2 + "/" + it.name, it.data);
  }
  const be::Tractogram td = be::readTrx(dir2);
  expectTrxBasics(td);
  EXPECT_EQ(td.cellData.size(), 3u);
  EXPECT_EQ(td.pointData.size(), 2u);
  expectTrxBasics(be::readTractogram(dir2 + "/"));
}

TEST(TrxFormat, DropsStreamlinesAndCompactsArrays)
{
  // 4 streamlines: [0,2) fine, [2,2) empty, [2,5) with a NaN, [5,6) single point.
  std::vector<float> pts = kTrxPoints;
  pts[7] = kNaN; // point 2 (streamline 2)
  Bytes dps;
  for (float v : { 10.f, 20.f, 30.f, 40.f })
    dps.f32(v);
  Bytes dpv;
  for (int i = 0; i < 6; ++i)
    dpv.f32(static_cast<float>(i));
  const std::vector<ZipItem> items = { { "header.json", toBytes(trxHeaderJson(4, 6)) },
    { "positions.3.float32", positionsBytes("float32", pts) }, { "offsets.uint32", offsetsBytes({ 0, 2, 2, 5, 6 }, 4) },
    { "dps/w.float32", dps.b }, { "dpv/i.float32", dpv.b } };
  const std::string path = tmpPath("drop.trx");
  makeZip(path, items);

  be::ReadReport rep;
  be::Tractogram t = be::readTrx(path, {}, &rep);
  EXPECT_EQ(rep.droppedEmpty, 1u);
  EXPECT_EQ(rep.droppedNonFinite, 1u);
  ASSERT_EQ(t.numStreamlines(), 2u);
  EXPECT_EQ(t.offsets, (std::vector<int64_t>{ 0, 2, 3 }));
  EXPECT_EQ(t.points, (std::vector<float>{ 1, 2, 3, 4, 5, 6, 0.5f, -0.125f, 2048 }));
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 10, 40 }));
  EXPECT_EQ(t.pointData[0].values, (std::vector<float>{ 0, 1, 5 }));
  EXPECT_NO_THROW(t.validate());

  be::TractogramReadOptions opt;
  opt.minPoints = 2;
  be::ReadReport rep2;
  t = be::readTrx(path, opt, &rep2);
  EXPECT_EQ(rep2.droppedShort, 1u);
  EXPECT_EQ(t.numStreamlines(), 1u);
  EXPECT_EQ(t.cellData[0].values, (std::vector<float>{ 10 }));

  opt.dropNonFinite = false;
  expectFormatError([&] { be::readTrx(path, opt); }, path, "streamline 2 has a non-finite");
}

TEST(TrxFormat, RoundTrip)
{
  be::Tractogram t = sampleWithData();
  t.reference.valid = true;
  t.reference.voxelToRAS = { -1.25, 0, 0, 90, 0, 1.25, 0, -126, 0, 0, 1.25, -72, 0, 0, 0, 1 };
  t.reference.dimensions = { 145, 174, 145 };
  t.reference.voxelSize = { 1.25f, 1.25f, 1.25f };
  const std::string path = tmpPath("roundtrip.trx");
  be::writeTrx(path, t);
  be::ReadReport rep;
  const be::Tractogram back = be::readTrx(path, {}, &rep);
  EXPECT_EQ(rep.notes, "");
  EXPECT_EQ(back.points, t.points);
  EXPECT_EQ(back.offsets, t.offsets);
  // The reader lists arrays in file-name order.
  ASSERT_EQ(back.pointData.size(), 2u);
  EXPECT_EQ(back.pointData[0].name, "direction");
  EXPECT_EQ(back.pointData[0].values, t.pointData[1].values);
  EXPECT_EQ(back.pointData[1].values, t.pointData[0].values);
  ASSERT_EQ(back.cellData.size(), 2u);
  EXPECT_EQ(back.cellData[0].name, "color");
  EXPECT_EQ(back.cellData[0].components, 3);
  EXPECT_EQ(back.cellData[1].values, t.cellData[0].values);
  EXPECT_EQ(back.reference.voxelToRAS, t.reference.voxelToRAS);
  EXPECT_EQ(back.reference.dimensions, t.reference.dimensions);
  EXPECT_EQ(back.reference.voxelSize, t.reference.voxelSize);
}

TEST(TrxFormat, BadInputsRaiseFormatError)
{
  int k = 0;
  auto expectBad = [&](std::vector<ZipItem> items, const std::string& needle) {
    const std::string path = tmpPath("bad" + std::to_string(k++) + ".trx");
    makeZip(path, items);
    expectFormatError([&] { be::readTrx(path); }, path, needle);
    const std::vector<uint8_t> bytes = readFile(path);
    expectFormatError([&] { be::readTrxBuffer(bytes.data(), bytes.size(), "buf.trx"); }, "buf.trx", needle);
  };
  auto replaced = [](std::vector<ZipItem> items, const std::string& name, std::vector<uint8_t> data) {
    for (ZipItem& it : items)
      if (it.name == name)
        it.data = std::move(data);
    return items;
  };
  const std::vector<ZipItem> good = basicTrx("float32");

  expectBad({ good[1], good[2] }, "no header.json");
  expectBad(replaced(good, "header.json", toBytes("{\"NB_STREAMLINES\": 3, ")), "header.json");
  expectBad(replaced(good, "header.json", toBytes("[1, 2]")), "not a JSON object");
  expectBad(replaced(good, "header.json", toBytes("{\"NB_STREAMLINES\": 3}")), "NB_VERTICES");
  expectBad(replaced(good, "header.json", toBytes("{\"NB_STREAMLINES\": -3, \"NB_VERTICES\": 6}")), "non-negative");
  expectBad(replaced(good, "header.json", toBytes(std::string(100, '[') + std::string(100, ']'))), "nesting");
  // NB_VERTICES lies (bigger than the positions).
  expectBad(replaced(good, "header.json", toBytes(trxHeaderJson(3, 600000000))), "NB_VERTICES=600000000");
  // NB_STREAMLINES lies.
  expectBad(replaced(good, "header.json", toBytes(trxHeaderJson(50, 6))), "neither NB_STREAMLINES=50");
  expectBad(replaced(good, "offsets.uint64", offsetsBytes({ 0, 4, 2 }, 8)), "decrease");
  expectBad(replaced(good, "offsets.uint64", offsetsBytes({ 0, 2, 9 }, 8)), "outside 0..NB_VERTICES=6");
  expectBad(replaced(good, "offsets.uint64", offsetsBytes({ 1, 2, 5 }, 8)), "first offset");
  expectBad(replaced(good, "offsets.uint64", offsetsBytes({ 0, 2, 5, 5 }, 8)), "last offset");
  expectBad({ good[0], good[2] }, "no positions");
  expectBad({ good[0], good[1] }, "no offsets");
  expectBad({ good[0], { "positions.3.int16", std::vector<uint8_t>(36) }, good[2] }, "float16, float32 or float64");
  expectBad({ good[0], { "positions.2.float32", std::vector<uint8_t>(48) }, good[2] }, "3 components");
  std::vector<ZipItem> badDpv = good;
  badDpv.push_back({ "dpv/fa.float32", std::vector<uint8_t>(20) });
  expectBad(badDpv, "dpv/fa.float32 holds 20 bytes");
  std::vector<ZipItem> badDps = good;
  badDps.push_back({ "dps/c.3.uint8", std::vector<uint8_t>(3) });
  expectBad(badDps, "dps/c.3.uint8 holds 3 bytes");
  std::vector<ZipItem> badGroup = good;
  badGroup.push_back({ "groups/G.uint32", offsetsBytes({ 1, 3 }, 4) });
  expectBad(badGroup, "outside 0..NB_STREAMLINES-1");

  // Not a zip at all, and a zip cut in half.
  const std::string junk = "PK\x03\x04 definitely not a zip";
  expectFormatError([&] { be::readTrxBuffer(reinterpret_cast<const uint8_t*>(junk.data()), junk.size(), "junk.trx"); },
    "junk.trx", "zip");
  expectFormatError([&] { be::readTrxBuffer(nullptr, 0, "empty.trx"); }, "empty.trx", "no header.json");
  const std::string path = tmpPath("cut.trx");
  makeZip(path, good);
  std::vector<uint8_t> bytes = readFile(path);
  bytes.resize(bytes.size() / 2);
  expectFormatError([&] { be::readTrxBuffer(bytes.data(), bytes.size(), "cut.trx"); }, "cut.trx", "zip");
  expectFormatError([&] { be::readTrx(tmpPath("missing.trx")); }, tmpPath("missing.trx"), "cannot open");
}

TEST(TrxFormat, CorruptedDeflateDataIsDetected)
{
  // Flip bytes inside the compressed positions: inflate or the CRC check must fail.
  std::vector<ZipItem> items = basicTrx("float32");
  items[1].data.assign(3 * 4 * 6000, 0);
  for (size_t i = 0; i < items[1].data.size(); ++i)
    items[1].data[i] = static_cast<uint8_t>(i * 7);
  items[0].data = toBytes(trxHeaderJson(3, 6000));
  items[2].data = offsetsBytes({ 0, 2000, 4000 }, 8);
  const std::string path = tmpPath("corrupt.trx");
  makeZip(path, items, true);
  std::vector<uint8_t> bytes = readFile(path);
  const std::string marker = "positions.3.float32";
  const auto at = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
  ASSERT_NE(at, bytes.end());
  const size_t dataStart = static_cast<size_t>(at - bytes.begin()) + marker.size() + 40;
  for (size_t i = dataStart; i < dataStart + 64 && i < bytes.size(); ++i)
    bytes[i] ^= 0x5a;
  expectFormatError([&] { be::readTrxBuffer(bytes.data(), bytes.size(), "corrupt.trx"); }, "corrupt.trx", "positions");
}

// ======================================== common ============================================

TEST(Tractogram, ValidateCatchesInconsistencies)
{
  be::Tractogram t = sampleTractogram();
  EXPECT_NO_THROW(t.validate());
  be::Tractogram bad = t;
  bad.offsets = { 0, 3, 2, 6 };
  EXPECT_THROW(bad.validate(), std::logic_error);
  bad = t;
  bad.offsets.back() = 7;
  EXPECT_THROW(bad.validate(), std::logic_error);
  bad = t;
  bad.offsets = { 1, 6 };
  EXPECT_THROW(bad.validate(), std::logic_error);
  bad = t;
  bad.points.push_back(1);
  EXPECT_THROW(bad.validate(), std::logic_error);
  bad = t;
  bad.pointData.push_back({ "x", 1, { 1, 2 } });
  EXPECT_THROW(bad.validate(), std::logic_error);
  bad = t;
  bad.cellData.push_back({ "c", 0, {} });
  EXPECT_THROW(bad.validate(), std::logic_error);
  bad = t;
  bad.cellData.push_back({ "c", 2, { 1, 2, 3, 4, 5, 6 } });
  EXPECT_NO_THROW(bad.validate());
}

TEST(Tractogram, ReadTractogramDispatchesOnExtension)
{
  const be::Tractogram t = sampleTractogram();
  const std::string tck = tmpPath("Dispatch.TCK"), trk = tmpPath("dispatch.trk"), trx = tmpPath("dispatch.trx");
  be::writeTck(tck, t);
  be::writeTrk(trk, t);
  be::writeTrx(trx, t);
  for (const std::string& p : { tck, trk, trx }) {
    SCOPED_TRACE(p);
    const be::Tractogram back = be::readTractogram(p);
    EXPECT_EQ(back.offsets, t.offsets);
    ASSERT_EQ(back.points.size(), t.points.size());
    for (size_t i = 0; i < t.points.size(); ++i)
      EXPECT_NEAR(back.points[i], t.points[i], 1e-4f);
  }
  const std::string vtk = tmpPath("x.vtk");
  expectFormatError([&] { be::readTractogram(vtk); }, vtk, "unknown tractogram extension");
}

} // namespace
