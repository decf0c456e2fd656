// The shipped diagrams (examples/diagrams/*.json, the paper's Figure 4), embedded at build time
// with annotate/server/embed_web.cmake, for the board's menu. Paths are "/pass_and_shoot.json", …
#pragma once

#include <span>

#include "annotate/server/web_assets.h"

namespace mogra {

std::span<const WebAsset> BoardExampleFiles();

}  // namespace mogra
