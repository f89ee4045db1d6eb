#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "../support/count_allocations.h"
#include "myoctl/core/archive.h"

namespace myoctl {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("myoctl_test_" + name)).string();
}

std::string write_sample(const std::string& name, std::uint32_t version = 2) {
  ArchiveWriter w("Sample", version);
  w.put("alpha", 1.5);
  w.put("count", std::int64_t{42});
  w.put("kind", std::string("se"));
  Matrix m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  w.put("m", m);
  w.put("v", Vector(Vector::LinSpaced(4, 0.0, 1.0)));
  const std::string path = temp_path(name);
  w.save(path);
  return path;
}

// Little-endian bytes of `value`, assembled by hand (not by the writer).
void le(std::string& out, std::uint64_t value, int bytes) {
  for (int b = 0; b < bytes; ++b) out.push_back(static_cast<char>((value >> (8 * b)) & 0xff));
}
void le_double(std::string& out, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  le(out, bits, 8);
}
void le_string(std::string& out, const std::string& s) {
  le(out, s.size(), 8);
  out += s;
}

// The documented layout (archive.h) of a Tiny archive, version 3, holding
// d = -2.5, i = -7 and m = [0.5; 3.0], byte by byte.
std::string tiny_archive_bytes() {
  std::string b = "MYOCTLAR";
  le(b, 1, 4);  // format version
  le_string(b, "Tiny");
  le(b, 3, 4);  // type version
  le(b, 3, 8);  // entries, by key
  le_string(b, "d");
  b.push_back(1);
  le_double(b, -2.5);
  le_string(b, "i");
  b.push_back(2);
  le(b, static_cast<std::uint64_t>(std::int64_t{-7}), 8);
  le_string(b, "m");
  b.push_back(4);
  le(b, 2, 8);
  le(b, 1, 8);
  le_double(b, 0.5);
  le_double(b, 3.0);
  return b + "END!";
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(Archive, WriterEmitsTheDocumentedLittleEndianLayout) {
  ArchiveWriter w("Tiny", 3);
  w.put("i", std::int64_t{-7});
  w.put("d", -2.5);
  Matrix m(2, 1);
  m << 0.5, 3.0;
  w.put("m", m);
  const std::string path = temp_path("tiny_written");
  w.save(path);
  EXPECT_EQ(file_bytes(path), tiny_archive_bytes());
  std::filesystem::remove(path);
}

TEST(Archive, ReaderDecodesTheDocumentedLittleEndianLayout) {
  const std::string path = temp_path("tiny_by_hand");
  std::ofstream(path, std::ios::binary) << tiny_archive_bytes();
  ArchiveReader r(path, "Tiny", 3);
  EXPECT_EQ(r.type_version(), 3u);
  EXPECT_EQ(r.get_double("d"), -2.5);
  EXPECT_EQ(r.get_int("i"), -7);
  EXPECT_EQ(r.get_vector("m"), (Vector(2) << 0.5, 3.0).finished());
  std::filesystem::remove(path);
}

TEST(Archive, ArchiveTypeReadsOnlyTheHeader) {
  // The same header before a 64-byte and a 4 MB body: reading the type costs
  // the same either way (a reader of the whole file allocates for its size).
  const std::string header = tiny_archive_bytes().substr(0, 8 + 4 + 8 + 4 + 4);
  const std::string small = temp_path("header_small"), large = temp_path("header_large");
  std::ofstream(small, std::ios::binary) << header << std::string(64, 'x');
  std::ofstream(large, std::ios::binary) << header << std::string(4 << 20, 'x');
  std::string a, b;
  const long n_small = test::count_allocations([&] { a = archive_type(small); });
  const long n_large = test::count_allocations([&] { b = archive_type(large); });
  EXPECT_EQ(a, "Tiny");
  EXPECT_EQ(b, "Tiny");
  EXPECT_EQ(n_large, n_small);
  std::filesystem::remove(small);
  std::filesystem::remove(large);
}

TEST(Archive, RoundTripKeepsEveryEntryExactly) {
  const std::string path = write_sample("roundtrip");
  ArchiveReader r(path, "Sample", 2);
  EXPECT_EQ(r.type_version(), 2u);
  EXPECT_EQ(r.get_double("alpha"), 1.5);
  EXPECT_EQ(r.get_int("count"), 42);
  EXPECT_EQ(r.get_string("kind"), "se");
  Matrix m = r.get_matrix("m");
  ASSERT_EQ(m.rows(), 2);
  ASSERT_EQ(m.cols(), 3);
  EXPECT_EQ(m(1, 2), 6.0);
  EXPECT_EQ(r.get_vector("v"), Vector::LinSpaced(4, 0.0, 1.0));
  EXPECT_EQ(archive_type(path), "Sample");
  std::remove(path.c_str());
}

TEST(Archive, WrongTypeOrNewerVersionIsRejectedClearly) {
  const std::string path = write_sample("version", 3);
  try {
    ArchiveReader r(path, "Sample", 2);
    FAIL() << "newer version accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("version 3 is not supported"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ArchiveReader(path, "Other", 3), FormatError);
  std::remove(path.c_str());
}

TEST(Archive, EveryTruncationIsDetected) {
  const std::string path = write_sample("truncated");
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(n));
    EXPECT_THROW(ArchiveReader(path, "Sample", 2), FormatError) << "cut at " << n;
  }
  std::remove(path.c_str());
}

TEST(Archive, MissingFileIsAnIoErrorAndMissingEntryAFormatError) {
  EXPECT_THROW(ArchiveReader("/nonexistent/dir/x.bin", "Sample", 1), IoError);
  const std::string path = write_sample("missing");
  ArchiveReader r(path, "Sample", 2);
  EXPECT_THROW(r.get_double("nope"), FormatError);
  EXPECT_THROW(r.get_double("kind"), FormatError);  // wrong kind
  std::remove(path.c_str());
}

}  // namespace
}  // namespace myoctl
