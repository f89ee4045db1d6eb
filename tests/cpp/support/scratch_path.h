// Where a test writes its scratch files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace myoctl::test {

// A path for a scratch file named `name`, unique to this process: ctest runs
// each test case as its own process, several at once (-j), so two cases that
// wrote the same fixed name would read each other's files. In /dev/shm where
// the machine has it, since the corruption tests and the fuzzer write and load
// tens of thousands of small files, else in the temporary folder.
inline std::string scratch_path(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
  return (dir / ("myoctl_" + std::to_string(::getpid()) + "_" + name)).string();
}

// A scratch_path that is removed when the object is destroyed: for a
// function-local static (the fuzzer's one input file), at the process's
// normal exit, so a fuzz run leaves nothing in /dev/shm.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) : path_(scratch_path(name)) {}
  ~ScratchFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace myoctl::test
