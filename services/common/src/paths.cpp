#include "hector/common/paths.hpp"

namespace hector {

std::filesystem::path ExecutableDir() {
  return std::filesystem::canonical("/proc/self/exe").parent_path();
}

std::filesystem::path ShareDir() { return ExecutableDir().parent_path() / "share" / "hector"; }

}  // namespace hector
