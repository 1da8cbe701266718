// hector-test-stream: a test-only writer of known rate and message size (not installed). Writes
// MakeStreamSample(i, --points) for i = 0, 1, … on --topic at --rate-hz (paced on the steady
// clock), --count messages (0 = until SIGINT/SIGTERM); --wait-readers first waits (≤ 30 s) for a
// matched reader. Waits for acknowledgments before it exits. Exit 0, or 1 on a failed write.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <thread>

#include "hector/common/identity.hpp"
#include "hector/dds/common_flags.hpp"
#include "hector/dds/log_routing.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/shutdown.hpp"
#include "test_stream.hpp"
#include "trim_msgsPubSubTypes.h"

namespace hector::test {
namespace {

namespace fdds = eprosima::fastdds::dds;

int Main(int argc, char** argv) {
  dds::ShutdownSignal stop;  // first: every later thread inherits the blocked signal mask
  CLI::App app("hector-test-stream: a writer of known rate and size (tests only)");
  dds::CommonFlags flags;
  dds::AddCommonFlags(app, flags);
  std::string topic = kStreamTopic;
  std::uint64_t count = 0;
  double rate_hz = 20.0;
  std::size_t points = 4;
  bool wait_readers = false;
  app.add_option("--topic", topic, "topic name");
  app.add_option("--count", count, "messages to write (0 = until SIGINT/SIGTERM)");
  app.add_option("--rate-hz", rate_hz, "messages per second")->check(CLI::Range(0.1, 100000.0));
  app.add_option("--points", points, "points per message (sets the size)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{256}));
  app.add_flag("--wait-readers", wait_readers, "wait for a matched reader before writing");
  CLI11_PARSE(app, argc, argv);
  dds::RouteMiddlewareLog();

  dds::Participant participant(
      dds::ToParticipantOptions(flags, "test-stream", MakeInstanceId("test-stream", "")));
  auto* t = participant.GetTopic(topic, fdds::TypeSupport(new v1::TrimRequestPubSubType()));
  auto* writer = participant.publisher()->create_datawriter_with_profile(t, dds::kRpcWriterProfile);
  if (writer == nullptr) {
    std::fprintf(stderr, "hector-test-stream: cannot create the writer of %s\n", topic.c_str());
    return 1;
  }
  int rc = 0;
  if (wait_readers) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    fdds::PublicationMatchedStatus s;
    while (!stop.requested() && std::chrono::steady_clock::now() < until &&
           (writer->get_publication_matched_status(s) != ReturnCode_t::RETCODE_OK ||
            s.current_count == 0)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; !stop.requested() && (count == 0 || i < count); ++i) {
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(static_cast<double>(i) / rate_hz)));
    auto sample = MakeStreamSample(i, points);
    if (!writer->write(&sample)) {
      std::fprintf(stderr, "hector-test-stream: write %llu failed\n",
                   static_cast<unsigned long long>(i));
      rc = 1;
      break;
    }
  }
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  participant.publisher()->delete_datawriter(writer);
  return rc;
}

}  // namespace
}  // namespace hector::test

int main(int argc, char** argv) { return hector::test::Main(argc, argv); }
