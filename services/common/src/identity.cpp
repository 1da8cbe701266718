#include "hector/common/identity.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <random>

namespace hector {

std::string HostName() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown-host";
  return std::string(buf.data());
}

long long ProcessStartUnixMs() {
  static const long long start = std::chrono::duration_cast<std::chrono::milliseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
  return start;
}

std::string MakeInstanceId(const std::string& role, const std::string& instance_name) {
  if (!instance_name.empty()) return instance_name;
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                std::chrono::system_clock::now().time_since_epoch())
                .count();
  std::string b36;
  constexpr const char* kDigits = "0123456789abcdefghijklmnopqrstuvwxyz";
  for (auto v = static_cast<unsigned long long>(ms); v > 0; v /= 36) b36.insert(b36.begin(), kDigits[v % 36]);
  return role + "-" + HostName() + "-" + std::to_string(getpid()) + "-" + b36;
}

std::string RandomUuid() {
  std::random_device rd;
  std::mt19937_64 gen((static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                      static_cast<std::uint64_t>(
                          std::chrono::steady_clock::now().time_since_epoch().count()));
  std::uniform_int_distribution<std::uint64_t> dist;
  std::uint64_t hi = dist(gen), lo = dist(gen);
  hi = (hi & 0xffffffffffff0fffULL) | 0x0000000000004000ULL;
  lo = (lo & 0x3fffffffffffffffULL) | 0x8000000000000000ULL;
  std::array<char, 37> out{};
  std::snprintf(out.data(), out.size(), "%08llx-%04llx-%04llx-%04llx-%012llx",
                static_cast<unsigned long long>(hi >> 32),
                static_cast<unsigned long long>((hi >> 16) & 0xffff),
                static_cast<unsigned long long>(hi & 0xffff),
                static_cast<unsigned long long>(lo >> 48),
                static_cast<unsigned long long>(lo & 0xffffffffffffULL));
  return std::string(out.data());
}

}  // namespace hector
