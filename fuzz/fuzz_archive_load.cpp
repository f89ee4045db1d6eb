// libFuzzer target: every input is loaded as an archive of every archived
// class (tests/cpp/support/archived_classes.h), twice: as it is, and resealed
// (reseal_archive: its size field and CRC recomputed), since a mutated input
// almost never passes the checksum and the checks behind it are what the
// fuzzer is for. A load must either raise FormatError or give a model that
// can be used (predict, update, predict: each either works or raises the
// learner's own clean error, archived_classes.cpp); anything else — a crash,
// a sanitizer report, another exception out of the load, an allocation
// beyond libFuzzer's limit — is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "../tests/cpp/support/archived_classes.h"
#include "../tests/cpp/support/scratch_path.h"
#include "myoctl/core/archive.h"

namespace {

void load_as_every_class(const std::string& bytes) {
  static const myoctl::test::ScratchFile file("fuzz_archive_input.bin");
  for (const auto& c : myoctl::test::archived_classes()) {
    try {
      c.load_bytes(file.path(), bytes);
    } catch (const myoctl::FormatError&) {
      // rejected: what a corrupt archive must do
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fuzz_archive_load: loading as %s raised: %s\n", c.name.c_str(), e.what());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  load_as_every_class(bytes);
  myoctl::reseal_archive(bytes);
  load_as_every_class(bytes);
  return 0;
}
