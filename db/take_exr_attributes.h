// Names of mogra's attributes in a take's EXR header (see db/take_store.h for their meaning).
// Shared by the encoder (OpenEXR Core API) and the reader (Imf).
#pragma once

namespace mogra {

inline constexpr const char* kTakeFrameTimeAttribute = "mogra.frameTime";
inline constexpr const char* kTakeUnitScaleAttribute = "mogra.unitScale";
inline constexpr const char* kTakeSourceShaAttribute = "mogra.sourceSha256";
inline constexpr const char* kTakeSkeletonAttribute = "mogra.skeleton";

}  // namespace mogra
