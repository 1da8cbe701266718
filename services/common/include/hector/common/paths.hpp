#pragma once
#include <filesystem>

namespace hector {

/// Directory of the running executable (/proc/self/exe).
std::filesystem::path ExecutableDir();
/// Shipped runtime data: <exe dir>/../share/hector (the build tree mirrors the install tree).
std::filesystem::path ShareDir();

}  // namespace hector
