#pragma once
// GAMMA's data layout (paper 3; the official code's shapes), named once.
#include <cstdint>

namespace gm {

// Body parameters per frame: transl 3 | global orient (axis-angle) 3 | body pose 63 (21
// joints) | left hand 12 PCA | right hand 12 PCA.
inline constexpr int64_t kBodyParams = 93;
// Frames per motion primitive at 40 fps (0.25 s).
inline constexpr int64_t kPrimitiveFrames = 10;
// Frame rate of prepared datasets and of synthesis [frames/s].
inline constexpr double kDataFps = 40;

}  // namespace gm
