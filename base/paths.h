#ifndef KENNING_BASE_PATHS_H_
#define KENNING_BASE_PATHS_H_

#include <filesystem>
#include <optional>
#include <string>

namespace kenning {

//! The folder with the shared data (scene15, the MobileNetV2 model, Places365
//! metadata): $KENNING_SHARED when set, else the path configured at build time
//! (CMake cache variable KENNING_SHARED, default <source>/../shared). The data
//! is read in place, never copied.
std::filesystem::path SharedDataPath();

//! SharedDataPath() / relative when that file or folder exists, else nullopt,
//! so callers and tests can skip cleanly without the shared data.
std::optional<std::filesystem::path> FindSharedData(const std::filesystem::path& relative);

//! The bytes of a file, in one read of its size (a pipe or a /proc file, which
//! report none, as a stream); nullopt when it cannot be opened.
std::optional<std::string> ReadWholeFile(const std::filesystem::path& path);

//! ReadWholeFile, empty when the file cannot be opened.
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace kenning

#endif  // KENNING_BASE_PATHS_H_
