#include "core/label_choice.h"

namespace mogra {

std::string UndecidedLabel(std::span<const std::string> candidates) {
  if (candidates.empty()) return {};
  if (candidates.size() == 1) return candidates.front();
  std::string label;
  for (const std::string& c : candidates) {
    if (!label.empty()) label += '/';
    label += c;
  }
  return label + '?';
}

bool IsUndecidedLabel(std::string_view symbol) {
  if (symbol.size() < 4 || symbol.back() != '?') return false;
  const std::string_view body = symbol.substr(0, symbol.size() - 1);
  size_t parts = 0, start = 0;
  while (start <= body.size()) {
    const size_t slash = body.find('/', start);
    const size_t end = slash == std::string_view::npos ? body.size() : slash;
    if (end == start) return false;  // an empty candidate: "run//dash?", "/run?"
    ++parts;
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return parts >= 2;
}

std::vector<std::string> LabelCandidates(std::string_view symbol) {
  if (!IsUndecidedLabel(symbol)) return {std::string(symbol)};
  std::vector<std::string> out;
  const std::string_view body = symbol.substr(0, symbol.size() - 1);
  size_t start = 0;
  while (true) {
    const size_t slash = body.find('/', start);
    out.emplace_back(body.substr(start, slash == std::string_view::npos ? slash : slash - start));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return out;
}

}  // namespace mogra
