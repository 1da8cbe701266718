// The one translation unit that holds the source tree's path (tests/support/test_paths.hpp).
#include "test_paths.hpp"

extern "C" const char* hector_test_source_dir() { return HECTOR_TEST_SOURCE_DIR_PATH; }
