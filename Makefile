# Thin wrapper: the build lives in CMake (CMakePresets.json). Every target installs missing
# Debian packages first, so `make test` and `make demo` work as the only command on a fresh machine.
PRESET ?= dev
BUILD_DIR := build
CTEST_ARGS ?=

.PHONY: deps build test demo lint clean package

deps:
	./deploy/install-deps.sh

build: deps
	cmake --preset $(PRESET)
	cmake --build --preset $(PRESET)

test: build
	./tests/support/clean_shm.sh
	cd $(BUILD_DIR) && ctest --no-tests=error --output-on-failure -j2 -L 'unit|integration|validation' $(CTEST_ARGS)

# The .deb is built from the release preset: no tests, no fault-injection flags (HECTOR_TEST_HOOKS).
package: deps
	cmake --preset release
	cmake --build --preset release --target package

demo: build
	./deploy/demo.sh $(BUILD_DIR)

lint:
	./deploy/lint.sh

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-release
