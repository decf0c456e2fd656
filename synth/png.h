// PNG encoding of an 8-bit RGB image in memory, for the previews, contact sheets and cost-matrix
// pictures. The one place that compiles Debian's stb_image_write (libstb-dev).
#pragma once

#include <cstdint>
#include <string>

#include "core/result.h"

namespace mogra {

// `rgb` holds width × height × 3 bytes, row-major, top row first; the caller keeps ownership.
// An empty image (width or height ≤ 0) is refused: stb would allocate zero bytes for its rows and
// write no valid PNG.
Result<std::string> EncodePngRgb8(int width, int height, const uint8_t* rgb);

}  // namespace mogra
