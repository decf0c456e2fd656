#include "db/sha256.h"

#include <openssl/evp.h>

namespace mogra {
namespace {

std::string Hex(const unsigned char* digest, unsigned length) {
  static const char kHex[] = "0123456789abcdef";
  std::string out(size_t{length} * 2, '0');
  for (size_t i = 0; i < length; ++i) {
    out[2 * i] = kHex[digest[i] >> 4];
    out[2 * i + 1] = kHex[digest[i] & 15];
  }
  return out;
}

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  return Hex(digest, length);
}

// The bytes as stored in memory; x86-64 and AArch64 are both little-endian, as EXR is.
std::string Sha256Hex(std::span<const float> values) {
  return Sha256Hex(
      std::string_view(reinterpret_cast<const char*>(values.data()), values.size_bytes()));
}

}  // namespace mogra
