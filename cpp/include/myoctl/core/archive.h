// Versioned binary archives: how every learned model is saved and loaded.
//
// Layout (every number little-endian on every host; doubles as their
// IEEE-754 bit pattern, so an archive moves between machines):
//   "MYOCTLAR"            8-byte magic
//   u32 format version    (kFormatVersion; the container layout)
//   str type              the class saved, e.g. "IncrementalGP"
//   u32 type version      the class's own layout version
//   u64 entry count, then entries: str key, u8 kind, payload
//   "END!"                4-byte trailer
// where str = u64 length + bytes and a matrix payload = i64 rows, i64 cols,
// rows*cols doubles in column-major order.
//
// The reader goes through the file once, front to back, checking each read
// against the file's size (a corrupt length raises before anything is
// allocated for it). A file that is not an archive, holds another type, has a
// type version the reader does not support, or ends early raises FormatError
// naming the file and what was wrong. Failing to open or write a file raises
// IoError.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>

#include "myoctl/core/types.h"

namespace myoctl {

// The file exists but its content is not what the reader expects.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file could not be opened, read or written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArchiveWriter {
 public:
  ArchiveWriter(std::string type, std::uint32_t type_version);

  void put(const std::string& key, double value);
  void put(const std::string& key, std::int64_t value);
  void put(const std::string& key, const std::string& value);
  void put(const std::string& key, const Matrix& value);
  void put(const std::string& key, const Vector& value) { put(key, Matrix(value)); }

  // Writes the archive to `path` (written to a temporary name first, then
  // renamed, so a crash never leaves a half-written model under `path`).
  void save(const std::string& path) const;

 private:
  using Value = std::variant<double, std::int64_t, std::string, Matrix>;
  std::string type_;
  std::uint32_t type_version_;
  std::map<std::string, Value> entries_;
};

class ArchiveReader {
 public:
  // Reads `path`, which must hold an archive of `expected_type` whose type
  // version is in [1, max_type_version].
  ArchiveReader(const std::string& path, const std::string& expected_type,
                std::uint32_t max_type_version);

  std::uint32_t type_version() const { return type_version_; }
  bool has(const std::string& key) const { return entries_.count(key) != 0; }

  double get_double(const std::string& key) const;
  std::int64_t get_int(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  Matrix get_matrix(const std::string& key) const;
  // A matrix entry with one column.
  Vector get_vector(const std::string& key) const;

 private:
  using Value = std::variant<double, std::int64_t, std::string, Matrix>;
  const Value& find(const std::string& key) const;
  std::string path_;
  std::uint32_t type_version_ = 0;
  std::map<std::string, Value> entries_;
};

// The type stored in the archive at `path`; reads only the header (the
// magic, the format version and the type), not the entries.
std::string archive_type(const std::string& path);

}  // namespace myoctl
