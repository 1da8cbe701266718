// Fuzz target `documents`: every document kind through the entry points `hector validate`, the
// services and the orchestrator use. The first input byte picks the kind, the rest is the text.
// Loaders must answer any text with diagnostics (never throw, except where the API documents
// a ConfigError), and a document they accept must convert without throwing.
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "hector/common/errors.hpp"
#include "hector/config/document.hpp"
#include "hector/config/launch.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/mission_loader.hpp"
#include "hector/mission/study_loader.hpp"
#include "hector/trim/aircraft_loader.hpp"

namespace {

namespace fs = std::filesystem;
using hector::fuzz::SourcePath;

enum Kind : std::uint8_t {
  kValidate = 0,            // config::ParseDocument, the type from the proto-message line
  kMission,                 // mission::ParseMission
  kAircraft,                // trim::ParseAircraftModel
  kEngine,                  // engine::LoadEngineModel of the text as an engine document file
  kResolvedEngine,          // engine::ParseEngineModel (what hector-engine parses)
  kEngineCalibration,       // the shipped engine loaded with the text as its calibration file
  kCombustor,               // emissions::LoadCombustor of the text as a combustor document file
  kResolvedCombustor,       // emissions::ParseResolvedCombustor (what hector-emissions parses)
  kCombustorCalibration,    // the shipped combustor loaded with the text as its calibration
  kPerformanceStudy,        // mission::ParsePerformanceStudy
  kPayloadRangeStudy,       // mission::ParsePayloadRangeStudy
  kSweepStudy,              // mission::ParseSweepStudy
  kLaunch,                  // hector.doc.Launch through ParseDocument, then config::PlanLaunch
  kThermo,                  // emissions::ThermoDatabase::Parse (the equilibrium service's thermo)
  kKindCount
};

/// A tree the file-reading loaders work in, so relative references resolve exactly as in data/:
/// engine-maps and thermo link to the shipped data; `engines` holds a copy of the shipped
/// calibration (for an engine text, which names it), `engines-cal` a link to the shipped engine
/// (for a calibration text, written where the engine looks for it), `combustors` a link to the
/// shipped combustor. Inputs are only ever written as regular files of the scratch tree, never
/// through a link into data/.
struct Scratch {
  hector::fuzz::ScratchDir dir;
  fs::path engines = dir.path() / "engines";
  fs::path engines_cal = dir.path() / "engines-cal";
  fs::path combustors = dir.path() / "combustors";
  Scratch() {
    for (const auto& d : {engines, engines_cal, combustors}) fs::create_directories(d);
    fs::create_directory_symlink(SourcePath("data/engine-maps"), dir.path() / "engine-maps");
    fs::create_directory_symlink(SourcePath("data/thermo"), dir.path() / "thermo");
    fs::copy_file(SourcePath("data/engines/allison-250-c20b.calibration.textproto"),
                  engines / "allison-250-c20b.calibration.textproto");
    fs::create_symlink(SourcePath("data/engines/allison-250-c20b.textproto"),
                       engines_cal / "allison-250-c20b.textproto");
    fs::create_symlink(SourcePath("data/combustors/allison-250-c20b.textproto"),
                       combustors / "allison-250-c20b.textproto");
  }
};

Scratch& TheScratch() {
  static Scratch scratch;
  return scratch;
}

/// The diagnostics of the last load, for HECTOR_FUZZ_VERBOSE (is a seed accepted?).
hector::config::Diagnostics g_last;

template <typename Loaded>
void Keep(const Loaded& loaded) {
  g_last = loaded.diagnostics;
}

void Run(Kind kind, const std::string& text) {
  using namespace hector;
  g_last.clear();
  switch (kind) {
    case kValidate: {
      const auto type = config::ProtoMessageLine(text);
      // Beside the test documents, whose references are relative to tests/data/docs.
      Keep(config::ParseDocument(SourcePath("tests/data/docs/fuzz.textproto"), text,
                                  type.empty() ? std::nullopt : std::optional<std::string>(type)));
      break;
    }
    case kMission:
      Keep(mission::ParseMission(SourcePath("data/missions/fuzz.textproto"), text));
      break;
    case kAircraft:
      Keep(trim::ParseAircraftModel(SourcePath("data/aircraft/fuzz.textproto"), text));
      break;
    case kEngine: {
      const auto path = TheScratch().engines / "fuzz.textproto";
      fuzz::WriteFileText(path.string(), text);
      Keep(engine::LoadEngineModel(path.string()));
      break;
    }
    case kResolvedEngine:
      Keep(engine::ParseEngineModel("fuzz-engine", text));
      break;
    case kEngineCalibration: {
      // The shipped engine names this file in calibration_file.
      auto& s = TheScratch();
      const auto cal = s.engines_cal / "allison-250-c20b.calibration.textproto";
      fuzz::WriteFileText(cal.string(), text);
      Keep(engine::LoadEngineModel((s.engines_cal / "allison-250-c20b.textproto").string()));
      break;
    }
    case kCombustor: {
      const auto path = TheScratch().combustors / "fuzz.textproto";
      fuzz::WriteFileText(path.string(), text);
      Keep(emissions::LoadCombustor(path.string()));
      break;
    }
    case kResolvedCombustor:
      Keep(emissions::ParseResolvedCombustor("fuzz-combustor", text));
      break;
    case kCombustorCalibration: {
      auto& s = TheScratch();
      const auto cal = s.combustors / "fuzz.calibration.textproto";
      fuzz::WriteFileText(cal.string(), text);
      Keep(emissions::LoadCombustor((s.combustors / "allison-250-c20b.textproto").string(),
                                    cal.string()));
      break;
    }
    case kPerformanceStudy:
      Keep(mission::ParsePerformanceStudy(SourcePath("data/studies/fuzz.textproto"), text));
      break;
    case kPayloadRangeStudy:
      Keep(mission::ParsePayloadRangeStudy(SourcePath("data/studies/fuzz.textproto"), text));
      break;
    case kSweepStudy: {
      const auto study = mission::ParseSweepStudy(SourcePath("data/studies/fuzz.textproto"), text);
      Keep(study);
      // The orchestrator asks for points by index: every index below point_count must expand.
      if (study.study && study.study->point_count > 0) {
        (void)mission::SweepPointValues(*study.study, 0);
        (void)mission::SweepPointValues(*study.study, study.study->point_count - 1);
      }
      break;
    }
    case kLaunch: {
      const std::string path = SourcePath("data/launch/fuzz.textproto");
      auto doc = config::ParseDocument(path, text, std::string("hector.doc.Launch"));
      Keep(doc);
      if (doc.ok()) {
        // As `hector launch`: a valid document always yields a plan.
        (void)config::PlanLaunch(dynamic_cast<const doc::Launch&>(*doc.message),
                                 fs::path(path).parent_path().string(), "/usr/bin");
      }
      break;
    }
    case kThermo:
      try {
        (void)emissions::ThermoDatabase::Parse(text, "fuzz-thermo.inp");
      } catch (const ConfigError& e) {
        g_last.push_back({config::Diagnostic::Severity::kError, {"fuzz-thermo.inp", 1, 1}, "thermo", e.what()});
        // documented: a malformed thermo.inp is a ConfigError with its place
      }
      break;
    case kKindCount:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto kind = static_cast<Kind>(data[0] % kKindCount);
  Run(kind, std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  static const bool verbose = std::getenv("HECTOR_FUZZ_VERBOSE") != nullptr;
  if (verbose) {
    std::fprintf(stderr, "kind %d: %zu diagnostic(s)%s%s\n", static_cast<int>(kind), g_last.size(),
                 g_last.empty() ? "" : ", first: ", g_last.empty() ? "" : g_last[0].ToString().c_str());
  }
  return 0;
}

// Seeds: every shipped document of its kind, with the kind byte in front.
extern "C" int HectorFuzzWriteSeeds(const char* dir) {
  struct Seed {
    Kind kind;
    const char* file;
  };
  const std::vector<Seed> seeds = {
      {kValidate, "tests/data/docs/good_mission.textproto"},
      {kValidate, "tests/data/docs/semantic_errors.textproto"},
      {kValidate, "tests/data/docs/syntax_error.textproto"},
      {kMission, "data/missions/patm.textproto"},
      {kMission, "data/missions/lem.textproto"},
      {kAircraft, "data/aircraft/bo105.textproto"},
      {kEngine, "data/engines/allison-250-c20b.textproto"},
      {kEngine, "data/engines/pycycle-single-spool.textproto"},
      {kEngineCalibration, "data/engines/allison-250-c20b.calibration.textproto"},
      {kCombustor, "data/combustors/allison-250-c20b.textproto"},
      {kCombustorCalibration, "data/combustors/allison-250-c20b.foca-approx.calibration.textproto"},
      {kCombustorCalibration, "data/combustors/allison-250-c20b.foca-upper.calibration.textproto"},
      {kPerformanceStudy, "data/studies/bo105-performance.textproto"},
      {kPayloadRangeStudy, "data/studies/bo105-payload-range-paper.textproto"},
      {kPayloadRangeStudy, "data/studies/bo105-payload-range-flight-manual.textproto"},
      {kSweepStudy, "data/studies/patm-sweep.textproto"},
      {kLaunch, "data/launch/local.textproto"},
      {kThermo, "data/thermo/nasa9_cea_subset.inp"},
  };
  int n = 0;
  for (const auto& s : seeds) {
    const std::string text = hector::fuzz::ReadFileText(SourcePath(s.file));
    if (text.empty()) hector::fuzz::Violated(std::string("seed missing: ") + s.file);
    const std::string name = fs::path(s.file).filename().string();
    hector::fuzz::WriteFileText(std::string(dir) + "/seed-" + std::to_string(s.kind) + "-" + name,
                                std::string(1, static_cast<char>(s.kind)) + text);
    ++n;
  }
  // No resolved engine or combustor text: with their maps and thermo data inlined they are 75 KB
  // and 30 KB, and their mutants filled the corpus; kEngine and kCombustor reach the same parsers
  // through resolve + parse, and a flipped kind byte sends any text to ParseEngineModel /
  // ParseResolvedCombustor directly.
  return n;
}
