// Replay driver of the fuzz targets in the ordinary build (make test, unit.FuzzReplay.<target>):
// runs every file of the directories given (tests/fuzz/corpus/<target>, tests/fuzz/crashes/<target>)
// through the target's LLVMFuzzerTestOneInput, so the saved corpus and every crash reproducer are
// regression tests without clang. A property violation aborts (the test fails); a sanitizer build
// (asan preset) catches memory errors as libFuzzer would.
//
//   fuzz_<target> DIR...                 replay (a missing DIR counts as empty)
//   fuzz_<target> --write-seeds DIR      write the target's generated seed inputs into DIR
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
// Defined by the targets that generate seeds; weak, so a target without it still links.
extern "C" int HectorFuzzWriteSeeds(const char* dir) __attribute__((weak));
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc == 3 && std::string(argv[1]) == "--write-seeds") {
    if (HectorFuzzWriteSeeds == nullptr) {
      std::fprintf(stderr, "this target generates no seeds\n");
      return 2;
    }
    fs::create_directories(argv[2]);
    const int n = HectorFuzzWriteSeeds(argv[2]);
    std::printf("%d seed(s) written to %s\n", n, argv[2]);
    return 0;
  }
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    if (!fs::is_directory(argv[i], ec)) continue;
    for (const auto& e : fs::directory_iterator(argv[i])) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());  // a stable order, so a failure names the same file
  const auto start = std::chrono::steady_clock::now();
  for (const auto& f : files) {
    std::fprintf(stderr, "replay %s\n", f.string().c_str());  // before: a crash names its input
    const std::string bytes = hector::fuzz::ReadFileText(f.string());
    const auto t0 = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (ms > 100.0) std::fprintf(stderr, "  slow: %.0f ms\n", ms);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("replayed %zu input(s) in %.2f s\n", files.size(), s);
  // An empty corpus would make the test pass while checking nothing.
  return files.empty() ? 1 : 0;
}
