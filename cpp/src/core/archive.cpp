#include "myoctl/core/archive.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>

namespace myoctl {
namespace {

constexpr char kMagic[8] = {'M', 'Y', 'O', 'C', 'T', 'L', 'A', 'R'};
constexpr char kTrailer[4] = {'E', 'N', 'D', '!'};
constexpr std::uint32_t kFormatVersion = 1;
// Guards against absurd lengths read from a corrupt file.
constexpr std::uint64_t kMaxStringBytes = 1u << 20;

enum class Kind : std::uint8_t { kDouble = 1, kInt = 2, kString = 3, kMatrix = 4 };

constexpr bool kHostIsLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// Every number is stored little-endian whatever the host's byte order:
// integers byte by byte, doubles by their IEEE-754 bit pattern.
template <typename T>
std::uint64_t to_bits(T v) {
  static_assert(sizeof(T) <= 8 && std::is_trivially_copyable_v<T>);
  if constexpr (std::is_floating_point_v<T>) {
    static_assert(sizeof(T) == 8 && std::numeric_limits<T>::is_iec559);
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof(bits));
    return bits;
  } else {
    return static_cast<std::uint64_t>(v);  // two's complement for signed values
  }
}

template <typename T>
T from_bits(std::uint64_t bits) {
  if constexpr (std::is_floating_point_v<T>) {
    T v;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  } else {
    return static_cast<T>(bits);
  }
}

template <typename T>
void write_le(std::ostream& out, T v) {
  const std::uint64_t bits = to_bits(v);
  char bytes[sizeof(T)];
  for (std::size_t b = 0; b < sizeof(T); ++b) bytes[b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  out.write(bytes, sizeof(T));
}

// A block of doubles: one write where the host is little-endian already.
void write_doubles(std::ostream& out, const double* v, std::size_t n) {
  if constexpr (kHostIsLittleEndian) {
    out.write(reinterpret_cast<const char*>(v), static_cast<std::streamsize>(sizeof(double) * n));
  } else {
    for (std::size_t k = 0; k < n; ++k) write_le(out, v[k]);
  }
}

void write_string(std::ostream& out, const std::string& s) {
  write_le(out, static_cast<std::uint64_t>(s.size()));
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

// Reads the file front to back, checking every read against its size, so a
// short or corrupt file is a FormatError and nothing is allocated for a size
// the file cannot hold.
class Cursor {
 public:
  explicit Cursor(const std::string& path) : in_(path, std::ios::binary), path_(path) {
    if (!in_) throw IoError(path + ": cannot open for reading");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::size_t>(in_.tellg());
    in_.seekg(0, std::ios::beg);
    if (!in_) throw IoError(path + ": cannot read");
  }

  void read(void* dst, std::size_t n) {
    if (n > remaining()) {
      throw FormatError(path_ + ": truncated file (needed " + std::to_string(n) +
                        " more bytes at offset " + std::to_string(pos_) + ")");
    }
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (!in_) throw IoError(path_ + ": read failed at offset " + std::to_string(pos_));
    pos_ += n;
  }
  template <typename T>
  T pod() {
    unsigned char bytes[sizeof(T)];
    read(bytes, sizeof(T));
    std::uint64_t bits = 0;
    for (std::size_t b = 0; b < sizeof(T); ++b) bits |= static_cast<std::uint64_t>(bytes[b]) << (8 * b);
    return from_bits<T>(bits);
  }
  void doubles(double* dst, std::size_t n) {
    if constexpr (kHostIsLittleEndian) {
      read(dst, sizeof(double) * n);
    } else {
      for (std::size_t k = 0; k < n; ++k) dst[k] = pod<double>();
    }
  }
  std::string string() {
    const auto n = pod<std::uint64_t>();
    if (n > kMaxStringBytes || n > remaining()) {
      throw FormatError(path_ + ": corrupt file (string of " + std::to_string(n) + " bytes at offset " +
                        std::to_string(pos_) + ")");
    }
    std::string s(static_cast<std::size_t>(n), '\0');
    read(s.data(), s.size());
    return s;
  }
  std::size_t remaining() const { return size_ - pos_; }
  const std::string& path() const { return path_; }

 private:
  std::ifstream in_;
  std::string path_;
  std::size_t size_ = 0, pos_ = 0;
};

struct Header {
  std::string type;
  std::uint32_t type_version;
};

Header read_header(Cursor& c) {
  char magic[8];
  if (c.remaining() < sizeof(magic)) throw FormatError(c.path() + ": not a myoctl archive (file too short)");
  c.read(magic, sizeof(magic));
  if (std::memcmp(magic, kMagic, sizeof(magic)) != 0) throw FormatError(c.path() + ": not a myoctl archive (bad magic)");
  const auto format = c.pod<std::uint32_t>();
  if (format != kFormatVersion) {
    throw FormatError(c.path() + ": archive format version " + std::to_string(format) +
                      " is not supported (this build reads version " + std::to_string(kFormatVersion) + ")");
  }
  Header h;
  h.type = c.string();
  h.type_version = c.pod<std::uint32_t>();
  return h;
}

}  // namespace

ArchiveWriter::ArchiveWriter(std::string type, std::uint32_t type_version)
    : type_(std::move(type)), type_version_(type_version) {}

void ArchiveWriter::put(const std::string& key, double value) { entries_[key] = value; }
void ArchiveWriter::put(const std::string& key, std::int64_t value) { entries_[key] = value; }
void ArchiveWriter::put(const std::string& key, const std::string& value) { entries_[key] = value; }
void ArchiveWriter::put(const std::string& key, const Matrix& value) { entries_[key] = value; }

void ArchiveWriter::save(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path + ": cannot open for writing");
    out.write(kMagic, sizeof(kMagic));
    write_le(out, kFormatVersion);
    write_string(out, type_);
    write_le(out, type_version_);
    write_le(out, static_cast<std::uint64_t>(entries_.size()));
    for (const auto& [key, value] : entries_) {
      write_string(out, key);
      if (const auto* d = std::get_if<double>(&value)) {
        write_le(out, Kind::kDouble);
        write_le(out, *d);
      } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
        write_le(out, Kind::kInt);
        write_le(out, *i);
      } else if (const auto* s = std::get_if<std::string>(&value)) {
        write_le(out, Kind::kString);
        write_string(out, *s);
      } else {
        const auto& m = std::get<Matrix>(value);
        write_le(out, Kind::kMatrix);
        write_le(out, static_cast<std::int64_t>(m.rows()));
        write_le(out, static_cast<std::int64_t>(m.cols()));
        write_doubles(out, m.data(), static_cast<std::size_t>(m.size()));
      }
    }
    out.write(kTrailer, sizeof(kTrailer));
    if (!out) throw IoError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot replace file");
  }
}

ArchiveReader::ArchiveReader(const std::string& path, const std::string& expected_type,
                             std::uint32_t max_type_version)
    : path_(path) {
  Cursor c(path);
  const Header h = read_header(c);
  if (h.type != expected_type) {
    throw FormatError(path + ": holds a " + h.type + ", expected a " + expected_type);
  }
  if (h.type_version < 1 || h.type_version > max_type_version) {
    throw FormatError(path + ": " + h.type + " version " + std::to_string(h.type_version) +
                      " is not supported (this build reads versions 1 to " +
                      std::to_string(max_type_version) + ")");
  }
  type_version_ = h.type_version;
  const auto count = c.pod<std::uint64_t>();
  for (std::uint64_t e = 0; e < count; ++e) {
    std::string key = c.string();
    const auto kind = c.pod<Kind>();
    switch (kind) {
      case Kind::kDouble: entries_[key] = c.pod<double>(); break;
      case Kind::kInt: entries_[key] = c.pod<std::int64_t>(); break;
      case Kind::kString: entries_[key] = c.string(); break;
      case Kind::kMatrix: {
        const auto rows = c.pod<std::int64_t>();
        const auto cols = c.pod<std::int64_t>();
        if (rows < 0 || cols < 0 ||
            (rows > 0 && static_cast<std::uint64_t>(cols) > c.remaining() / sizeof(double) / static_cast<std::uint64_t>(rows))) {
          throw FormatError(path + ": truncated or corrupt matrix '" + key + "'");
        }
        Matrix m(rows, cols);
        c.doubles(m.data(), static_cast<std::size_t>(m.size()));
        entries_[key] = std::move(m);
        break;
      }
      default:
        throw FormatError(path + ": corrupt entry '" + key + "' (unknown kind)");
    }
  }
  char trailer[4];
  c.read(trailer, sizeof(trailer));
  if (std::memcmp(trailer, kTrailer, sizeof(trailer)) != 0) throw FormatError(path + ": corrupt file (bad trailer)");
}

const ArchiveReader::Value& ArchiveReader::find(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw FormatError(path_ + ": missing entry '" + key + "'");
  return it->second;
}

namespace {
template <typename T>
const T& as(const std::string& path, const std::string& key, const std::variant<double, std::int64_t, std::string, Matrix>& v,
            const char* kind) {
  if (const auto* p = std::get_if<T>(&v)) return *p;
  throw FormatError(path + ": entry '" + key + "' is not a " + kind);
}
}  // namespace

double ArchiveReader::get_double(const std::string& key) const { return as<double>(path_, key, find(key), "double"); }
std::int64_t ArchiveReader::get_int(const std::string& key) const { return as<std::int64_t>(path_, key, find(key), "integer"); }
std::string ArchiveReader::get_string(const std::string& key) const { return as<std::string>(path_, key, find(key), "string"); }
Matrix ArchiveReader::get_matrix(const std::string& key) const { return as<Matrix>(path_, key, find(key), "matrix"); }
Vector ArchiveReader::get_vector(const std::string& key) const {
  const Matrix& m = as<Matrix>(path_, key, find(key), "matrix");
  if (m.cols() != 1) throw FormatError(path_ + ": entry '" + key + "' is not a vector");
  return m.col(0);
}

std::string archive_type(const std::string& path) {
  Cursor c(path);
  return read_header(c).type;
}

}  // namespace myoctl
