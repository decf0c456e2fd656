// The nesting bound of every JSON document mogra reads (diagrams, weights, label tracks,
// state.json, index manifests, the annotator's request bodies).
//
// nlohmann-json parses and destroys deep documents without recursion, but copying, comparing and
// dump() recurse once per level: 100,000 nested brackets overflow the stack there (a SIGSEGV in
// `mogra diagram check`, whose messages dump() the value found). No mogra document needs more
// than 6 levels, so every reader calls CheckJsonNesting on the text before parsing it, and deeper
// text is refused with its position. The scan is one pass over the bytes, allocates nothing and
// skips brackets inside strings.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/result.h"

namespace mogra {

inline constexpr size_t kMaxJsonDepth = 64;  // levels of arrays and objects

// Byte offset of the first '[' or '{' (outside strings) that opens level max_depth + 1, or
// std::string_view::npos when the text nests no deeper than max_depth.
size_t FindJsonNestingBeyond(std::string_view text, size_t max_depth = kMaxJsonDepth);

// kInvalidInput "where:line:column: JSON nested deeper than 64 levels of arrays and objects
// (expected at most 64, found more)" when the text nests too deep; Ok otherwise. `where` names
// the file or the request ("request body").
Status CheckJsonNesting(std::string_view text, std::string_view where,
                        size_t max_depth = kMaxJsonDepth);

// 1-based "line:column" of byte `offset` (columns count UTF-8 characters, not bytes).
std::string TextLineColumn(std::string_view text, size_t offset);

}  // namespace mogra
