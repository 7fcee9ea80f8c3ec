// Checkpoint files: a byte archive with a header that names the build and the scene, and
// a checksum, written atomically (docs/reliability.md, "Checkpoints").
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "flumen/error.hpp"

namespace flumen {

// What identifies the writer of a checkpoint and the run it belongs to.
struct CheckpointHeader {
  std::string version, build_tag, source_id;  // flumen version, compiler tag, source commit
  std::int64_t plugin_abi = 0;
  std::int64_t dimension = 0;
  std::uint64_t scene_hash = 0;  // of the resolved scene JSON (overrides applied)
  std::string invocation;        // JSON: how to remake the run (`flumen resume` reads it)
};

// The header of this build (scene_hash, dimension and invocation left for the caller).
CheckpointHeader this_build_header();
// The commit this build was configured from ("unknown" outside a git checkout).
const char* source_id();

// Appends plain values and arrays of trivially copyable values, little-endian as in
// memory (checkpoints are for the machine and build that wrote them).
class ArchiveWriter {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void i64(std::int64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  template <class T>
  void array(const T* data, std::size_t n) {
    static_assert(std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>,
                  "plain values only (Eigen fixed-size types are)");
    u64(n);
    raw(data, n * sizeof(T));
  }
  template <class T>
  void array(const std::vector<T>& v) {
    array(v.data(), v.size());
  }
  void raw(const void* data, std::size_t n) { bytes_.append(static_cast<const char*>(data), n); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what an ArchiveWriter wrote; a read past the end throws an InputError naming
// the file (a checkpoint truncated inside a valid length cannot pass the checksum, so
// this means a writer and reader that disagree).
class ArchiveReader {
 public:
  ArchiveReader(const std::string& bytes, std::string file)
      : bytes_(bytes), file_(std::move(file)) {}
  std::uint64_t u64() { return value<std::uint64_t>(); }
  std::int64_t i64() { return value<std::int64_t>(); }
  double f64() { return value<double>(); }
  std::string str() {
    const std::size_t n = count(1);
    std::string s(bytes_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> array() {
    static_assert(std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>,
                  "plain values only (Eigen fixed-size types are)");
    const std::size_t n = count(sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(static_cast<void*>(v.data()), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  // An array of exactly n values into `out` (a particle column).
  template <class T>
  void array_into(T* out, std::size_t n, const std::string& what) {
    const std::size_t m = count(sizeof(T));
    if (m != n)
      throw InputError(file_ + ": " + what + " holds " + std::to_string(m) + " values, expected " +
                       std::to_string(n));
    if (n) std::memcpy(static_cast<void*>(out), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  std::size_t position() const { return pos_; }
  const std::string& file() const { return file_; }

 private:
  template <class T>
  T value() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::size_t count(std::size_t size) {
    const std::uint64_t n = u64();
    if (size && n > (bytes_.size() - pos_) / size) need(bytes_.size() + 1);
    return static_cast<std::size_t>(n);
  }
  void need(std::size_t n) const {
    if (n > bytes_.size() - pos_)
      throw InputError(file_ + ": the checkpoint ends early (its reader and writer disagree)");
  }
  const std::string& bytes_;
  std::string file_;
  std::size_t pos_ = 0;
};

// Writes header and payload to `path` atomically: into path.tmp, fsync, rename over
// `path`, fsync of the folder; the previous checkpoint stays whole until the rename.
// Throws SimulationError naming the file and the system's reason (a full disk).
void write_checkpoint_file(const std::string& path, const CheckpointHeader& header,
                           const std::string& payload);

// Reads a checkpoint, refusing (InputError, naming the file and the reason) one that is
// not a checkpoint, truncated, corrupted (checksum), of another format, or written by
// another build or plugin ABI. Returns the header and fills `payload`.
CheckpointHeader read_checkpoint_file(const std::string& path, std::string& payload);

}  // namespace flumen
