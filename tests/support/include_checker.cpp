#include "include_checker.hpp"

#include <fstream>
#include <regex>

namespace hector::test {

namespace fs = std::filesystem;

std::vector<std::string> ForbiddenIncludePatterns(const std::vector<std::string>& idl_basenames) {
  std::vector<std::string> p = {"fastdds/", "fastrtps/", "fastcdr/", "google/protobuf", ".pb.h"};
  for (const auto& b : idl_basenames) {
    p.push_back(b + ".h");
    p.push_back(b + "PubSubTypes.h");
  }
  return p;
}

std::vector<IncludeViolation> CheckIncludes(const std::vector<fs::path>& roots,
                                            const std::vector<std::string>& patterns) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  static const std::vector<std::string> kExt = {".h", ".hpp", ".hh", ".cpp", ".cc", ".cxx", ".ipp"};
  std::vector<IncludeViolation> out;
  for (const auto& root : roots) {
    if (!fs::exists(root)) continue;
    std::vector<fs::path> files;
    if (fs::is_regular_file(root)) {
      files.push_back(root);
    } else {
      for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (!e.is_regular_file()) continue;
        auto ext = e.path().extension().string();
        if (std::find(kExt.begin(), kExt.end(), ext) != kExt.end()) files.push_back(e.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::ifstream in(f);
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        std::smatch m;
        if (!std::regex_search(line, m, kInclude)) continue;
        std::string inc = m[1].str();
        std::string base = fs::path(inc).filename().string();
        for (const auto& p : patterns) {
          bool hit = p.back() == '/' || p.find('/') != std::string::npos || p == ".pb.h"
                         ? inc.find(p) != std::string::npos
                         : base == p;
          if (hit) {
            out.push_back({f.string(), n, inc, "core code must not include " + p});
            break;
          }
        }
      }
    }
  }
  return out;
}

std::vector<fs::path> CoreFolders(const fs::path& source_root) {
  std::vector<fs::path> out = {source_root / "services" / "common"};
  for (const auto* top : {"services", "orchestrator"}) {
    auto dir = source_root / top;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (e.is_directory() && e.path().filename() == "core") out.push_back(e.path());
    }
  }
  return out;
}

}  // namespace hector::test
