#pragma once
// The dependency rule checker (architecture §2): no Fast DDS, Fast CDR, protobuf or generated
// IDL header may be included under a core/ folder.
#include <filesystem>
#include <string>
#include <vector>

namespace hector::test {

struct IncludeViolation {
  std::string file;
  int line = 0;
  std::string include;
  std::string rule;
};

/// Forbidden include patterns; `idl_basenames` are the IDL files whose generated headers
/// (<base>.h, <base>PubSubTypes.h) are forbidden too.
std::vector<std::string> ForbiddenIncludePatterns(const std::vector<std::string>& idl_basenames);

/// Scans every C++ source under `roots` (.h .hpp .hh .cpp .cc .cxx and .ipp).
std::vector<IncludeViolation> CheckIncludes(const std::vector<std::filesystem::path>& roots,
                                            const std::vector<std::string>& patterns);

/// Every folder named `core` under services/ and orchestrator/, plus services/common.
std::vector<std::filesystem::path> CoreFolders(const std::filesystem::path& source_root);

}  // namespace hector::test
