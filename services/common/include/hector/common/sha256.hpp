#pragma once
#include <string>
#include <string_view>

namespace hector {

/// SHA-256 of `data` as 64 lowercase hex digits (OpenSSL EVP).
std::string Sha256Hex(std::string_view data);

}  // namespace hector
