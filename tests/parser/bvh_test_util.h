// Helpers shared by the BVH parser tests.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "importers/bvh_reader.h"

namespace mogra::parser_test {

// A small valid file in 20 lines (9 channels, 2 frames):
//    1 HIERARCHY           6 \tJOINT Chest       11 \t\t{                 16 MOTION
//    2 ROOT Hips           7 \t{                 12 \t\t\tOFFSET 0 5 0    17 Frames: 2
//    3 {                   8 \t\tOFFSET 0 10 0   13 \t\t}                 18 Frame Time: 0.04
//    4 \tOFFSET 0 0 0      9 \t\tCHANNELS 3 ZXY  14 \t}                   19 1 2 3 4 5 6 7 8 9
//    5 \tCHANNELS 6 …     10 \t\tEnd Site       15 }                     20 9 8 7 6 5 4 3 2 1
std::string SmallLines(int first,
                       int last);  // lines [first, last] of the small file, each with '\n'
std::string SmallBvh();            // all 20 lines

// Parses `text` (named after a file in a temporary directory) and expects it to fail with a
// message starting "<path>:<line>:<column>: " that contains every one of `words`. Then imports
// that file into a new library and expects the import to fail with the same message and to
// write nothing: no take rows, the catalog revision unchanged, no file at all under takes/.
// A failure names the caller's line: __builtin_FILE and __builtin_LINE, as default arguments, are
// the call site's (std::source_location would do the same, but clang 14 cannot compile
// libstdc++'s).
void ExpectRejected(std::string_view text, int line, int column,
                    std::initializer_list<std::string_view> words,
                    const char* caller_file = __builtin_FILE(), int caller_line = __builtin_LINE());

// A chain of `depth` joints J0 (ROOT) … J(depth-1), one Zrotation channel each, offsets (0,1,0),
// an End Site on the last, one frame of zeros. Joint j opens on line 2 + 4j; the End Site on
// line 2 + 4 * depth.
std::string DeepChainBvh(int depth);

// Field-by-field equality of two parsed files (values exactly).
void ExpectSameBvh(const RawBvh& a, const RawBvh& b);

// Lines of `text`, split on "\n", "\r\n" and lone "\r" as the reader counts them; each entry
// keeps its terminator. A text that ends with a terminator has an empty last line.
std::vector<std::string_view> SplitLines(std::string_view text);

}  // namespace mogra::parser_test
