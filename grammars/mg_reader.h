// Reader for `.mg` grammar files (format: docs/grammar-format.md).
//
// Syntax errors come back as kInvalidInput with "file:line:column: expected X, found Y"; the
// semantic checks (undefined, unreachable, unproductive symbols) happen in Grammar::Build, which
// reports the same way. LoadGrammar does both.
#pragma once

#include <string>
#include <string_view>

#include "core/result.h"
#include "grammars/grammar.h"

namespace mogra {

// Parses `.mg` text. `file` is used in messages only.
Result<RawGrammar> ParseGrammar(std::string_view text, const std::string& file = "<input>");

// Reads and parses a `.mg` file (kNotFound / kIo when it cannot be read).
Result<RawGrammar> ReadGrammarFile(const std::string& path);

// ReadGrammarFile, then Grammar::Build.
Result<Grammar> LoadGrammar(const std::string& path);

}  // namespace mogra
