// Fuzz target `result_codec`: the job result codec (orchestrator/job: result_codec.cpp,
// study_codec.cpp) decoding arbitrary bytes, as `hector results`, `hector run` and the Python
// module do with what an orchestrator served. The first byte picks mission (ParseResult) or study
// (ParseStudyResult). Bytes that are not a result must be refused with the documented
// std::runtime_error; a result that decodes must be printable by the writers the CLI uses (JSON,
// CSV, summary) and must re-encode to a fixed point: encode(decode(encode(r))) == encode(r).
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "hector/mission/report.hpp"
#include "mission_job.hpp"
#include "study_job.hpp"

namespace {

using hector::fuzz::Violated;

void Mission(const std::string& bytes) {
  hector::mission::MissionResult r;
  try {
    r = hector::job::ParseResult(bytes);
  } catch (const std::runtime_error&) {
    return;  // documented: not a MissionResultMsg
  }
  const std::string once = hector::job::SerializeResult(r);
  const std::string twice = hector::job::SerializeResult(hector::job::ParseResult(once));
  if (twice != once) {
    if (const char* dump = std::getenv("HECTOR_FUZZ_DUMP")) {
      hector::fuzz::WriteFileText(std::string(dump) + ".once", once);
      hector::fuzz::WriteFileText(std::string(dump) + ".twice", twice);
    }
    Violated("a mission result does not re-encode to the same bytes (" + std::to_string(once.size()) +
             " then " + std::to_string(twice.size()) + " bytes)");
  }
  (void)hector::mission::WriteJson(r);
  (void)hector::mission::WriteCsv(r);
  (void)hector::mission::FormatSummary(r);
}

void Study(const std::string& bytes) {
  hector::job::StudyResult r;
  try {
    r = hector::job::ParseStudyResult(bytes);
  } catch (const std::runtime_error&) {
    return;  // documented: not a StudyResultMsg, or one without a study
  }
  const std::string once = hector::job::SerializeStudyResult(r);
  if (hector::job::SerializeStudyResult(hector::job::ParseStudyResult(once)) != once) {
    Violated("a study result does not re-encode to the same bytes");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 0) {
    Mission(bytes);
  } else {
    Study(bytes);
  }
  return 0;
}

// Seeds: a small mission result and one study result of each kind, encoded by the codec.
extern "C" int HectorFuzzWriteSeeds(const char* dir) {
  using namespace hector;
  auto write = [&](char kind, const std::string& name, const std::string& bytes) {
    fuzz::WriteFileText(std::string(dir) + "/seed-" + name, std::string(1, kind) + bytes);
  };
  mission::MissionResult m;
  m.mission = "fuzz-seed";
  m.status = mission::MissionStatus::kConverged;
  m.converged = true;
  m.iterations = 2;
  m.history = {{1, 100.0, 90.0, 0.0, 0.1, 3, 3}, {2, 90.0, 89.5, 0.0, 0.005, 3, 3}};
  m.time_s = 600.0;
  m.fuel_burn_kg = 89.5;
  m.nox_kg = {{"foca-approx", 0.2}};
  m.ei_nox_mean_g_per_kg = {{"foca-approx", 6.5}, {"foca", 7.0}};
  m.engine_count = 2;
  for (int i = 0; i < 2; ++i) {
    mission::SegmentRecord s;
    s.task_label = "cruise";
    s.kind = "cruise";
    s.t_start_s = 300.0 * i;
    s.t_end_s = 300.0 * (i + 1);
    s.total_power_W = 500e3;
    s.trim_converged = s.engine_converged = true;
    s.ei_nox_g_per_kg = {{"foca-approx", 6.5}};
    m.segments.push_back(s);
  }
  m.provenance.models = {{"aircraft", "bo105 sha256:00"}};
  m.provenance.services = {{"trim", "in-process", 3, 6}};
  write(0, "mission", job::SerializeResult(m));
  m.status = mission::MissionStatus::kInfeasible;
  m.converged = false;
  m.infeasible = mission::Infeasibility{1, 1, "cruise", "power", "above take-off power", -10.0, "kW"};
  write(0, "mission-infeasible", job::SerializeResult(m));

  job::StudyResult perf;
  perf.kind = "performance-study";
  perf.name = "fuzz-seed";
  perf.performance.emplace();
  perf.performance->curves.emplace_back();
  perf.performance->curves[0].points.emplace_back();
  perf.performance->ceilings.emplace_back();
  write(1, "performance", job::SerializeStudyResult(perf));

  job::StudyResult pr;
  pr.kind = "payload-range-study";
  pr.name = "fuzz-seed";
  pr.payload_range.emplace();
  pr.payload_range->mass_model = "paper";
  pr.payload_range->points.emplace_back();
  pr.mission_documents = {"# proto-message: hector.doc.Mission\n"};
  write(1, "payload-range", job::SerializeStudyResult(pr));

  job::StudyResult sweep;
  sweep.kind = "sweep-study";
  sweep.name = "fuzz-seed";
  sweep.sweep.emplace();
  sweep.sweep->mission = "patm";
  sweep.sweep->axes = {"payload_kg"};
  job::SweepPointResult p;
  p.values = {300.0};
  p.status = "converged";
  sweep.sweep->points = {p, p};
  sweep.sweep->points[1].index = 1;
  write(1, "sweep", job::SerializeStudyResult(sweep));
  return 5;
}
