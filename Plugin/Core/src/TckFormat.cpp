// MRtrix .tck reader/writer. The header is text ("mrtrix tracks", key: value lines, END); the
// data are xyz triplets in world RAS mm where a NaN triplet ends a streamline and an Inf
// triplet ends the data. Like MRtrix itself, only the x value classifies a triplet.
#include "BinaryIO.h"
#include "be/TractogramIO.h"

#include <chrono>
#include <cmath>
#include <limits>

namespace be {

namespace {

using namespace detail;

enum class TckType { F32LE, F32BE, F64LE, F64BE };

struct TckHeader {
  TckType type = TckType::F32LE;
  uint64_t dataOffset = 0;
  bool hasCount = false;
  uint64_t count = 0;
};

std::string trim(const std::string& s)
{
  const char* ws = " \t\r\n\v\f";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos)
    return {};
  const size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s)
{
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool parseU64(const std::string& s, uint64_t& out)
{
  if (s.empty() || s.size() > 20)
    return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9')
      return false;
    const uint64_t d = static_cast<uint64_t>(c - '0');
    if (v > (std::numeric_limits<uint64_t>::max() - d) / 10)
      return false;
    v = v * 10 + d;
  }
  out = v;
  return true;
}

/// Parses the text header without consuming it; the caller then skips to dataOffset.
TckHeader parseHeader(ByteSource& src, const std::string& name, ReadReport& rep)
{
  const size_t avail = src.fill(ByteSource::kWindow);
  const char* text = reinterpret_cast<const char*>(src.ptr());
  const bool wholeInputVisible = avail == src.totalSize();
  static const char kMagic[] = "mrtrix tracks";
  const size_t magicLen = sizeof(kMagic) - 1;
  if (avail < magicLen || std::memcmp(text, kMagic, magicLen) != 0)
    throw FormatError(name, "not an MRtrix .tck file (missing 'mrtrix tracks' first line)");

  TckHeader h;
  bool haveType = false, haveFile = false, foundEnd = false;
  size_t headerEnd = 0;
  size_t pos = 0;
  bool firstLine = true;
  while (pos < avail) {
    const void* nl = std::memchr(text + pos, '\n', avail - pos);
    size_t lineEnd = nl ? static_cast<size_t>(static_cast<const char*>(nl) - text) : avail;
    if (!nl && !wholeInputVisible)
      break; // line continues beyond what we looked at
    const std::string line = trim(std::string(text + pos, lineEnd - pos));
    // A last line without its newline means the file stops inside the header: report that
    // rather than whatever the cut-off value looks like.
    if (!nl && line != "END")
      throw FormatError(name, "tck header is truncated: the file ends inside the header (no END line)");
    pos = nl ? lineEnd + 1 : avail;
    if (firstLine) {
      // "mrtrix tracks scalars" (.tsf) and similar share the prefix but are not tracks.
      if (line != kMagic)
        throw FormatError(name, "not an MRtrix track file (first line is '" + line.substr(0, 64) + "')");
      firstLine = false;
      continue;
    }
    if (line == "END") {
      foundEnd = true;
      headerEnd = pos;
      break;
    }
    const size_t colon = line.find(':');
    if (line.empty() || colon == std::string::npos)
      continue;
    const std::string key = lower(trim(line.substr(0, colon)));
    const std::string value = trim(line.substr(colon + 1));
    if (key == "datatype") {
      const std::string v = lower(value);
      if (v == "float32le")
        h.type = TckType::F32LE;
      else if (v == "float32be")
        h.type = TckType::F32BE;
      else if (v == "float64le")
        h.type = TckType::F64LE;
      else if (v == "float64be")
        h.type = TckType::F64BE;
      else
        throw FormatError(name, "unsupported tck datatype '" + value.substr(0, 64) +
          "' (expected Float32LE, Float32BE, Float64LE or Float64BE)");
      haveType = true;
    } else if (key == "file") {
      const size_t sp = value.find_first_of(" \t");
      const std::string where = value.substr(0, sp);
      if (where != ".")
        throw FormatError(name, "tck data in a separate file ('file: " + value.substr(0, 64) + "') is not supported");
      const std::string off = sp == std::string::npos ? std::string() : trim(value.substr(sp));
      if (!parseU64(off, h.dataOffset))
        throw FormatError(name, "invalid data offset in 'file: " + value.substr(0, 64) + "'");
      haveFile = true;
    } else if (key == "count") {
      if (parseU64(value, h.count))
        h.hasCount = true;
      else
        addNote(rep, name + ": unparseable 'count: " + value.substr(0, 64) + "' ignored");
    }
  }
  if (!foundEnd)
    throw FormatError(name, wholeInputVisible ? "tck header has no END line"
                                              : "tck header has no END line in its first 8 MiB");
  if (!haveType)
    addNote(rep, name + ": no 'datatype' in the tck header, assuming Float32LE");
  if (!haveFile) {
    addNote(rep, name + ": no 'file' entry in the tck header, assuming the data follow END");
    h.dataOffset = headerEnd;
  }
  if (h.dataOffset < headerEnd)
    throw FormatError(name, "tck data offset " + std::to_string(h.dataOffset) + " points inside the header (which ends at byte " +
      std::to_string(headerEnd) + ")");
  if (h.dataOffset > src.totalSize())
    throw FormatError(name, "tck data offset " + std::to_string(h.dataOffset) + " is past the end of the file (" +
      std::to_string(src.totalSize()) + " bytes)");
  return h;
}

template <TckType T>
constexpr size_t pointBytes()
{
  return (T == TckType::F32LE || T == TckType::F32BE) ? 12 : 24;
}

template <TckType T>
inline void decode(const uint8_t* p, float& x, float& y, float& z)
{
  constexpr bool le = T == TckType::F32LE || T == TckType::F64LE;
  const bool swap = needSwap(le);
  if (pointBytes<T>() == 12) {
    x = loadF32(p, swap);
    y = loadF32(p + 4, swap);
    z = loadF32(p + 8, swap);
  } else {
    x = static_cast<float>(loadF64(p, swap));
    y = static_cast<float>(loadF64(p + 8, swap));
    z = static_cast<float>(loadF64(p + 16, swap));
  }
}

/// Streams the triplets into t. A streamline is appended as it is read and rolled back when it
/// turns out to be dropped, so the data are visited once and never copied whole.
template <TckType T>
void readData(ByteSource& src, const TckHeader& h, const std::string& name, const TractogramReadOptions& opt,
  ReadReport& rep, Tractogram& t)
{
  constexpr size_t PB = pointBytes<T>();
  const uint64_t dataBytes = src.totalSize() - h.dataOffset;
  const uint64_t maxTriplets = dataBytes / PB;
  // Sized from the data, never from the header count (which may lie).
  t.points.reserve(static_cast<size_t>(maxTriplets) * 3);
  BackgroundPrefault prefault(t.points.data(), t.points.capacity() * sizeof(float));
  if (h.hasCount)
    t.offsets.reserve(static_cast<size_t>(std::min<uint64_t>(h.count, maxTriplets / 2 + 1)) + 1);

  size_t start = 0;     // float index where the current streamline begins
  bool bad = false;     // current streamline holds a non-finite y/z
  uint64_t inFile = 0;  // streamlines found in the data, dropped ones included
  bool ended = false;   // Inf marker seen
  size_t partial = 0;   // bytes of an incomplete last triplet
  const int minPoints = std::max(1, opt.minPoints);

  auto finish = [&](size_t end) -> size_t {
    // Returns the float index where the next streamline starts (rolls back dropped ones).
    const size_t k = (end - start) / 3;
    ++inFile;
    const bool wasBad = bad;
    bad = false;
    if (k == 0) {
      ++rep.droppedEmpty;
      return start;
    }
    if (wasBad) {
      if (!opt.dropNonFinite)
        throw FormatError(name, "streamline " + std::to_string(inFile - 1) + " has a non-finite coordinate");
      ++rep.droppedNonFinite;
      return start;
    }
    if (k < static_cast<size_t>(minPoints)) {
      ++rep.droppedShort;
      return start;
    }
    t.offsets.push_back(static_cast<int64_t>(end / 3));
    start = end;
    return start;
  };

  const bool native = T == TckType::F32LE && hostIsLittleEndian();
  while (!ended) {
    const size_t avail = src.fill(PB);
    if (avail < PB) {
      partial = avail;
      break;
    }
    const size_t n = avail / PB;
    const uint8_t* p = src.ptr();
    prefault.progress(t.points.size() * sizeof(float));
    size_t i = 0;
    if (native) {
      // Native layout: find each run of points by the exponent bits alone and append the run
      // straight from the input (no zero-fill, no per-value conversion).
      constexpr uint32_t kExp = 0x7f800000u;
      while (i < n) {
        size_t j = i;
        bool runBad = false;
        for (const uint8_t* q = p + PB * i; j < n; ++j, q += PB) {
          uint32_t ux, uy, uz;
          std::memcpy(&ux, q, 4);
          std::memcpy(&uy, q + 4, 4);
          std::memcpy(&uz, q + 8, 4);
          if ((ux & kExp) == kExp)
            break;
          runBad |= ((uy & kExp) == kExp) | ((uz & kExp) == kExp);
        }
        t.points.insert(t.points.end(), UnalignedFloats(p + PB * i), UnalignedFloats(p + PB * j));
        bad |= runBad;
        if (j == n) {
          i = n;
          break;
        }
        const float x = loadF32(p + PB * j, false);
        i = j + 1;
        if (std::isnan(x)) {
          t.points.resize(finish(t.points.size()));
          continue;
        }
        ended = true;
        break;
      }
      src.consume(i * PB);
      continue;
    }
    const size_t used = t.points.size();
    t.points.resize(used + 3 * n);
    float* const base = t.points.data();
    size_t w = used; // write index
    for (; i < n; ++i, p += PB) {
      float x, y, z;
      decode<T>(p, x, y, z);
      if (!std::isfinite(x)) {
        if (std::isnan(x)) {
          w = finish(w);
          continue;
        }
        ended = true;
        ++i;
        break;
      }
      bad |= !(std::isfinite(y) && std::isfinite(z));
      base[w] = x;
      base[w + 1] = y;
      base[w + 2] = z;
      w += 3;
    }
    t.points.resize(w);
    src.consume(i * PB);
  }

  if (t.points.size() > start) {
    addNote(rep, name + ": the last streamline is not terminated by a NaN triplet (truncated file?)");
    finish(t.points.size());
    t.points.resize(start);
  }
  if (!ended && partial)
    throw FormatError(name, "tck data truncated: the file ends inside a point (" + std::to_string(partial) +
      " stray bytes of a " + std::to_string(PB) + "-byte triplet)");
  if (ended && src.position() < src.totalSize())
    addNote(rep, name + ": " + std::to_string(src.totalSize() - src.position()) +
      " bytes after the end-of-data marker ignored");
  if (h.hasCount && h.count != inFile)
    addNote(rep, name + ": header says count: " + std::to_string(h.count) + " but the data hold " +
      std::to_string(inFile) + " streamlines; using the data");
}

Tractogram readTckSource(ByteSource& src, const std::string& name, const TractogramReadOptions& opt, ReadReport* report)
{
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  const TckHeader h = parseHeader(src, name, rep);
  if (!src.skip(h.dataOffset))
    throw FormatError(name, "cannot reach the tck data at offset " + std::to_string(h.dataOffset));
  Tractogram t;
  switch (h.type) {
    case TckType::F32LE: readData<TckType::F32LE>(src, h, name, opt, rep, t); break;
    case TckType::F32BE: readData<TckType::F32BE>(src, h, name, opt, rep, t); break;
    case TckType::F64LE: readData<TckType::F64LE>(src, h, name, opt, rep, t); break;
    case TckType::F64BE: readData<TckType::F64BE>(src, h, name, opt, rep, t); break;
  }
  return t;
}

} // namespace

Tractogram readTck(const std::string& path, const TractogramReadOptions& opt, ReadReport* report)
{
  ByteSource src(path);
  return readTckSource(src, path, opt, report);
}

Tractogram readTckBuffer(const uint8_t* data, size_t size, const std::string& name, const TractogramReadOptions& opt,
  ReadReport* report)
{
  ByteSource src(data, size);
  return readTckSource(src, name, opt, report);
}

void writeTck(const std::string& path, const Tractogram& t)
{
  t.validate();
  for (size_t i = 0; i < t.points.size(); ++i)
    if (!std::isfinite(t.points[i]))
      throw FormatError(path, "cannot write a non-finite coordinate to .tck (point " + std::to_string(i / 3) +
        "): NaN/Inf are the format's separators");
  // Zero-length streamlines have no representation a reader would keep.
  size_t count = 0;
  for (size_t s = 0; s < t.numStreamlines(); ++s)
    count += t.offsets[s + 1] > t.offsets[s];

  char buf[128];
  const double now =
    std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::snprintf(buf, sizeof buf, "%.10f", now);
  const std::string head = std::string("mrtrix tracks\ntimestamp: ") + buf + "\ndatatype: Float32LE\n";
  std::snprintf(buf, sizeof buf, "count: %010zu\ntotal_count: %010zu\nEND\n", count, count);
  const std::string tail = buf;
  // The offset is part of the header it points past: iterate until its digit count settles.
  size_t offset = head.size() + tail.size() + 9;
  for (;;) {
    const size_t need = head.size() + std::string("file: . ").size() + std::to_string(offset).size() + 1 + tail.size();
    if (need == offset)
      break;
    offset = need;
  }

  FileWriter out(path);
  out.write(head);
  out.write("file: . " + std::to_string(offset) + "\n");
  out.write(tail);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  uint8_t sep[12], end[12];
  for (int c = 0; c < 3; ++c) {
    storeF32LE(sep + 4 * c, nan);
    storeF32LE(end + 4 * c, inf);
  }
  const bool swap = !hostIsLittleEndian();
  std::vector<uint8_t> tmp;
  for (size_t s = 0; s < t.numStreamlines(); ++s) {
    const size_t b = static_cast<size_t>(t.offsets[s]), e = static_cast<size_t>(t.offsets[s + 1]);
    if (e == b)
      continue;
    if (!swap) {
      out.write(t.points.data() + 3 * b, (e - b) * 12);
    } else {
      tmp.resize((e - b) * 12);
      for (size_t i = 0; i < 3 * (e - b); ++i)
        storeF32LE(tmp.data() + 4 * i, t.points[3 * b + i]);
      out.write(tmp.data(), tmp.size());
    }
    out.write(sep, 12);
  }
  out.write(end, 12);
  out.close();
}

} // namespace be
