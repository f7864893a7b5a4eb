// TRX reader/writer (https://github.com/tee-ar-ex/trx-spec): a zip archive or a plain
// directory holding header.json, positions.3.<float16|float32|float64> (world RAS mm),
// offsets.<uint32|uint64>, dpv/<name>[.<ncomp>].<dtype>, dps/..., groups/<name>.<int dtype>.
// All arrays are little-endian, row-major.
//
// offsets: early writers stored NB_STREAMLINES start indices; the current spec appends a
// sentinel equal to NB_VERTICES. Both are accepted; the writer emits the sentinel form.
// Groups become per-streamline 0/1 arrays named "group_<name>"; dpg/ is ignored.
#include "BinaryIO.h"
#include "be/TractogramIO.h"

#include <zip.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

namespace be {

namespace {

using namespace detail;
namespace fs = std::filesystem;

// ---- a JSON subset parser, enough for header.json ------------------------------------------

struct Json {
  enum Type { Null, Bool, Number, String, Array, Object } type = Null;
  bool boolean = false;
  double number = 0;
  std::string str;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  const Json* get(const std::string& key) const
  {
    for (const auto& m : members)
      if (m.first == key)
        return &m.second;
    return nullptr;
  }
};

class JsonParser {
public:
  JsonParser(const std::string& text, const std::string& file)
    : p_(text.data()), end_(text.data() + text.size()), file_(file) {}

  Json parseDocument()
  {
    Json v = value(0);
    ws();
    if (p_ != end_)
      fail("trailing characters after the JSON value");
    return v;
  }

private:
  [[noreturn]] void fail(const std::string& what) { throw FormatError(file_, "header.json: " + what); }

  void ws()
  {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r'))
      ++p_;
  }
  bool literal(const char* word)
  {
    const size_t n = std::strlen(word);
    if (static_cast<size_t>(end_ - p_) >= n && std::memcmp(p_, word, n) == 0) {
      p_ += n;
      return true;
    }
    return false;
  }

  Json value(int depth)
  {
    // Bounded recursion: a hostile header must not be able to exhaust the stack.
    if (depth > 32)
      fail("nesting too deep");
    ws();
    if (p_ >= end_)
      fail("unexpected end of text");
    Json v;
    const char c = *p_;
    if (c == '{') {
      v.type = Json::Object;
      ++p_;
      ws();
      if (p_ < end_ && *p_ == '}') {
        ++p_;
        return v;
      }
      for (;;) {
        ws();
        if (p_ >= end_ || *p_ != '"')
          fail("expected a member name");
        std::string key = string();
        ws();
        if (p_ >= end_ || *p_ != ':')
          fail("expected ':'");
        ++p_;
        Json member = value(depth + 1);
        v.members.emplace_back(std::move(key), std::move(member));
        ws();
        if (p_ < end_ && *p_ == ',') {
          ++p_;
          continue;
        }
        if (p_ < end_ && *p_ == '}') {
          ++p_;
          return v;
        }
        fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.type = Json::Array;
      ++p_;
      ws();
      if (p_ < end_ && *p_ == ']') {
        ++p_;
        return v;
      }
      for (;;) {
        v.items.push_back(value(depth + 1));
        ws();
        if (p_ < end_ && *p_ == ',') {
          ++p_;
          continue;
        }
        if (p_ < end_ && *p_ == ']') {
          ++p_;
          return v;
        }
        fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.type = Json::String;
      v.str = string();
      return v;
    }
    if (literal("true")) {
      v.type = Json::Bool;
      v.boolean = true;
      return v;
    }
    if (literal("false")) {
      v.type = Json::Bool;
      return v;
    }
    if (literal("null"))
      return v;
    // Python's json module writes these for non-finite floats.
    if (literal("NaN")) {
      v.type = Json::Number;
      v.number = std::numeric_limits<double>::quiet_NaN();
      return v;
    }
    if (literal("Infinity") || literal("+Infinity")) {
      v.type = Json::Number;
      v.number = HUGE_VAL;
      return v;
    }
    if (literal("-Infinity")) {
      v.type = Json::Number;
      v.number = -HUGE_VAL;
      return v;
    }
    return number();
  }

  Json number()
  {
    const char* s = p_;
    if (p_ < end_ && (*p_ == '-' || *p_ == '+'))
      ++p_;
    while (p_ < end_ && ((*p_ >= '0' && *p_ <= '9') || *p_ == '.' || *p_ == 'e' || *p_ == 'E' || *p_ == '-' || *p_ == '+'))
      ++p_;
    if (p_ == s || p_ - s > 64)
      fail("invalid value");
    const std::string tok(s, p_);
    char* stop = nullptr;
    Json v;
    v.type = Json::Number;
    v.number = std::strtod(tok.c_str(), &stop);
    if (!stop || *stop != '\0')
      fail("invalid number '" + tok + "'");
    return v;
  }

  static void utf8(std::string& out, uint32_t cp)
  {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xc0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xe0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    }
  }

  uint32_t hex4()
  {
    if (end_ - p_ < 4)
      fail("truncated \\u escape");
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = *p_++;
      v <<= 4;
      if (h >= '0' && h <= '9')
        v |= static_cast<uint32_t>(h - '0');
      else if (h >= 'a' && h <= 'f')
        v |= static_cast<uint32_t>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        v |= static_cast<uint32_t>(h - 'A' + 10);
      else
        fail("invalid \\u escape");
    }
    return v;
  }

  std::string string()
  {
    ++p_; // opening quote
    std::string out;
    for (;;) {
      if (p_ >= end_)
        fail("unterminated string");
      const char c = *p_++;
      if (c == '"')
        return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (p_ >= end_)
        fail("unterminated string");
      const char e = *p_++;
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          uint32_t cp = hex4();
          if (cp >= 0xd800 && cp < 0xdc00 && end_ - p_ >= 6 && p_[0] == '\\' && p_[1] == 'u') {
            p_ += 2;
            const uint32_t lo = hex4();
            if (lo >= 0xdc00 && lo < 0xe000)
              cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
            else
              fail("invalid surrogate pair");
          }
          utf8(out, cp);
          break;
        }
        default: fail("invalid escape in string");
      }
    }
  }

  const char* p_;
  const char* end_;
  std::string file_;
};

// ---- dtypes and file names ----------------------------------------------------------------

enum class DType { I8, I16, I32, I64, U8, U16, U32, U64, F16, F32, F64, Unknown };

DType parseDType(const std::string& s)
{
  static const std::map<std::string, DType> names = { { "int8", DType::I8 }, { "int16", DType::I16 },
    { "int32", DType::I32 }, { "int64", DType::I64 }, { "uint8", DType::U8 }, { "uint16", DType::U16 },
    { "uint32", DType::U32 }, { "uint64", DType::U64 }, { "float16", DType::F16 }, { "float32", DType::F32 },
    { "float64", DType::F64 } };
  const auto it = names.find(s);
  return it == names.end() ? DType::Unknown : it->second;
}

size_t dtypeSize(DType d)
{
  switch (d) {
    case DType::I8: case DType::U8: return 1;
    case DType::I16: case DType::U16: case DType::F16: return 2;
    case DType::I32: case DType::U32: case DType::F32: return 4;
    case DType::I64: case DType::U64: case DType::F64: return 8;
    default: return 0;
  }
}

bool isInteger(DType d) { return d != DType::F16 && d != DType::F32 && d != DType::F64 && d != DType::Unknown; }

inline float loadAsFloat(const uint8_t* p, DType d)
{
  const bool sw = needSwap(true);
  switch (d) {
    case DType::I8: return static_cast<float>(static_cast<int8_t>(*p));
    case DType::U8: return static_cast<float>(*p);
    case DType::I16: return static_cast<float>(loadI16(p, sw));
    case DType::U16: return static_cast<float>(loadU16(p, sw));
    case DType::I32: return static_cast<float>(loadI32(p, sw));
    case DType::U32: return static_cast<float>(loadU32(p, sw));
    case DType::I64: return static_cast<float>(static_cast<int64_t>(loadU64(p, sw)));
    case DType::U64: return static_cast<float>(loadU64(p, sw));
    case DType::F16: return halfToFloat(loadU16(p, sw));
    case DType::F32: return loadF32(p, sw);
    case DType::F64: return static_cast<float>(loadF64(p, sw));
    default: return 0.f;
  }
}

/// Integer value of an index element; false when negative.
inline bool loadAsIndex(const uint8_t* p, DType d, uint64_t& out)
{
  const bool sw = needSwap(true);
  int64_t s = 0;
  switch (d) {
    case DType::U8: out = *p; return true;
    case DType::U16: out = loadU16(p, sw); return true;
    case DType::U32: out = loadU32(p, sw); return true;
    case DType::U64: out = loadU64(p, sw); return true;
    case DType::I8: s = static_cast<int8_t>(*p); break;
    case DType::I16: s = loadI16(p, sw); break;
    case DType::I32: s = loadI32(p, sw); break;
    case DType::I64: s = static_cast<int64_t>(loadU64(p, sw)); break;
    default: return false;
  }
  if (s < 0)
    return false;
  out = static_cast<uint64_t>(s);
  return true;
}

struct ArrayName {
  std::string base;
  uint64_t components = 1;
  std::string dtypeText;
  DType dtype = DType::Unknown;
  bool hasComponents = false;
};

/// "<base>[.<ncomp>].<dtype>"; a name without the component count has one component.
bool parseArrayName(const std::string& file, ArrayName& out)
{
  const size_t dot = file.rfind('.');
  if (dot == std::string::npos || dot == 0)
    return false;
  out.dtypeText = file.substr(dot + 1);
  out.dtype = parseDType(out.dtypeText);
  std::string stem = file.substr(0, dot);
  const size_t d2 = stem.rfind('.');
  if (d2 != std::string::npos && d2 > 0) {
    const std::string comp = stem.substr(d2 + 1);
    if (!comp.empty() && comp.size() <= 9 && comp.find_first_not_of("0123456789") == std::string::npos) {
      out.components = std::stoull(comp);
      out.hasComponents = true;
      stem = stem.substr(0, d2);
    }
  }
  out.base = stem;
  return true;
}

// ---- archive access ---------------------------------------------------------------------------

struct Entry {
  std::string name; ///< relative path with '/' separators
  uint64_t size = 0;
  uint64_t zipIndex = 0;
  fs::path file; ///< directory mode
};

class EntryStream {
public:
  virtual ~EntryStream() = default;
  virtual size_t read(uint8_t* dst, size_t n) = 0; ///< 0 at the end; throws on errors
};

class Archive {
public:
  virtual ~Archive() = default;
  virtual std::unique_ptr<EntryStream> open(const Entry& e) = 0;
  std::vector<Entry> entries;
  std::string name;
};

class ZipStream : public EntryStream {
public:
  ZipStream(zip_file_t* f, const std::string& archive, const std::string& entry) : f_(f), archive_(archive), entry_(entry) {}
  ~ZipStream() override { zip_fclose(f_); }
  size_t read(uint8_t* dst, size_t n) override
  {
    const zip_int64_t got = zip_fread(f_, dst, n);
    if (got < 0)
      throw FormatError(archive_, "cannot read '" + entry_ + "': " + zip_file_strerror(f_));
    return static_cast<size_t>(got);
  }

private:
  zip_file_t* f_;
  std::string archive_, entry_;
};

class ZipArchive : public Archive {
public:
  /// Opens a zip from a path (data == nullptr) or from a caller's buffer.
  ZipArchive(const std::string& path, const uint8_t* data, size_t size)
  {
    name = path;
    zip_error_t err;
    zip_error_init(&err);
    if (data) {
      archiveSize_ = size;
      zip_source_t* src = zip_source_buffer_create(static_cast<const void*>(data), size, 0, &err);
      if (src) {
        za_ = zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err);
        if (!za_)
          zip_source_free(src);
      }
    } else {
      std::error_code ec;
      archiveSize_ = fs::file_size(path, ec);
      if (ec)
        throw FormatError(path, "cannot open: " + ec.message());
      int code = 0;
      za_ = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
      if (!za_)
        zip_error_init_with_code(&err, code);
    }
    if (!za_) {
      const std::string msg = zip_error_strerror(&err);
      zip_error_fini(&err);
      throw FormatError(path, "not a readable TRX zip archive: " + msg);
    }
    zip_error_fini(&err);

    const zip_int64_t n = zip_get_num_entries(za_, 0);
    for (zip_int64_t i = 0; i < n; ++i) {
      zip_stat_t st;
      zip_stat_init(&st);
      if (zip_stat_index(za_, static_cast<zip_uint64_t>(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME) || !st.name)
        continue;
      Entry e;
      e.name = st.name;
      e.size = (st.valid & ZIP_STAT_SIZE) ? st.size : 0;
      e.zipIndex = static_cast<uint64_t>(i);
      if (e.name.empty() || e.name.back() == '/')
        continue; // directory entries
      stats_[e.zipIndex] = st;
      entries.push_back(std::move(e));
    }
  }
  ~ZipArchive() override
  {
    if (za_)
      zip_discard(za_);
  }

  std::unique_ptr<EntryStream> open(const Entry& e) override
  {
    // Sizes in a zip directory are claims: check them against the archive before anyone
    // allocates from them.
    const zip_stat_t& st = stats_.at(e.zipIndex);
    const uint64_t comp = (st.valid & ZIP_STAT_COMP_SIZE) ? st.comp_size : 0;
    const int method = (st.valid & ZIP_STAT_COMP_METHOD) ? st.comp_method : -1;
    if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) && st.encryption_method != ZIP_EM_NONE)
      throw FormatError(name, "'" + e.name + "' is encrypted");
    if (comp > archiveSize_)
      throw FormatError(name, "'" + e.name + "' claims more compressed bytes than the archive holds");
    if (method == ZIP_CM_STORE) {
      if (e.size != comp)
        throw FormatError(name, "'" + e.name + "' is stored but its sizes disagree");
    } else if (method == ZIP_CM_DEFLATE) {
      // Deflate cannot expand more than ~1032:1.
      if (e.size / 1032 > comp + 64)
        throw FormatError(name, "'" + e.name + "' claims an impossible uncompressed size");
    } else {
      throw FormatError(name, "'" + e.name + "' uses an unsupported compression method (TRX allows store and deflate)");
    }
    zip_file_t* f = zip_fopen_index(za_, e.zipIndex, 0);
    if (!f)
      throw FormatError(name, "cannot open '" + e.name + "': " + zip_strerror(za_));
    return std::unique_ptr<EntryStream>(new ZipStream(f, name, e.name));
  }

private:
  zip_t* za_ = nullptr;
  uint64_t archiveSize_ = 0;
  std::map<uint64_t, zip_stat_t> stats_;
};

class FileStream : public EntryStream {
public:
  FileStream(const fs::path& p, const std::string& archive) : archive_(archive)
  {
    fd_ = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0)
      throw FormatError(archive, "cannot open '" + p.string() + "': " + std::strerror(errno));
  }
  ~FileStream() override { ::close(fd_); }
  size_t read(uint8_t* dst, size_t n) override
  {
    for (;;) {
      const ssize_t got = ::read(fd_, dst, n);
      if (got >= 0)
        return static_cast<size_t>(got);
      if (errno != EINTR)
        throw FormatError(archive_, std::string("read failed: ") + std::strerror(errno));
    }
  }

private:
  int fd_ = -1;
  std::string archive_;
};

class DirArchive : public Archive {
public:
  explicit DirArchive(const std::string& path)
  {
    name = path;
    std::error_code ec;
    fs::recursive_directory_iterator it(path, ec), end;
    if (ec)
      throw FormatError(path, "cannot list the TRX directory: " + ec.message());
    for (; it != end; it.increment(ec)) {
      if (ec)
        throw FormatError(path, "cannot list the TRX directory: " + ec.message());
      if (it.depth() > 4) {
        it.disable_recursion_pending();
        continue;
      }
      std::error_code ec2;
      if (!it->is_regular_file(ec2))
        continue;
      Entry e;
      e.file = it->path();
      e.name = fs::relative(it->path(), path, ec2).generic_string();
      e.size = it->file_size(ec2);
      if (ec2)
        continue;
      entries.push_back(std::move(e));
    }
  }
  std::unique_ptr<EntryStream> open(const Entry& e) override
  {
    return std::unique_ptr<EntryStream>(new FileStream(e.file, name));
  }
};

/// Reads exactly e.size bytes in chunks that hold whole elements of `align` bytes, handing
/// each to sink(data, bytes, offsetSoFar).
template <class Sink>
void readEntry(Archive& ar, const Entry& e, size_t align, Sink&& sink)
{
  if (e.size % align != 0)
    throw FormatError(ar.name, "'" + e.name + "' is not a whole number of " + std::to_string(align) + "-byte elements");
  std::unique_ptr<EntryStream> s = ar.open(e);
  const size_t chunk = std::max<size_t>(1, (size_t(1) << 20) / align) * align;
  std::vector<uint8_t> buf(static_cast<size_t>(std::min<uint64_t>(chunk, e.size)));
  uint64_t done = 0;
  size_t have = 0;
  while (done < e.size) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buf.size() - have, e.size - done - have));
    const size_t got = s->read(buf.data() + have, want);
    if (got == 0)
      throw FormatError(ar.name, "'" + e.name + "' is truncated (" + std::to_string(done + have) + " of " +
        std::to_string(e.size) + " bytes)");
    have += got;
    if (have == buf.size() || done + have == e.size) {
      const size_t usable = have / align * align;
      sink(buf.data(), usable, done);
      done += usable;
      std::memmove(buf.data(), buf.data() + usable, have - usable);
      have -= usable;
    }
  }
  // Reading on to the end lets libzip verify the CRC, and catches an entry longer than declared.
  uint8_t extra;
  if (s->read(&extra, 1) != 0)
    throw FormatError(ar.name, "'" + e.name + "' is longer than its declared " + std::to_string(e.size) + " bytes");
}

// ---- reading --------------------------------------------------------------------------------

uint64_t headerCount(const Json& h, const char* key, const std::string& file)
{
  const Json* v = h.get(key);
  if (!v || v->type != Json::Number)
    throw FormatError(file, std::string("header.json has no numeric ") + key);
  const double d = v->number;
  if (!(d >= 0) || d != std::floor(d) || d > 9007199254740992.0)
    throw FormatError(file, std::string("header.json ") + key + " is not a non-negative integer");
  return static_cast<uint64_t>(d);
}

void readReference(const Json& h, Tractogram& t, const std::string& file, ReadReport& rep)
{
  const Json* m = h.get("VOXEL_TO_RASMM");
  const Json* d = h.get("DIMENSIONS");
  std::array<double, 16> v{};
  bool ok = m && m->type == Json::Array && m->items.size() == 4;
  for (int r = 0; ok && r < 4; ++r) {
    const Json& row = m->items[r];
    ok = row.type == Json::Array && row.items.size() == 4;
    for (int c = 0; ok && c < 4; ++c) {
      ok = row.items[c].type == Json::Number && std::isfinite(row.items[c].number);
      if (ok)
        v[4 * r + c] = row.items[c].number;
    }
  }
  std::array<int, 3> dims{};
  bool okDims = d && d->type == Json::Array && d->items.size() == 3;
  for (int i = 0; okDims && i < 3; ++i) {
    const Json& x = d->items[i];
    okDims = x.type == Json::Number && x.number >= 0 && x.number <= 2147483647.0 && x.number == std::floor(x.number);
    if (okDims)
      dims[i] = static_cast<int>(x.number);
  }
  if (!ok || !okDims) {
    addNote(rep, file + ": header.json lacks a valid VOXEL_TO_RASMM/DIMENSIONS; no spatial reference");
    return;
  }
  t.reference.voxelToRAS = v;
  t.reference.dimensions = dims;
  for (int c = 0; c < 3; ++c)
    t.reference.voxelSize[c] = static_cast<float>(std::sqrt(v[c] * v[c] + v[4 + c] * v[4 + c] + v[8 + c] * v[8 + c]));
  t.reference.valid = true;
}

/// Converts a whole entry of `tuples` x `components` values into floats appended to out.
void readFloats(Archive& ar, const Entry& e, DType dt, std::vector<float>& out)
{
  const size_t bs = dtypeSize(dt);
  const size_t base = out.size();
  out.reserve(base + static_cast<size_t>(e.size / bs));
  readEntry(ar, e, bs, [&](const uint8_t* p, size_t n, uint64_t) {
    const size_t k = n / bs;
    const size_t at = out.size();
    out.resize(at + k);
    float* dst = out.data() + at;
    if (dt == DType::F32 && hostIsLittleEndian()) {
      std::memcpy(dst, p, n);
      return;
    }
    for (size_t i = 0; i < k; ++i)
      dst[i] = loadAsFloat(p + i * bs, dt);
  });
}

/// Checks `size == tuples * components * bs` without overflow.
bool sizeMatches(uint64_t size, uint64_t tuples, uint64_t components, size_t bs)
{
  if (components == 0 || bs == 0)
    return false;
  const uint64_t perTuple = components * bs;
  if (tuples == 0)
    return size == 0;
  if (perTuple > size / tuples + 1)
    return false;
  return size % perTuple == 0 && size / perTuple == tuples;
}

Tractogram readArchive(Archive& ar, const TractogramReadOptions& opt, ReadReport* report)
{
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  const std::string& file = ar.name;

  // A zip made from the folder itself ("x.trx/header.json") gets its prefix stripped.
  std::string prefix;
  auto hasRootHeader = [&] {
    for (const Entry& e : ar.entries)
      if (e.name == "header.json" || e.name == "./header.json")
        return true;
    return false;
  };
  if (!hasRootHeader()) {
    for (const Entry& e : ar.entries) {
      const size_t slash = e.name.find('/');
      if (slash != std::string::npos && e.name.substr(slash + 1) == "header.json") {
        prefix = e.name.substr(0, slash + 1);
        break;
      }
    }
  }
  std::map<std::string, const Entry*> root;
  std::vector<std::pair<std::string, const Entry*>> dpv, dps, groups;
  bool sawDpg = false;
  for (const Entry& e : ar.entries) {
    std::string n = e.name;
    if (n.compare(0, 2, "./") == 0)
      n = n.substr(2);
    if (n.compare(0, prefix.size(), prefix) != 0)
      continue;
    n = n.substr(prefix.size());
    const size_t slash = n.find('/');
    if (slash == std::string::npos) {
      root[n] = &e;
      continue;
    }
    const std::string folder = n.substr(0, slash), rest = n.substr(slash + 1);
    if (rest.find('/') != std::string::npos) {
      sawDpg |= folder == "dpg";
      continue;
    }
    if (folder == "dpv")
      dpv.emplace_back(rest, &e);
    else if (folder == "dps")
      dps.emplace_back(rest, &e);
    else if (folder == "groups")
      groups.emplace_back(rest, &e);
    else if (folder == "dpg")
      sawDpg = true;
  }
  if (sawDpg)
    addNote(rep, file + ": data_per_group (dpg/) ignored");
  // Directory listings come in no particular order: make the array order reproducible.
  for (auto* list : { &dpv, &dps, &groups })
    std::sort(list->begin(), list->end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  // header.json
  const auto hit = root.find("header.json");
  if (hit == root.end())
    throw FormatError(file, "not a TRX file: no header.json");
  if (hit->second->size > (1u << 20))
    throw FormatError(file, "header.json is larger than 1 MiB");
  std::string text;
  text.reserve(static_cast<size_t>(hit->second->size));
  readEntry(ar, *hit->second, 1, [&](const uint8_t* p, size_t n, uint64_t) { text.append(reinterpret_cast<const char*>(p), n); });
  const Json header = JsonParser(text, file).parseDocument();
  if (header.type != Json::Object)
    throw FormatError(file, "header.json is not a JSON object");
  const uint64_t nbStreamlines = headerCount(header, "NB_STREAMLINES", file);
  const uint64_t nbVertices = headerCount(header, "NB_VERTICES", file);

  Tractogram t;
  readReference(header, t, file, rep);

  // positions / offsets
  const Entry* positions = nullptr;
  const Entry* offsets = nullptr;
  ArrayName posName, offName;
  for (const auto& kv : root) {
    ArrayName an;
    if (!parseArrayName(kv.first, an))
      continue;
    if (an.base == "positions") {
      if (positions)
        throw FormatError(file, "more than one positions array");
      positions = kv.second;
      posName = an;
    } else if (an.base == "offsets") {
      if (offsets)
        throw FormatError(file, "more than one offsets array");
      offsets = kv.second;
      offName = an;
    }
  }
  if (!positions)
    throw FormatError(file, "no positions array");
  if (!offsets)
    throw FormatError(file, "no offsets array");
  if (posName.components != 3)
    throw FormatError(file, "positions must have 3 components (got '" + positions->name + "')");
  if (posName.dtype != DType::F16 && posName.dtype != DType::F32 && posName.dtype != DType::F64)
    throw FormatError(file, "positions must be float16, float32 or float64 (got '" + posName.dtypeText + "')");
  if (!sizeMatches(positions->size, nbVertices, 3, dtypeSize(posName.dtype)))
    throw FormatError(file, "positions hold " + std::to_string(positions->size) + " bytes but NB_VERTICES=" +
      std::to_string(nbVertices) + " needs " + std::to_string(nbVertices) + " x 3 x " +
      std::to_string(dtypeSize(posName.dtype)));
  if (!isInteger(offName.dtype) || offName.components != 1)
    throw FormatError(file, "offsets must be a 1-component integer array (got '" + offsets->name + "')");
  const size_t obs = dtypeSize(offName.dtype);
  const bool withSentinel = sizeMatches(offsets->size, nbStreamlines + 1, 1, obs);
  if (!withSentinel && !sizeMatches(offsets->size, nbStreamlines, 1, obs))
    throw FormatError(file, "offsets hold " + std::to_string(offsets->size) + " bytes, which is neither NB_STREAMLINES=" +
      std::to_string(nbStreamlines) + " nor NB_STREAMLINES+1 entries of " + std::to_string(obs) + " bytes");
  if (nbStreamlines == 0 && nbVertices != 0)
    throw FormatError(file, "NB_VERTICES is " + std::to_string(nbVertices) + " but there are no streamlines");

  std::vector<int64_t> off;
  off.reserve(static_cast<size_t>(nbStreamlines) + 1);
  readEntry(ar, *offsets, obs, [&](const uint8_t* p, size_t n, uint64_t) {
    for (size_t i = 0; i < n; i += obs) {
      uint64_t v;
      if (!loadAsIndex(p + i, offName.dtype, v) || v > nbVertices)
        throw FormatError(file, "offset " + std::to_string(off.size()) + " is outside 0..NB_VERTICES=" + std::to_string(nbVertices));
      off.push_back(static_cast<int64_t>(v));
    }
  });
  if (withSentinel) {
    if (static_cast<uint64_t>(off.back()) != nbVertices)
      throw FormatError(file, "the last offset is " + std::to_string(off.back()) + ", expected NB_VERTICES=" + std::to_string(nbVertices));
  } else {
    off.push_back(static_cast<int64_t>(nbVertices));
  }
  if (nbStreamlines > 0 && off[0] != 0)
    throw FormatError(file, "the first offset is " + std::to_string(off[0]) + ", expected 0");
  for (size_t i = 1; i < off.size(); ++i)
    if (off[i] < off[i - 1])
      throw FormatError(file, "offsets decrease at streamline " + std::to_string(i - 1));

  readFloats(ar, *positions, posName.dtype, t.points);

  // Per-vertex and per-streamline arrays.
  auto readArrays = [&](const std::vector<std::pair<std::string, const Entry*>>& list, uint64_t tuples,
                      std::vector<NamedArray>& dst, const char* folder) {
    for (const auto& kv : list) {
      ArrayName an;
      if (!parseArrayName(kv.first, an) || an.dtype == DType::Unknown) {
        addNote(rep, file + ": " + folder + "/" + kv.first + " ignored (not a numeric array)");
        continue;
      }
      if (an.components == 0 || an.components > 65536)
        throw FormatError(file, std::string(folder) + "/" + kv.first + " has an invalid component count");
      if (!sizeMatches(kv.second->size, tuples, an.components, dtypeSize(an.dtype)))
        throw FormatError(file, std::string(folder) + "/" + kv.first + " holds " + std::to_string(kv.second->size) +
          " bytes, expected " + std::to_string(tuples) + " x " + std::to_string(an.components) + " x " +
          std::to_string(dtypeSize(an.dtype)));
      NamedArray a;
      a.name = uniqueName(dst, an.base);
      a.components = static_cast<int>(an.components);
      readFloats(ar, *kv.second, an.dtype, a.values);
      dst.push_back(std::move(a));
    }
  };
  readArrays(dpv, nbVertices, t.pointData, "dpv");
  readArrays(dps, nbStreamlines, t.cellData, "dps");

  constexpr size_t kMaxGroups = 64;
  size_t groupCount = 0;
  for (const auto& kv : groups) {
    ArrayName an;
    if (!parseArrayName(kv.first, an) || !isInteger(an.dtype) || an.components != 1) {
      addNote(rep, file + ": groups/" + kv.first + " ignored (not a 1-component integer array)");
      continue;
    }
    if (++groupCount > kMaxGroups) {
      addNote(rep, file + ": groups/" + kv.first + " ignored (more than 64 groups)");
      continue;
    }
    const size_t bs = dtypeSize(an.dtype);
    if (kv.second->size % bs != 0)
      throw FormatError(file, "groups/" + kv.first + " size is not a whole number of indices");
    NamedArray a;
    a.name = uniqueName(t.cellData, "group_" + an.base);
    a.values.assign(static_cast<size_t>(nbStreamlines), 0.f);
    readEntry(ar, *kv.second, bs, [&](const uint8_t* p, size_t n, uint64_t) {
      for (size_t i = 0; i < n; i += bs) {
        uint64_t v;
        if (!loadAsIndex(p + i, an.dtype, v) || v >= nbStreamlines)
          throw FormatError(file, "groups/" + kv.first + " holds a streamline index outside 0..NB_STREAMLINES-1");
        a.values[static_cast<size_t>(v)] = 1.f;
      }
    });
    t.cellData.push_back(std::move(a));
  }

  // Drop empty, short and non-finite streamlines, compacting every array in place.
  const int minPoints = std::max(1, opt.minPoints);
  const size_t ns = static_cast<size_t>(nbStreamlines);
  t.offsets.assign(1, 0);
  t.offsets.reserve(ns + 1);
  size_t wp = 0, ws = 0; // write positions (points, streamlines)
  for (size_t s = 0; s < ns; ++s) {
    const size_t b = static_cast<size_t>(off[s]), e = static_cast<size_t>(off[s + 1]);
    const size_t k = e - b;
    bool keep = true;
    if (k == 0) {
      ++rep.droppedEmpty;
      keep = false;
    } else {
      bool finite = true;
      for (size_t i = 3 * b; i < 3 * e && finite; ++i)
        finite = std::isfinite(t.points[i]);
      if (!finite) {
        if (!opt.dropNonFinite)
          throw FormatError(file, "streamline " + std::to_string(s) + " has a non-finite coordinate");
        ++rep.droppedNonFinite;
        keep = false;
      } else if (k < static_cast<size_t>(minPoints)) {
        ++rep.droppedShort;
        keep = false;
      }
    }
    if (!keep)
      continue;
    if (wp != b) {
      std::memmove(t.points.data() + 3 * wp, t.points.data() + 3 * b, 3 * k * sizeof(float));
      for (NamedArray& a : t.pointData) {
        const size_t c = static_cast<size_t>(a.components);
        std::memmove(a.values.data() + c * wp, a.values.data() + c * b, c * k * sizeof(float));
      }
    }
    if (ws != s)
      for (NamedArray& a : t.cellData) {
        const size_t c = static_cast<size_t>(a.components);
        std::memmove(a.values.data() + c * ws, a.values.data() + c * s, c * sizeof(float));
      }
    wp += k;
    ++ws;
    t.offsets.push_back(static_cast<int64_t>(wp));
  }
  // Vertices not referenced by any streamline (possible only with inconsistent offsets)
  // are cut off with the rest.
  t.points.resize(3 * wp);
  for (NamedArray& a : t.pointData)
    a.values.resize(static_cast<size_t>(a.components) * wp);
  for (NamedArray& a : t.cellData)
    a.values.resize(static_cast<size_t>(a.components) * ws);
  return t;
}

// ---- writing --------------------------------------------------------------------------------

std::string jsonNumber(double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string safeFileName(std::string n, size_t index)
{
  for (char& c : n)
    if (c == '/' || c == '\\' || c == '\0')
      c = '_';
  if (n.empty() || n == "." || n == "..")
    n = "array_" + std::to_string(index);
  return n;
}

} // namespace

Tractogram readTrx(const std::string& path, const TractogramReadOptions& opt, ReadReport* report)
{
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    DirArchive ar(path);
    return readArchive(ar, opt, report);
  }
  ZipArchive ar(path, nullptr, 0);
  return readArchive(ar, opt, report);
}

Tractogram readTrxBuffer(const uint8_t* data, size_t size, const std::string& name, const TractogramReadOptions& opt,
  ReadReport* report)
{
  ZipArchive ar(name, data ? data : reinterpret_cast<const uint8_t*>(""), data ? size : 0);
  return readArchive(ar, opt, report);
}

void writeTrx(const std::string& path, const Tractogram& t)
{
  t.validate();
  const VolumeReference& r = t.reference;
  std::string header = "{\n  \"DIMENSIONS\": [" + std::to_string(r.dimensions[0]) + ", " + std::to_string(r.dimensions[1]) +
    ", " + std::to_string(r.dimensions[2]) + "],\n  \"NB_STREAMLINES\": " + std::to_string(t.numStreamlines()) +
    ",\n  \"NB_VERTICES\": " + std::to_string(t.numPoints()) + ",\n  \"VOXEL_TO_RASMM\": [";
  for (int row = 0; row < 4; ++row) {
    header += row ? ", [" : "[";
    for (int c = 0; c < 4; ++c)
      header += (c ? ", " : "") + jsonNumber(r.voxelToRAS[4 * row + c]);
    header += "]";
  }
  header += "]\n}\n";

  // Everything handed to libzip must stay alive until zip_close.
  std::vector<std::vector<uint8_t>> owned;
  auto littleEndian = [&](const void* p, size_t bytes, size_t elem) -> const void* {
    if (hostIsLittleEndian())
      return p;
    owned.emplace_back(static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + bytes);
    std::vector<uint8_t>& v = owned.back();
    for (size_t i = 0; i < bytes; i += elem)
      std::reverse(v.begin() + static_cast<long>(i), v.begin() + static_cast<long>(i + elem));
    return v.data();
  };
  std::vector<uint64_t> off(t.offsets.begin(), t.offsets.end());

  int code = 0;
  zip_t* za = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!za) {
    zip_error_t err;
    zip_error_init_with_code(&err, code);
    const std::string msg = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw FormatError(path, "cannot create zip: " + msg);
  }
  auto add = [&](const std::string& entry, const void* data, size_t bytes) {
    zip_source_t* src = zip_source_buffer(za, bytes ? data : "", bytes, 0);
    zip_int64_t idx = src ? zip_file_add(za, entry.c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) : -1;
    if (idx < 0) {
      const std::string msg = zip_strerror(za);
      if (src)
        zip_source_free(src);
      zip_discard(za);
      throw FormatError(path, "cannot add '" + entry + "': " + msg);
    }
    // Stored, as the spec recommends: readers can then map arrays straight from the file.
    zip_set_file_compression(za, static_cast<zip_uint64_t>(idx), ZIP_CM_STORE, 0);
  };
  add("header.json", header.data(), header.size());
  add("positions.3.float32", littleEndian(t.points.data(), t.points.size() * 4, 4), t.points.size() * 4);
  add("offsets.uint64", littleEndian(off.data(), off.size() * 8, 8), off.size() * 8);
  size_t i = 0;
  for (const NamedArray& a : t.pointData) {
    add("dpv/" + safeFileName(a.name, i++) + "." + std::to_string(a.components) + ".float32",
      littleEndian(a.values.data(), a.values.size() * 4, 4), a.values.size() * 4);
  }
  i = 0;
  for (const NamedArray& a : t.cellData) {
    add("dps/" + safeFileName(a.name, i++) + "." + std::to_string(a.components) + ".float32",
      littleEndian(a.values.data(), a.values.size() * 4, 4), a.values.size() * 4);
  }
  if (zip_close(za) != 0) {
    const std::string msg = zip_strerror(za);
    zip_discard(za);
    throw FormatError(path, "cannot write zip: " + msg);
  }
}

} // namespace be
