// Names of mogra's attributes in a take's EXR header (see db/take_store.h for their meaning).
// Shared by the encoder (OpenEXR Core API) and the reader (Imf).
#pragma once

namespace mogra {

inline constexpr const char* kTakeFrameTimeAttribute = "mogra.frameTime";
inline constexpr const char* kTakeUnitScaleAttribute = "mogra.unitScale";
inline constexpr const char* kTakeSourceShaAttribute = "mogra.sourceSha256";
inline constexpr const char* kTakeSkeletonAttribute = "mogra.skeleton";
// Layout 2 (absent in layout 1 files).
inline constexpr const char* kTakeLayoutAttribute = "mogra.layout";
inline constexpr const char* kTakeFramesAttribute = "mogra.frames";
inline constexpr const char* kTakeChunkFramesAttribute = "mogra.chunkFrames";
inline constexpr const char* kTakeChannelCountAttribute = "mogra.channelCount";
inline constexpr const char* kTakeChannelsHashAttribute = "mogra.channelsHash";
inline constexpr const char* kTakePrecisionAttribute = "mogra.precision";
// The deep image's one channel.
inline constexpr const char* kTakeChunkChannel = "mogra.chunk";

}  // namespace mogra
