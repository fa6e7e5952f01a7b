#pragma once
/// @file Bounds-checked little-endian reads and writes over byte buffers, and
/// a read-only memory map of a file. Internal to the recording readers.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace laflector::sensors::detail {

/// Reads little-endian values from [data, data + size); every read checks the
/// bounds and returns false instead of running past the end.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <typename T>
  bool read(T& v) {
    if (size_ - pos_ < sizeof(T)) return false;
    std::memcpy(&v, data_ + pos_, sizeof(T));  // host is little-endian (x86/ARM)
    pos_ += sizeof(T);
    return true;
  }
  bool readBytes(std::size_t n, const uint8_t*& out) {
    if (size_ - pos_ < n) return false;
    out = data_ + pos_;
    pos_ += n;
    return true;
  }
  bool skip(std::size_t n) {
    if (size_ - pos_ < n) return false;
    pos_ += n;
    return true;
  }
  /// Aligns the position to `a` bytes counted from `origin` (CDR).
  bool align(std::size_t a, std::size_t origin) {
    const std::size_t rel = pos_ - origin;
    const std::size_t pad = (a - rel % a) % a;
    return skip(pad);
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  const uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  void seek(std::size_t p) { pos_ = p <= size_ ? p : size_; }

 private:
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Appends little-endian values to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}
  template <typename T>
  void write(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void writeBytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void writeString(const std::string& s) { writeBytes(s.data(), s.size()); }

 private:
  std::vector<uint8_t>& out_;
};

/// A whole file in memory: memory-mapped read-only (empty files and files
/// that cannot be mapped are read into a buffer instead).
class MappedFile {
 public:
  /// Throws InputError naming the path when it cannot be opened.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  /// The bytes [begin, end) will not be read again soon: their pages leave
  /// the process's resident memory (madvise DONTNEED; the page cache keeps
  /// them, a later read maps them back). Streaming readers call it behind
  /// their read position so that resident memory does not grow with the
  /// file. No-op for a file read into memory.
  void forget(std::size_t begin, std::size_t end) const;

 private:
  const uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  void* map_ = nullptr;
  std::vector<uint8_t> buffer_;
};

}  // namespace laflector::sensors::detail
