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

//! The bytes of a file; empty when it is missing or cannot be read (callers
//! that must tell the two apart check the path first).
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace kenning

#endif  // KENNING_BASE_PATHS_H_
