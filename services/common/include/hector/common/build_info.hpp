#pragma once
#include <string_view>

namespace hector {
/// hector release version (CMake project version).
std::string_view Version();
/// SHA-256 over the IDL sources, computed at configure time (architecture §1, idl/INTERFACE_LOCK).
std::string_view InterfaceHash();
}  // namespace hector
