#pragma once
// The source tree's absolute path for tests and fuzz replays: HECTOR_SOURCE_DIR expands to this
// call (tests/CMakeLists.txt, hector_test_source_dir), not to a string literal. A compile
// definition holding a clone's absolute path made every translation unit that expands it miss the
// compiler cache in every other clone (issue 18 item 5: 33 of a clean clone's 152 compiles).
extern "C" const char* hector_test_source_dir();
