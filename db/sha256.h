// SHA-256 (OpenSSL) as lowercase hex: source-file identity and stored-data integrity.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace mogra {

std::string Sha256Hex(std::string_view bytes);
std::string Sha256Hex(std::span<const float> values);

}  // namespace mogra
