#include "synth/png.h"

// Static functions only (STB_IMAGE_WRITE_STATIC), so that nothing clashes with another copy linked
// elsewhere (tinygltf carries one). No stdio: mogra writes every file itself, atomically.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace mogra {

Result<std::string> EncodePngRgb8(int width, int height, const uint8_t* rgb) {
  if (width <= 0 || height <= 0 || rgb == nullptr) {
    return MakeError(ErrorCode::kInvalidInput, "cannot encode an empty image as PNG");
  }
  std::string out;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &out, width, height, 3, rgb, width * 3)) {
    return MakeError(ErrorCode::kInternal, "PNG encoding failed");
  }
  return out;
}

}  // namespace mogra
