#!/usr/bin/env bash
# Installs every Debian 12 package that hector's build, tests and demo use.
# Idempotent and non-interactive: when dpkg-query finds every package installed it does nothing
# (no apt-get update, no network). Run as root or with sudo available.
#
# Optional groups, installed only when asked for (never by `make test` or `make demo`):
#   --fuzz   the libFuzzer toolchain of `make fuzz` (issue 17 item 4)
#   --bench  valgrind, for the instruction counts of `make bench` (issue 18 item 6)
set -euo pipefail

want_fuzz=0
want_bench=0
for arg in "$@"; do
  case "$arg" in
    --fuzz) want_fuzz=1 ;;
    --bench) want_bench=1 ;;
    *) echo "install-deps: unknown option '$arg' (known: --fuzz, --bench)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  build-essential cmake ninja-build git pkg-config
  # compiler cache: rebuilds of unchanged sources (clones, worktrees) are cache hits
  ccache
  # middleware: Fast DDS 2.9, Fast CDR, the IDL generator and its Java runtime, the fastdds tool
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  # numerics and models
  libeigen3-dev libsundials-dev libgeographiclib-dev
  # documents, logging, command line, JSON output
  libprotobuf-dev protobuf-compiler libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  # SHA-256 of model documents (models travel by hash); hector security init (OpenSSL 3 C API) and
  # its tests (the openssl CLI verifies the S/MIME documents)
  libssl-dev openssl
  # the orchestrator's durable job store (issue 15)
  libsqlite3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # test support: procps (pgrep/ps in tests), python3 for the JSON checks in shell tests
  procps python3
  # the Python module `hector` (issue 15 item 5): pybind11 headers and the Python 3 headers
  pybind11-dev python3-dev
  # mission time-history plots (hector run --plots): SVG/PNG through gnuplot
  gnuplot-nox
  # multi-host tests (issue 16): iproute2 network namespaces on a bridge, nftables to block
  # multicast inside them, tcpdump to capture the bridge (the encryption check), util-linux nsenter
  iproute2 nftables tcpdump util-linux
)

if [[ $want_fuzz -eq 1 ]]; then
  packages+=(
    # libFuzzer ships in clang's runtime (libclang-rt-16-dev: -fsanitize=fuzzer, ASan, UBSan);
    # llvm-16 provides llvm-symbolizer, without which sanitizer reports carry bare addresses;
    # libomp-16-dev because Debian's SUNDIALS CMake package asks for OpenMP, which clang finds
    # only with LLVM's runtime
    clang-16 libclang-rt-16-dev llvm-16 libomp-16-dev
  )
fi

if [[ $want_bench -eq 1 ]]; then
  packages+=(
    # callgrind: instruction counts per model evaluation (valgrind/callgrind.h client requests)
    valgrind
  )
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
apt_opts=(-y -q --no-install-recommends -o DPkg::Lock::Timeout=120
  -o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold)
$SUDO apt-get -o DPkg::Lock::Timeout=120 -q update
$SUDO apt-get install "${apt_opts[@]}" "${missing[@]}"
echo "install-deps: done"
