#pragma once
// Helpers shared by the fuzz targets (tests/fuzz/*_fuzz.cpp). They compile with clang for
// libFuzzer and with gcc for the replay tests, so nothing here needs clang's FuzzedDataProvider.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace hector::fuzz {

/// A file of the source tree (HECTOR_SOURCE_DIR is compiled in by tests/fuzz/CMakeLists.txt).
inline std::string SourcePath(const std::string& relative) {
  return std::string(HECTOR_SOURCE_DIR) + "/" + relative;
}

inline std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteFileText(const std::string& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

/// A property of the code under test does not hold: print it and abort, which libFuzzer reports as
/// a crash (and saves the input) and the replay test reports as a failure.
[[noreturn]] inline void Violated(const std::string& what) {
  std::fprintf(stderr, "fuzz property violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Consumes the fuzz input front to back; past the end every read yields zeros / empty.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const { return size_ - pos_; }

  std::uint8_t U8() { return pos_ < size_ ? data_[pos_++] : 0; }

  std::uint16_t U16() { return static_cast<std::uint16_t>(U8() | (U8() << 8)); }

  std::uint32_t U32() {
    return static_cast<std::uint32_t>(U16()) | (static_cast<std::uint32_t>(U16()) << 16);
  }

  /// Up to `n` bytes (fewer at the end of the input).
  std::string_view Bytes(std::size_t n) {
    n = n < remaining() ? n : remaining();
    std::string_view out(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return out;
  }

  std::string_view Rest() { return Bytes(remaining()); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A scratch directory for targets whose loaders read files (removed at exit).
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "hector-fuzz-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Violated("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace hector::fuzz
