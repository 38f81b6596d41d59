#ifndef KENNING_TESTS_FUZZ_FUZZ_TEMP_DIR_H_
#define KENNING_TESTS_FUZZ_FUZZ_TEMP_DIR_H_

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace kenning::fuzz {

//! A directory private to this process under $TMPDIR (else /tmp), removed
//! when the process exits normally, for code under test that reads files.
//! Named kenning-fuzz-N with the lowest N not taken (mkdir is atomic, so two
//! processes never share one): in the empty TMPDIR scripts/fuzz gives each
//! target, the name, and every message that quotes a path, is the same in
//! every run.
inline const std::filesystem::path& TempDir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      const char* tmp = std::getenv("TMPDIR");
      const std::string base = std::string(tmp && *tmp ? tmp : "/tmp") + "/kenning-fuzz-";
      for (int n = 0;; ++n) {
        path = base + std::to_string(n);
        if (mkdir(path.c_str(), 0700) == 0) break;
        if (errno != EEXIST) {
          std::perror(("fuzz: mkdir " + path.string()).c_str());
          std::abort();
        }
      }
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static Dir dir;
  return dir.path;
}

//! Writes `size` bytes to TempDir()/name (replacing it) and returns the path.
inline std::filesystem::path WriteTempFile(const std::string& name, const uint8_t* data,
                                           size_t size) {
  std::filesystem::path path = TempDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace kenning::fuzz

#endif  // KENNING_TESTS_FUZZ_FUZZ_TEMP_DIR_H_
