#pragma once
// Reading what a test's commands wrote: a text file, and a JSON document (a file that is not JSON
// yields a discarded value, which the callers' assertions report).
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace hector::test {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The non-empty lines of a command's output.
inline std::vector<std::string> NonEmptyLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

inline nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ReadText(path), nullptr, false); }

}  // namespace hector::test
