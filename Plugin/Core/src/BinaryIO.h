// Private helpers shared by the tractogram readers and writers: byte order, half floats, a
// streaming byte source over a memory buffer or a file, buffered file output and report notes.
// Nothing here is installed; the public API is be/TractogramIO.h.
#pragma once
#include "be/Error.h"
#include "be/TractogramIO.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace be {
namespace detail {

// ---- byte order ---------------------------------------------------------------------------

inline bool hostIsLittleEndian()
{
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// True when data stored with the given byte order must be swapped on this host.
inline bool needSwap(bool dataIsLittleEndian) { return dataIsLittleEndian != hostIsLittleEndian(); }

inline uint16_t bswap(uint16_t v) { return __builtin_bswap16(v); }
inline uint32_t bswap(uint32_t v) { return __builtin_bswap32(v); }
inline uint64_t bswap(uint64_t v) { return __builtin_bswap64(v); }

// memcpy loads: input buffers have no alignment guarantee (a tck data offset is arbitrary).
inline uint16_t loadU16(const uint8_t* p, bool swap)
{
  uint16_t v;
  std::memcpy(&v, p, 2);
  return swap ? bswap(v) : v;
}
inline uint32_t loadU32(const uint8_t* p, bool swap)
{
  uint32_t v;
  std::memcpy(&v, p, 4);
  return swap ? bswap(v) : v;
}
inline uint64_t loadU64(const uint8_t* p, bool swap)
{
  uint64_t v;
  std::memcpy(&v, p, 8);
  return swap ? bswap(v) : v;
}
inline int16_t loadI16(const uint8_t* p, bool swap) { return static_cast<int16_t>(loadU16(p, swap)); }
inline int32_t loadI32(const uint8_t* p, bool swap) { return static_cast<int32_t>(loadU32(p, swap)); }
inline float loadF32(const uint8_t* p, bool swap)
{
  const uint32_t u = loadU32(p, swap);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline double loadF64(const uint8_t* p, bool swap)
{
  const uint64_t u = loadU64(p, swap);
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

inline void storeU32LE(uint8_t* p, uint32_t v)
{
  if (!hostIsLittleEndian())
    v = bswap(v);
  std::memcpy(p, &v, 4);
}
inline void storeI16LE(uint8_t* p, int16_t v)
{
  uint16_t u = static_cast<uint16_t>(v);
  if (!hostIsLittleEndian())
    u = bswap(u);
  std::memcpy(p, &u, 2);
}
inline void storeI32LE(uint8_t* p, int32_t v) { storeU32LE(p, static_cast<uint32_t>(v)); }
inline void storeF32LE(uint8_t* p, float f)
{
  uint32_t u;
  std::memcpy(&u, &f, 4);
  storeU32LE(p, u);
}

/// IEEE 754 binary16 -> binary32, including subnormals, Inf and NaN.
inline float halfToFloat(uint16_t h)
{
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exp = (h >> 10) & 0x1fu;
  const uint32_t mant = h & 0x3ffu;
  uint32_t bits;
  if (exp == 0) {
    if (mant == 0) {
      bits = sign;
    } else {
      // Subnormal half: value = mant * 2^-24, exactly representable as a normal float.
      const float v = static_cast<float>(mant) * (1.0f / 16777216.0f);
      std::memcpy(&bits, &v, 4);
      bits |= sign;
    }
  } else if (exp == 31) {
    bits = sign | 0x7f800000u | (mant << 13);
  } else {
    bits = sign | ((exp + 112u) << 23) | (mant << 13);
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

/// binary32 -> binary16 with round-to-nearest-even; used by tests and writers only.
inline uint16_t floatToHalf(float f)
{
  uint32_t x;
  std::memcpy(&x, &f, 4);
  const uint16_t sign = static_cast<uint16_t>((x >> 16) & 0x8000u);
  const uint32_t absx = x & 0x7fffffffu;
  if (absx >= 0x7f800000u) // Inf or NaN
    return static_cast<uint16_t>(sign | 0x7c00u | (absx > 0x7f800000u ? 0x200u : 0u));
  if (absx >= 0x477ff000u) // rounds to >= 65520: overflow to Inf
    return static_cast<uint16_t>(sign | 0x7c00u);
  if (absx < 0x38800000u) { // below the smallest normal half: subnormal or zero
    const float a = std::fabs(f) * 16777216.0f; // in units of 2^-24
    return static_cast<uint16_t>(sign | static_cast<uint16_t>(std::nearbyint(a)));
  }
  const uint32_t mant = absx & 0x7fffffu;
  uint32_t h = ((absx >> 23) - 112u) << 10 | (mant >> 13);
  const uint32_t rest = mant & 0x1fffu;
  if (rest > 0x1000u || (rest == 0x1000u && (h & 1u)))
    ++h; // carries into the exponent correctly
  return static_cast<uint16_t>(sign | h);
}

inline bool isFinite3(float x, float y, float z)
{
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

/// Random-access iterator yielding native floats from possibly unaligned bytes, so that
/// vector::insert can append straight from a mapped file: no zero-fill first, one pass.
class UnalignedFloats {
public:
  using iterator_category = std::random_access_iterator_tag;
  using value_type = float;
  using difference_type = std::ptrdiff_t;
  using pointer = const float*;
  using reference = float;

  explicit UnalignedFloats(const uint8_t* p) : p_(p) {}
  float operator*() const
  {
    float f;
    std::memcpy(&f, p_, 4);
    return f;
  }
  float operator[](difference_type i) const { return *(*this + i); }
  UnalignedFloats& operator++() { p_ += 4; return *this; }
  UnalignedFloats operator++(int) { UnalignedFloats r = *this; p_ += 4; return r; }
  UnalignedFloats& operator--() { p_ -= 4; return *this; }
  UnalignedFloats operator--(int) { UnalignedFloats r = *this; p_ -= 4; return r; }
  UnalignedFloats& operator+=(difference_type n) { p_ += 4 * n; return *this; }
  UnalignedFloats& operator-=(difference_type n) { p_ -= 4 * n; return *this; }
  friend UnalignedFloats operator+(UnalignedFloats a, difference_type n) { return a += n; }
  friend UnalignedFloats operator+(difference_type n, UnalignedFloats a) { return a += n; }
  friend UnalignedFloats operator-(UnalignedFloats a, difference_type n) { return a -= n; }
  friend difference_type operator-(const UnalignedFloats& a, const UnalignedFloats& b) { return (a.p_ - b.p_) / 4; }
  friend bool operator==(const UnalignedFloats& a, const UnalignedFloats& b) { return a.p_ == b.p_; }
  friend bool operator!=(const UnalignedFloats& a, const UnalignedFloats& b) { return a.p_ != b.p_; }
  friend bool operator<(const UnalignedFloats& a, const UnalignedFloats& b) { return a.p_ < b.p_; }
  friend bool operator>(const UnalignedFloats& a, const UnalignedFloats& b) { return a.p_ > b.p_; }
  friend bool operator<=(const UnalignedFloats& a, const UnalignedFloats& b) { return a.p_ <= b.p_; }
  friend bool operator>=(const UnalignedFloats& a, const UnalignedFloats& b) { return a.p_ >= b.p_; }

private:
  const uint8_t* p_;
};

/// Faults in the reserved storage of a large output buffer on a helper thread, a bounded
/// distance ahead of the code filling it. In a VM, first-touching multi-GB of fresh memory
/// costs more than parsing it; this moves that cost to another core. The helper never runs
/// more than kAhead past the writer, so the resident set still tracks what is filled.
/// Advisory: without MADV_POPULATE_WRITE (Linux < 5.14) or for small buffers it does nothing.
class BackgroundPrefault {
public:
  BackgroundPrefault(const void* data, size_t bytes)
  {
#ifdef MADV_POPULATE_WRITE
    if (bytes < kMinBytes)
      return;
    const uintptr_t page = 4096;
    begin_ = (reinterpret_cast<uintptr_t>(data) + page - 1) & ~(page - 1);
    end_ = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(page - 1);
    base_ = reinterpret_cast<uintptr_t>(data);
    try {
      thread_ = std::thread([this] { run(); });
    } catch (...) {
      // no thread: the writer takes the faults itself
    }
#else
    (void)data;
    (void)bytes;
#endif
  }
  ~BackgroundPrefault()
  {
    stop_.store(true, std::memory_order_relaxed);
    if (thread_.joinable())
      thread_.join();
  }
  BackgroundPrefault(const BackgroundPrefault&) = delete;
  BackgroundPrefault& operator=(const BackgroundPrefault&) = delete;

  /// The writer has filled `bytes` from the start of the buffer.
  void progress(size_t bytes) { written_.store(bytes, std::memory_order_relaxed); }

private:
  static constexpr size_t kMinBytes = size_t(32) << 20;
  static constexpr size_t kStep = size_t(4) << 20;
  static constexpr size_t kAhead = size_t(64) << 20;

  void run()
  {
#ifdef MADV_POPULATE_WRITE
    uintptr_t at = begin_;
    while (at < end_ && !stop_.load(std::memory_order_relaxed)) {
      const uintptr_t limit = base_ + written_.load(std::memory_order_relaxed) + kAhead;
      if (at >= limit) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      const uintptr_t to = std::min({ end_, limit, at + kStep });
      if (::madvise(reinterpret_cast<void*>(at), to - at, MADV_POPULATE_WRITE) != 0)
        return;
      at = to;
    }
#endif
  }

  uintptr_t base_ = 0, begin_ = 0, end_ = 0;
  std::atomic<size_t> written_{ 0 };
  std::atomic<bool> stop_{ false };
  std::thread thread_;
};

// ---- reports --------------------------------------------------------------------------

inline void addNote(ReadReport& r, const std::string& note)
{
  if (!r.notes.empty())
    r.notes += '\n';
  r.notes += note;
}

/// Makes `name` distinct from the names already in `arrays` (VTK looks arrays up by name).
inline std::string uniqueName(const std::vector<NamedArray>& arrays, const std::string& name)
{
  auto taken = [&](const std::string& n) {
    return std::any_of(arrays.begin(), arrays.end(), [&](const NamedArray& a) { return a.name == n; });
  };
  if (!taken(name))
    return name;
  for (int i = 2;; ++i) {
    const std::string candidate = name + "_" + std::to_string(i);
    if (!taken(candidate))
      return candidate;
  }
}

// ---- streaming input ------------------------------------------------------------------

/// Sequential reader over either a caller's buffer (zero copy) or a file mapped read-only.
/// A mapped file is exposed through a sliding window; pages behind the window are dropped from
/// this process with MADV_DONTNEED (they stay in the page cache), so the resident set holds the
/// output plus one window instead of a second copy of a multi-GB file. Mapping instead of
/// read(2) saves the kernel-to-user copy, the largest cost after filling the output (and
/// measured steadier). The price: a file truncated by another process while it is being read
/// raises SIGBUS, as with any memory-mapped reader (nibabel's TRX memmaps, MRtrix images).
class ByteSource {
public:
  static constexpr size_t kWindow = size_t(8) << 20;

  ByteSource(const uint8_t* data, size_t size) : base_(data), cur_(data), end_(data + size), limit_(data + size) {}

  explicit ByteSource(const std::string& path)
  {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      throw FormatError(path, std::string("cannot open: ") + std::strerror(errno));
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw FormatError(path, "not a regular file");
    }
    mapSize_ = static_cast<size_t>(st.st_size);
    if (mapSize_ > 0) {
      void* m = ::mmap(nullptr, mapSize_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (m == MAP_FAILED) {
        const int e = errno;
        ::close(fd);
        throw FormatError(path, std::string("cannot map: ") + std::strerror(e));
      }
      map_ = static_cast<uint8_t*>(m);
      ::madvise(map_, mapSize_, MADV_SEQUENTIAL);
    }
    ::close(fd);
    base_ = cur_ = map_;
    limit_ = map_ + mapSize_;
    end_ = map_ + std::min(mapSize_, kWindow);
  }
  ~ByteSource()
  {
    if (map_)
      ::munmap(map_, mapSize_);
  }
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;

  /// Size of the whole input (used to bound allocations).
  uint64_t totalSize() const { return static_cast<uint64_t>(limit_ - base_); }
  /// Offset of the cursor from the start of the input.
  uint64_t position() const { return static_cast<uint64_t>(cur_ - base_); }

  const uint8_t* ptr() const { return cur_; }
  size_t avail() const { return static_cast<size_t>(end_ - cur_); }
  void consume(size_t n) { cur_ += n; }

  /// Makes at least min(n, kWindow) bytes available unless the input ends first; returns avail().
  size_t fill(size_t n)
  {
    if (avail() >= n || end_ == limit_)
      return avail();
    slide(std::max(n, kWindow));
    return avail();
  }

  /// Skips n bytes; returns false when the input ends first.
  bool skip(uint64_t n)
  {
    if (n > static_cast<uint64_t>(limit_ - cur_))
      return false;
    cur_ += n;
    if (cur_ > end_)
      end_ = cur_;
    return true;
  }

private:
  void slide(size_t want)
  {
    const uint8_t* oldEnd = end_;
    end_ = cur_ + std::min(want, static_cast<size_t>(limit_ - cur_));
    if (!map_)
      return;
#ifdef MADV_POPULATE_READ
    {
      const uintptr_t pg = 4096;
      const uintptr_t a = reinterpret_cast<uintptr_t>(std::max(oldEnd, cur_)) & ~(pg - 1);
      const uintptr_t b = (reinterpret_cast<uintptr_t>(end_) + pg - 1) & ~(pg - 1);
      if (b > a)
        ::madvise(reinterpret_cast<void*>(a), b - a, MADV_POPULATE_READ);
    }
#endif
    const size_t page = 4096;
    const size_t upTo = static_cast<size_t>(cur_ - map_) & ~(page - 1);
    if (upTo >= released_ + kWindow) {
      ::madvise(map_ + released_, upTo - released_, MADV_DONTNEED);
      released_ = upTo;
    }
  }

  uint8_t* map_ = nullptr;
  size_t mapSize_ = 0;
  size_t released_ = 0;
  const uint8_t* base_ = nullptr;
  const uint8_t* cur_ = nullptr;
  const uint8_t* end_ = nullptr;   ///< end of the current window
  const uint8_t* limit_ = nullptr; ///< end of the input
};

// ---- buffered output ------------------------------------------------------------------

/// fwrite with a large buffer and errors turned into FormatError naming the file.
class FileWriter {
public:
  explicit FileWriter(const std::string& path) : path_(path)
  {
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_)
      throw FormatError(path, std::string("cannot create: ") + std::strerror(errno));
    buf_.reserve(kBuf);
  }
  ~FileWriter()
  {
    if (f_)
      std::fclose(f_);
  }
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  void write(const void* p, size_t n)
  {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    if (buf_.size() + n > kBuf)
      flushBuffer();
    if (n >= kBuf) {
      raw(b, n);
      return;
    }
    buf_.insert(buf_.end(), b, b + n);
  }
  void write(const std::string& s) { write(s.data(), s.size()); }

  /// Rewrites bytes already written (e.g. a header whose counts are known only at the end).
  void patch(uint64_t offset, const void* p, size_t n)
  {
    flushBuffer();
    if (std::fseek(f_, static_cast<long>(offset), SEEK_SET) != 0)
      fail("seek failed");
    raw(static_cast<const uint8_t*>(p), n);
    if (std::fseek(f_, 0, SEEK_END) != 0)
      fail("seek failed");
  }

  void close()
  {
    flushBuffer();
    FILE* f = f_;
    f_ = nullptr;
    if (std::fclose(f) != 0)
      fail("close failed");
  }

private:
  static constexpr size_t kBuf = size_t(4) << 20;
  [[noreturn]] void fail(const char* what)
  {
    throw FormatError(path_, std::string(what) + ": " + std::strerror(errno));
  }
  void raw(const uint8_t* p, size_t n)
  {
    if (n && std::fwrite(p, 1, n, f_) != n)
      fail("write failed");
  }
  void flushBuffer()
  {
    raw(buf_.data(), buf_.size());
    buf_.clear();
  }

  std::string path_;
  FILE* f_ = nullptr;
  std::vector<uint8_t> buf_;
};

} // namespace detail
} // namespace be
