// The annotator's web app, embedded at build time from annotate/web (embed_web.cmake).
#pragma once

#include <cstddef>
#include <span>

namespace mogra {

struct WebAsset {
  const char* path;  // "/index.html", "/vendor/three.module.min.js", …
  const char* mime;
  const char* data;
  size_t size;
};

std::span<const WebAsset> WebAssets();

}  // namespace mogra
