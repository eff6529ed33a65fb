#pragma once
// The readers under test take a path, so the fuzz input goes through a file: one per process
// (libFuzzer's -fork and -jobs run several), rewritten for each input, removed at exit. In memory
// (/dev/shm) unless TMPDIR says otherwise: on a disk, ext4 flushes a file rewritten through a
// truncation at its close, and the run went 50 times slower (400 against 20,000 inputs a second).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace quv::fuzz {

class TempFile {
 public:
  TempFile() {
    const char* dir = std::getenv("TMPDIR");
    const char* base = dir && *dir ? dir : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
    std::string tmpl = std::string(base) + "/quv-fuzz-XXXXXX";
    const int fd = mkstemp(tmpl.data());
    if (fd < 0) {
      std::perror("quv-fuzz: mkstemp");
      std::abort();  // not a finding in the code under test: the harness cannot run
    }
    close(fd);
    path_ = tmpl;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  /// The file now holds exactly these bytes.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
      std::perror("quv-fuzz: writing the input file");
      std::abort();
    }
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace quv::fuzz
