// Internal to grammars/: the `.mg` tokenizer, shared by the statement reader (mg_reader.cpp)
// and the semantic-rule reader (semantic_rules.cpp). One line at a time: statements never span
// lines except productions continued by a line starting with '|', which the reader joins.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "grammars/grammar.h"

namespace mogra::mg {

enum class TokenKind {
  kIdentifier,  // letters, digits, '_', non-ASCII letters (Δt); never starts with a digit
  kNumber,      // 12, 2.5, .5
  kEpsilon,     // ε or eps
  kArrow,       // -> or →
  kBar,         // |
  kColon,
  kComma,
  kLParen,
  kRParen,
  kLBrace,
  kRBrace,
  kLess,     // < or <=
  kGreater,  // > or >=
  kRange,    // ..
  kMark,     // † ‡ or @name (text holds the mark's name)
  kEnd,      // end of the line
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;  // as written (mark: the mark's name)
  SourceLocation location;
};

// Tokenizes one line (without its newline); `line` is its 1-based number. Comments (# …) are
// dropped. Fails on a character no token starts with.
Result<std::vector<Token>> TokenizeLine(std::string_view text, uint32_t line,
                                        const std::string& file);

// "identifier 'Moves'", "'->'", "end of line": how a token is named in "found …" messages.
std::string Describe(const Token& token);

// "file:line:col: expected <what>, found <token>".
Error Expected(const std::string& file, const Token& token, std::string_view what);

// A cursor over one statement's tokens (always ends with kEnd).
class TokenCursor {
 public:
  TokenCursor(const std::vector<Token>& tokens, const std::string& file)
      : tokens_(tokens), file_(file) {}
  const Token& peek(size_t ahead = 0) const {
    size_t i = position_ + ahead;
    return tokens_[i < tokens_.size() ? i : tokens_.size() - 1];
  }
  const Token& next() {
    const Token& token = peek();
    if (position_ + 1 < tokens_.size()) ++position_;
    return token;
  }
  bool accept(TokenKind kind) {
    if (peek().kind != kind) return false;
    next();
    return true;
  }
  bool at_end() const { return peek().kind == TokenKind::kEnd; }
  const std::string& file() const { return file_; }

 private:
  const std::vector<Token>& tokens_;
  const std::string& file_;
  size_t position_ = 0;
};

// Parses "f(args) [, | and] g(args) …" up to the end of the statement.
Result<std::vector<SemanticRule>> ParseRuleList(TokenCursor& cursor);

}  // namespace mogra::mg
