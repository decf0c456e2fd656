#include "grammars/mg_reader.h"

#include <cctype>

#include "core/file_io.h"
#include "grammars/mg_tokens.h"

namespace mogra {
namespace mg {
namespace {

constexpr std::string_view kDagger = "\xE2\x80\xA0";      // †
constexpr std::string_view kDDagger = "\xE2\x80\xA1";     // ‡
constexpr std::string_view kRightArrow = "\xE2\x86\x92";  // →
constexpr std::string_view kEpsilonText = "\xCE\xB5";     // ε

bool IsIdentifierStart(unsigned char c) {
  return std::isalpha(c) || c == '_' || c >= 0x80;
}
bool IsIdentifierPart(unsigned char c) {
  return std::isalnum(c) || c == '_' || c >= 0x80;
}

// A '-' inside a name ("walk-back", as the segmenter labels clips) unless it starts an arrow.
bool IsInnerHyphen(std::string_view text, size_t i) {
  return text[i] == '-' && i + 1 < text.size() && text[i + 1] != '>' &&
         IsIdentifierPart(static_cast<unsigned char>(text[i + 1]));
}

// Columns count characters (code points), as editors do. Offsets are asked for in increasing
// order along a line, so the count resumes where it stopped: a line of a million tokens costs a
// million steps, not a million scans of the line.
class ColumnCounter {
 public:
  explicit ColumnCounter(std::string_view text) : text_(text) {}
  uint32_t operator()(size_t offset) {
    if (offset < done_) done_ = 0, column_ = 1;  // not expected; stays correct
    for (; done_ < offset && done_ < text_.size(); ++done_) {
      if ((static_cast<unsigned char>(text_[done_]) & 0xC0) != 0x80) ++column_;
    }
    return column_;
  }

 private:
  std::string_view text_;
  size_t done_ = 0;
  uint32_t column_ = 1;
};

bool StartsWithAt(std::string_view text, size_t i, std::string_view what) {
  return text.substr(i, what.size()) == what;
}

}  // namespace

std::string Describe(const Token& token) {
  switch (token.kind) {
    case TokenKind::kEnd:
      return "end of line";
    case TokenKind::kIdentifier:
      return "'" + token.text + "'";
    case TokenKind::kNumber:
      return "number " + token.text;
    case TokenKind::kMark:
      return "mark '" + token.text + "'";
    default:
      return "'" + token.text + "'";
  }
}

Error Expected(const std::string& file, const Token& token, std::string_view what) {
  return MakeError(ErrorCode::kInvalidInput, FormatLocation(file, token.location) + ": expected " +
                                                 std::string(what) + ", found " + Describe(token));
}

Result<std::vector<Token>> TokenizeLine(std::string_view text, uint32_t line,
                                        const std::string& file) {
  std::vector<Token> tokens;
  size_t i = 0;
  ColumnCounter column_of(text);
  auto push = [&](TokenKind kind, size_t begin, size_t end) {
    tokens.push_back(Token{kind, std::string(text.substr(begin, end - begin)),
                           SourceLocation{line, column_of(begin)}});
  };
  while (i < text.size()) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '#') break;
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    size_t begin = i;
    if (StartsWithAt(text, i, kDagger) || StartsWithAt(text, i, kDDagger)) {
      i += 3;
      push(TokenKind::kMark, begin, i);
      tokens.back().text = text[begin + 2] == '\xA0' ? "dagger" : "ddagger";
    } else if (StartsWithAt(text, i, kRightArrow) || StartsWithAt(text, i, "->")) {
      i += text[i] == '-' ? 2 : 3;
      push(TokenKind::kArrow, begin, i);
    } else if (std::isdigit(c) || (c == '.' && i + 1 < text.size() && std::isdigit(text[i + 1]))) {
      while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) ||
                                 (text[i] == '.' && !StartsWithAt(text, i, "..")))) {
        ++i;
      }
      push(TokenKind::kNumber, begin, i);
    } else if (IsIdentifierStart(c)) {
      while (i < text.size() &&
             (IsIdentifierPart(static_cast<unsigned char>(text[i])) || IsInnerHyphen(text, i)) &&
             !StartsWithAt(text, i, kDagger) && !StartsWithAt(text, i, kDDagger) &&
             !StartsWithAt(text, i, kRightArrow)) {
        ++i;
      }
      push(TokenKind::kIdentifier, begin, i);
      if (tokens.back().text == kEpsilonText || tokens.back().text == "eps") {
        tokens.back().kind = TokenKind::kEpsilon;
      }
    } else if (c == '@') {
      ++i;
      size_t name_begin = i;
      while (i < text.size() && IsIdentifierPart(static_cast<unsigned char>(text[i]))) ++i;
      if (i == name_begin) {
        return MakeError(
            ErrorCode::kInvalidInput,
            FormatLocation(file, {line, column_of(begin)}) +
                ": expected a mark name after '@', found " +
                (i < text.size() ? "'" + std::string(1, text[i]) + "'" : "end of line"));
      }
      push(TokenKind::kMark, begin, i);
      tokens.back().text = std::string(text.substr(name_begin, i - name_begin));
    } else if (StartsWithAt(text, i, "..")) {
      i += 2;
      push(TokenKind::kRange, begin, i);
    } else if (c == '<' || c == '>') {
      i += (i + 1 < text.size() && text[i + 1] == '=') ? 2 : 1;
      push(c == '<' ? TokenKind::kLess : TokenKind::kGreater, begin, i);
    } else {
      TokenKind kind;
      switch (c) {
        case '|':
          kind = TokenKind::kBar;
          break;
        case ':':
          kind = TokenKind::kColon;
          break;
        case ',':
          kind = TokenKind::kComma;
          break;
        case '(':
          kind = TokenKind::kLParen;
          break;
        case ')':
          kind = TokenKind::kRParen;
          break;
        case '{':
          kind = TokenKind::kLBrace;
          break;
        case '}':
          kind = TokenKind::kRBrace;
          break;
        default:
          return MakeError(ErrorCode::kInvalidInput,
                           FormatLocation(file, {line, column_of(begin)}) +
                               ": unexpected character '" + std::string(1, static_cast<char>(c)) +
                               "'");
      }
      ++i;
      push(kind, begin, i);
    }
  }
  tokens.push_back(Token{TokenKind::kEnd, "", SourceLocation{line, column_of(text.size())}});
  return tokens;
}

namespace {

// Statement readers. Each consumes one statement's tokens, ending at kEnd.

Result<RawSymbolRef> ParseSymbolRef(TokenCursor& cursor, std::string_view what) {
  const Token& token = cursor.peek();
  if (token.kind != TokenKind::kIdentifier) return Expected(cursor.file(), token, what);
  RawSymbolRef ref{token.text, "", token.location};
  cursor.next();
  if (cursor.peek().kind == TokenKind::kMark) ref.mark = cursor.next().text;
  return ref;
}

Status ParseProduction(TokenCursor& cursor, RawGrammar& grammar) {
  const Token& lhs = cursor.next();
  cursor.next();  // the arrow, checked by the caller
  RawProduction production{lhs.text, {}, lhs.location};
  bool epsilon = false;
  for (;;) {
    const Token& token = cursor.peek();
    if (token.kind == TokenKind::kEnd || token.kind == TokenKind::kBar) {
      if (production.rhs.empty() && !epsilon) {
        return Expected(cursor.file(), token, "a symbol or ε (an empty alternative is written ε)");
      }
      grammar.productions.push_back(production);
      if (cursor.accept(TokenKind::kBar)) {
        production.rhs.clear();
        production.location = cursor.peek().location;
        epsilon = false;
        continue;
      }
      return Status::Ok();
    }
    if (token.kind == TokenKind::kEpsilon) {
      if (!production.rhs.empty() || epsilon) {
        return Expected(cursor.file(), token, "'|' before ε (ε stands alone in an alternative)");
      }
      epsilon = true;
      cursor.next();
      continue;
    }
    if (epsilon) return Expected(cursor.file(), token, "'|' or end of line after ε");
    auto ref = ParseSymbolRef(cursor, "a symbol, ε, '|' or end of line");
    if (!ref.ok()) return ref.error();
    production.rhs.push_back(std::move(ref.value()));
  }
}

Status ParseNameList(TokenCursor& cursor, std::vector<std::string>& names,
                     std::vector<SourceLocation>& locations, std::string_view keyword) {
  cursor.next();
  if (cursor.at_end()) {
    return Expected(cursor.file(), cursor.peek(),
                    "a symbol name after '" + std::string(keyword) + "'");
  }
  while (!cursor.at_end()) {
    const Token& token = cursor.next();
    if (token.kind != TokenKind::kIdentifier)
      return Expected(cursor.file(), token, "a symbol name");
    names.push_back(token.text);
    locations.push_back(token.location);
    cursor.accept(TokenKind::kComma);
  }
  return Status::Ok();
}

// rule|events|relations TARGET[, TARGET…] : body
Status ParseAnnotation(TokenCursor& cursor, RawGrammar& grammar, std::string_view keyword) {
  cursor.next();
  std::vector<RawSymbolRef> targets;
  do {
    auto ref = ParseSymbolRef(cursor, "a terminal (optionally marked: run†, run@tag)");
    if (!ref.ok()) return ref.error();
    targets.push_back(std::move(ref.value()));
  } while (cursor.accept(TokenKind::kComma));
  if (!cursor.accept(TokenKind::kColon))
    return Expected(cursor.file(), cursor.peek(), "':' or ','");
  RawAnnotation annotation;
  if (keyword == "rule") {
    auto rules = ParseRuleList(cursor);
    if (!rules.ok()) return rules.error();
    annotation.rules = std::move(rules.value());
  } else {
    std::vector<std::string>& names =
        keyword == "events" ? annotation.required_events : annotation.required_relations;
    if (cursor.at_end()) return Expected(cursor.file(), cursor.peek(), "a name");
    while (!cursor.at_end()) {
      const Token& token = cursor.next();
      if (token.kind != TokenKind::kIdentifier) {
        return Expected(cursor.file(), token,
                        keyword == "events" ? "an event kind" : "a relation kind");
      }
      std::string name = token.text;
      // Relation kinds are written "pass->catch": identifier, arrow, identifier.
      if (keyword == "relations" && cursor.peek().kind == TokenKind::kArrow) {
        cursor.next();
        const Token& right = cursor.next();
        if (right.kind != TokenKind::kIdentifier) {
          return Expected(cursor.file(), right, "a symbol after '->' in a relation kind");
        }
        name += "->" + right.text;
      }
      names.push_back(std::move(name));
      cursor.accept(TokenKind::kComma);
    }
  }
  for (RawSymbolRef& target : targets) {
    annotation.target = std::move(target);
    grammar.annotations.push_back(annotation);
  }
  return Status::Ok();
}

Status ParseStatement(TokenCursor& cursor, RawGrammar& grammar) {
  const Token& first = cursor.peek();
  if (first.kind == TokenKind::kIdentifier && cursor.peek(1).kind == TokenKind::kArrow) {
    return ParseProduction(cursor, grammar);
  }
  if (first.kind == TokenKind::kIdentifier) {
    if (first.text == "grammar") {
      cursor.next();
      const Token& name = cursor.next();
      if (name.kind != TokenKind::kIdentifier)
        return Expected(cursor.file(), name, "a grammar name");
      grammar.name = name.text;
    } else if (first.text == "start") {
      return ParseNameList(cursor, grammar.starts, grammar.start_locations, "start");
    } else if (first.text == "terminals") {
      return ParseNameList(cursor, grammar.declared_terminals, grammar.declared_locations,
                           "terminals");
    } else if (first.text == "rule" || first.text == "events" || first.text == "relations") {
      return ParseAnnotation(cursor, grammar, first.text);
    } else {
      return Expected(
          cursor.file(), cursor.peek(1),
          "'->' after '" + first.text +
              "' (a statement is a production or starts with grammar, start, terminals, "
              "rule, events or relations)");
    }
    if (!cursor.at_end()) return Expected(cursor.file(), cursor.peek(), "end of line");
    return Status::Ok();
  }
  return Expected(cursor.file(), first, "a production (Name -> …) or a keyword");
}

}  // namespace
}  // namespace mg

Result<RawGrammar> ParseGrammar(std::string_view text, const std::string& file) {
  RawGrammar grammar;
  grammar.file = file;
  std::vector<mg::Token> statement;
  auto flush = [&]() -> Status {
    if (statement.empty()) return Status::Ok();
    mg::TokenCursor cursor(statement, file);
    Status status = mg::ParseStatement(cursor, grammar);
    statement.clear();
    return status;
  };
  uint32_t line = 0;
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line;
    auto tokens = mg::TokenizeLine(text.substr(begin, end - begin), line, file);
    if (!tokens.ok()) return tokens.error();
    std::vector<mg::Token>& line_tokens = tokens.value();
    if (line_tokens.size() > 1) {
      // A line starting with '|' continues the previous production.
      bool continues = line_tokens.front().kind == mg::TokenKind::kBar && !statement.empty();
      if (continues) {
        statement.pop_back();  // the previous line's kEnd
      } else if (Status status = flush(); !status.ok()) {
        return status.error();
      }
      statement.insert(statement.end(), line_tokens.begin(), line_tokens.end());
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  if (Status status = flush(); !status.ok()) return status.error();
  return grammar;
}

Result<RawGrammar> ReadGrammarFile(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text.ok()) return text.error();
  return ParseGrammar(text.value(), path);
}

Result<Grammar> LoadGrammar(const std::string& path) {
  auto raw = ReadGrammarFile(path);
  if (!raw.ok()) return raw.error();
  return Grammar::Build(raw.value());
}

}  // namespace mogra
