// Every malformed mission in tests/data/bad_missions/ gives the diagnostics its `# expect:` lines
// name (severity, line, field, text) and no other error: syntax errors stop parsing, every
// semantic violation is reported.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "hector/config/document.hpp"

namespace hector::config {
namespace {

namespace fs = std::filesystem;

struct Expect {
  bool warning = false;
  int line = 0;
  std::string field;
  std::string text;
};

std::vector<Expect> ReadExpectations(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Expect> out;
  const std::regex kExpect("^# expect: (error|warning) ([0-9]+) (\\S+) (.+)$");
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_match(l, m, kExpect)) continue;
    out.push_back({m[1] == "warning", std::stoi(m[2]), m[3] == "-" ? "" : m[3].str(), m[4]});
  }
  return out;
}

TEST(BadMissions, EachGivesTheExpectedDiagnosticAtTheExpectedLine) {
  const fs::path dir = fs::path(HECTOR_SOURCE_DIR) / "tests" / "data" / "bad_missions";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".textproto") continue;
    ++files;
    const auto expected = ReadExpectations(entry.path());
    ASSERT_FALSE(expected.empty()) << entry.path() << " has no # expect: line";
    auto doc = LoadDocument(entry.path().string());
    std::string dump;
    for (const auto& d : doc.diagnostics) dump += d.ToString() + "\n";
    std::size_t expected_errors = 0;
    for (const auto& e : expected) {
      expected_errors += e.warning ? 0 : 1;
      auto it = std::find_if(doc.diagnostics.begin(), doc.diagnostics.end(), [&](const auto& d) {
        return d.field == e.field && d.where.line == e.line &&
               (d.severity == Diagnostic::Severity::kWarning) == e.warning &&
               d.message.find(e.text) != std::string::npos;
      });
      EXPECT_NE(it, doc.diagnostics.end())
          << entry.path().filename() << ": expected " << (e.warning ? "warning" : "error")
          << " at line " << e.line << " field '" << e.field << "' with '" << e.text << "'\n"
          << dump;
      if (it != doc.diagnostics.end()) {
        EXPECT_GT(it->where.column, 0);
        EXPECT_EQ(it->where.file, entry.path().string());
        // The printed form keeps file:line:column: field: message.
        EXPECT_EQ(it->ToString().rfind(entry.path().string() + ":" + std::to_string(e.line) + ":", 0),
                  0u);
      }
    }
    std::size_t errors = std::count_if(doc.diagnostics.begin(), doc.diagnostics.end(),
                                       [](const auto& d) { return d.severity == Diagnostic::Severity::kError; });
    EXPECT_EQ(errors, expected_errors) << entry.path().filename() << "\n" << dump;
    const bool only_warnings = expected_errors == 0;
    EXPECT_EQ(doc.ok(), only_warnings) << entry.path().filename();
  }
  EXPECT_GE(files, 9);
}

TEST(BadMissions, ShippedDocumentsLoadWithoutErrors) {
  for (const char* f : {"data/aircraft/bo105.textproto", "data/missions/patm.textproto",
                        "data/missions/lem.textproto"}) {
    auto doc = LoadDocument(std::string(HECTOR_SOURCE_DIR) + "/" + f);
    std::string dump;
    for (const auto& d : doc.diagnostics) dump += d.ToString() + "\n";
    EXPECT_TRUE(doc.ok()) << f << "\n" << dump;
  }
}

}  // namespace
}  // namespace hector::config
