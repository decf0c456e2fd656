// Reading semantic rules: "dir(receiver), synch(receiver, catch, Δt)". Arguments are parsed
// generically first (name, {set}, quantity, band), then checked against the function's
// signature, so that an arity or unit mistake is reported at the argument that causes it.
#include "grammars/semantic_rules.h"

#include <charconv>
#include <cstdio>

#include "grammars/mg_tokens.h"

namespace mogra {

const char* RuleFunctionName(RuleFunction function) {
  switch (function) {
    case RuleFunction::kPos:
      return "pos";
    case RuleFunction::kDir:
      return "dir";
    case RuleFunction::kSynch:
      return "synch";
    case RuleFunction::kDist:
      return "dist";
    case RuleFunction::kLine:
      return "line";
  }
  return "?";
}

namespace {

std::string FormatMetres(double metres) {
  char buffer[32];
  if (metres < 1.0) {
    std::snprintf(buffer, sizeof buffer, "%g cm", metres * 100.0);
  } else {
    std::snprintf(buffer, sizeof buffer, "%g m", metres);
  }
  return buffer;
}

std::string FormatOffset(const TimeOffset& offset) {
  if (offset.kind == TimeOffset::Kind::kNamed) return offset.name;
  char buffer[32];
  if (offset.kind == TimeOffset::Kind::kFrames) {
    std::snprintf(buffer, sizeof buffer, "%g frames", offset.value);
  } else if (offset.value == 0.0) {
    return "0";
  } else {
    std::snprintf(buffer, sizeof buffer, "%g s", offset.value);
  }
  return buffer;
}

}  // namespace

std::string FormatRule(const SemanticRule& rule) {
  std::string text = std::string(RuleFunctionName(rule.function)) + "(";
  switch (rule.function) {
    case RuleFunction::kPos:
      text += (rule.at_start ? "start, " : "end, ") + rule.target;
      break;
    case RuleFunction::kDir:
      text += rule.target;
      break;
    case RuleFunction::kLine:
      text += rule.target + ", " + rule.second_target;
      break;
    case RuleFunction::kDist:
      text += rule.target + ", ";
      if (rule.band.near_m && rule.band.far_m) {
        text += "> " + FormatMetres(*rule.band.near_m) + " and < " + FormatMetres(*rule.band.far_m);
      } else if (rule.band.near_m) {
        text += "> " + FormatMetres(*rule.band.near_m);
      } else if (rule.band.far_m) {
        text += "< " + FormatMetres(*rule.band.far_m);
      }
      break;
    case RuleFunction::kSynch: {
      text += rule.target + ", ";
      if (rule.events.size() == 1) {
        text += rule.events.front();
      } else {
        text += "{";
        for (size_t i = 0; i < rule.events.size(); ++i) text += (i ? ", " : "") + rule.events[i];
        text += "}";
      }
      text += ", " + FormatOffset(rule.offset);
      break;
    }
  }
  return text + ")";
}

namespace mg {
namespace {

enum class Dimension { kNone, kLength, kTime, kFrames };

struct Quantity {
  double value = 0.0;  // metres, seconds or frames
  Dimension dimension = Dimension::kNone;
  std::string text;
  SourceLocation location;
};

struct Argument {
  enum class Kind { kName, kSet, kQuantity, kBand } kind = Kind::kName;
  std::vector<std::string> names;                      // kName: one, kSet: many
  Quantity quantity;                                   // kQuantity
  std::vector<std::pair<TokenKind, Quantity>> bounds;  // kBand: (< or >, quantity)
  SourceLocation location;
  std::string text;
};

Error ErrorAt(const std::string& file, SourceLocation location, const std::string& message) {
  return MakeError(ErrorCode::kInvalidInput, FormatLocation(file, location) + ": " + message);
}

Result<Quantity> ParseQuantity(TokenCursor& cursor) {
  const Token& number = cursor.next();
  if (number.kind != TokenKind::kNumber) return Expected(cursor.file(), number, "a number");
  Quantity quantity{0.0, Dimension::kNone, number.text, number.location};
  auto [ptr, ec] =
      std::from_chars(number.text.data(), number.text.data() + number.text.size(), quantity.value);
  if (ec != std::errc() || ptr != number.text.data() + number.text.size()) {
    return Expected(cursor.file(), number, "a number");
  }
  if (cursor.peek().kind != TokenKind::kIdentifier) return quantity;
  const std::string& unit = cursor.peek().text;
  struct UnitInfo {
    const char* name;
    double scale;
    Dimension dimension;
  };
  static constexpr UnitInfo kUnits[] = {
      {"m", 1.0, Dimension::kLength},     {"cm", 0.01, Dimension::kLength},
      {"mm", 0.001, Dimension::kLength},  {"s", 1.0, Dimension::kTime},
      {"ms", 0.001, Dimension::kTime},    {"frames", 1.0, Dimension::kFrames},
      {"frame", 1.0, Dimension::kFrames},
  };
  for (const UnitInfo& info : kUnits) {
    if (unit == info.name) {
      quantity.value *= info.scale;
      quantity.dimension = info.dimension;
      quantity.text += " " + unit;
      cursor.next();
      return quantity;
    }
  }
  if (unit == "and") return quantity;  // "> 50 and …": the missing unit is reported by the caller
  return ErrorAt(
      cursor.file(), cursor.peek().location,
      "unknown unit '" + unit + "' (use m, cm, mm for distances; s, ms, frames for times)");
}

Result<Argument> ParseArgument(TokenCursor& cursor) {
  Argument argument;
  const Token& first = cursor.peek();
  argument.location = first.location;
  if (first.kind == TokenKind::kIdentifier) {
    argument.kind = Argument::Kind::kName;
    argument.names.push_back(cursor.next().text);
    argument.text = argument.names.back();
    return argument;
  }
  if (first.kind == TokenKind::kLBrace) {
    cursor.next();
    argument.kind = Argument::Kind::kSet;
    do {
      const Token& name = cursor.next();
      if (name.kind != TokenKind::kIdentifier)
        return Expected(cursor.file(), name, "an event name");
      argument.names.push_back(name.text);
    } while (cursor.accept(TokenKind::kComma));
    if (!cursor.accept(TokenKind::kRBrace))
      return Expected(cursor.file(), cursor.peek(), "',' or '}'");
    argument.text = "{set}";
    return argument;
  }
  if (first.kind == TokenKind::kLess || first.kind == TokenKind::kGreater) {
    argument.kind = Argument::Kind::kBand;
    for (;;) {
      const Token& comparison = cursor.next();
      if (comparison.kind != TokenKind::kLess && comparison.kind != TokenKind::kGreater) {
        return Expected(cursor.file(), comparison, "'<' or '>' after 'and'");
      }
      auto quantity = ParseQuantity(cursor);
      if (!quantity.ok()) return quantity.error();
      argument.bounds.emplace_back(comparison.kind, quantity.value());
      if (cursor.peek().kind != TokenKind::kIdentifier || cursor.peek().text != "and") break;
      cursor.next();
    }
    return argument;
  }
  if (first.kind == TokenKind::kNumber) {
    auto quantity = ParseQuantity(cursor);
    if (!quantity.ok()) return quantity.error();
    if (cursor.accept(TokenKind::kRange)) {
      auto far = ParseQuantity(cursor);
      if (!far.ok()) return far.error();
      argument.kind = Argument::Kind::kBand;
      argument.bounds.emplace_back(TokenKind::kGreater, quantity.value());
      argument.bounds.emplace_back(TokenKind::kLess, far.value());
      return argument;
    }
    argument.kind = Argument::Kind::kQuantity;
    argument.quantity = quantity.value();
    return argument;
  }
  return Expected(cursor.file(), first, "an argument (a name, {names}, a distance or a time)");
}

struct Signature {
  const char* name;
  RuleFunction function;
  size_t min_arguments, max_arguments;
  const char* usage;
};

constexpr Signature kSignatures[] = {
    {"pos", RuleFunction::kPos, 1, 2, "pos([start|end,] point)"},
    {"dir", RuleFunction::kDir, 1, 1, "dir(target)"},
    {"synch", RuleFunction::kSynch, 3, 3, "synch(target, event or {events}, time offset)"},
    {"dist", RuleFunction::kDist, 2, 2, "dist(target, distance band)"},
    {"line", RuleFunction::kLine, 2, 2, "line(a, b)"},
};

Result<std::string> NameArgument(const std::string& file, const Argument& argument,
                                 const char* usage) {
  if (argument.kind != Argument::Kind::kName) {
    return ErrorAt(file, argument.location,
                   std::string("expected a target name here (") + usage + ")");
  }
  return argument.names.front();
}

Status CheckLength(const std::string& file, const Quantity& quantity) {
  if (quantity.dimension == Dimension::kLength) return Status::Ok();
  if (quantity.dimension == Dimension::kNone) {
    return ErrorAt(file, quantity.location,
                   "expected a distance unit (m, cm or mm) after " + quantity.text);
  }
  return ErrorAt(file, quantity.location,
                 "expected a distance (m, cm or mm), found the time '" + quantity.text + "'");
}

Result<DistanceBand> BandArgument(const std::string& file, const Argument& argument) {
  DistanceBand band;
  if (argument.kind == Argument::Kind::kQuantity) {  // "2.5 m": within 2.5 m
    if (Status status = CheckLength(file, argument.quantity); !status.ok()) return status.error();
    band.far_m = argument.quantity.value;
    return band;
  }
  if (argument.kind != Argument::Kind::kBand) {
    return ErrorAt(
        file, argument.location,
        "expected a distance band ('2.5 m', '> 1.5 m', '> 50 cm and < 2 m', '1 m .. 2 m')");
  }
  for (const auto& [comparison, quantity] : argument.bounds) {
    if (Status status = CheckLength(file, quantity); !status.ok()) return status.error();
    (comparison == TokenKind::kLess ? band.far_m : band.near_m) = quantity.value;
  }
  if (band.near_m && band.far_m && *band.near_m >= *band.far_m) {
    return ErrorAt(file, argument.location,
                   "empty distance band: the lower bound is not below the upper");
  }
  return band;
}

Result<TimeOffset> TimeArgument(const std::string& file, const Argument& argument) {
  TimeOffset offset;
  if (argument.kind == Argument::Kind::kName) {
    offset.kind = TimeOffset::Kind::kNamed;
    offset.name = argument.names.front();
    return offset;
  }
  if (argument.kind == Argument::Kind::kQuantity) {
    const Quantity& quantity = argument.quantity;
    if (quantity.dimension == Dimension::kTime ||
        (quantity.dimension == Dimension::kNone && quantity.value == 0.0)) {
      offset.value = quantity.value;
      return offset;
    }
    if (quantity.dimension == Dimension::kFrames) {
      offset.kind = TimeOffset::Kind::kFrames;
      offset.value = quantity.value;
      return offset;
    }
    if (quantity.dimension == Dimension::kLength) {
      return ErrorAt(
          file, quantity.location,
          "expected a time offset (s, ms or frames), found the distance '" + quantity.text + "'");
    }
    return ErrorAt(file, quantity.location,
                   "expected a time unit (s, ms or frames) after " + quantity.text);
  }
  return ErrorAt(file, argument.location,
                 "expected a time offset (0, 0.5 s, 10 frames or a name such as Δt)");
}

Status FillRule(const std::string& file, const Signature& signature,
                const std::vector<Argument>& arguments, SemanticRule& rule) {
  auto name = [&](size_t i) { return NameArgument(file, arguments[i], signature.usage); };
  switch (signature.function) {
    case RuleFunction::kPos: {
      size_t point = arguments.size() - 1;
      if (arguments.size() == 2) {
        auto frame = name(0);
        if (!frame.ok()) return frame.error();
        if (frame.value() != "start" && frame.value() != "end") {
          return ErrorAt(
              file, arguments[0].location,
              "expected 'start' or 'end' (which frame of the clip), found '" + frame.value() + "'");
        }
        rule.at_start = frame.value() == "start";
      }
      auto target = name(point);
      if (!target.ok()) return target.error();
      rule.target = target.value();
      return Status::Ok();
    }
    case RuleFunction::kDir: {
      auto target = name(0);
      if (!target.ok()) return target.error();
      rule.target = target.value();
      return Status::Ok();
    }
    case RuleFunction::kLine: {
      auto a = name(0), b = name(1);
      if (!a.ok()) return a.error();
      if (!b.ok()) return b.error();
      rule.target = a.value();
      rule.second_target = b.value();
      return Status::Ok();
    }
    case RuleFunction::kDist: {
      auto target = name(0);
      if (!target.ok()) return target.error();
      auto band = BandArgument(file, arguments[1]);
      if (!band.ok()) return band.error();
      rule.target = target.value();
      rule.band = band.value();
      return Status::Ok();
    }
    case RuleFunction::kSynch: {
      auto target = name(0);
      if (!target.ok()) return target.error();
      const Argument& events = arguments[1];
      if (events.kind != Argument::Kind::kName && events.kind != Argument::Kind::kSet) {
        return ErrorAt(file, events.location, "expected an event or a {set} of events (synch)");
      }
      auto offset = TimeArgument(file, arguments[2]);
      if (!offset.ok()) return offset.error();
      rule.target = target.value();
      rule.events = events.names;
      rule.offset = offset.value();
      return Status::Ok();
    }
  }
  return Status::Ok();
}

Result<SemanticRule> ParseRule(TokenCursor& cursor) {
  const Token& function = cursor.next();
  if (function.kind != TokenKind::kIdentifier) {
    return Expected(cursor.file(), function, "a rule function (pos, dir, synch, dist or line)");
  }
  const Signature* signature = nullptr;
  for (const Signature& candidate : kSignatures) {
    if (function.text == candidate.name) signature = &candidate;
  }
  if (!signature) {
    return ErrorAt(
        cursor.file(), function.location,
        "unknown rule function '" + function.text + "' (expected pos, dir, synch, dist or line)");
  }
  if (!cursor.accept(TokenKind::kLParen)) {
    return Expected(cursor.file(), cursor.peek(), "'(' after " + function.text);
  }
  std::vector<Argument> arguments;
  if (cursor.peek().kind != TokenKind::kRParen) {
    do {
      auto argument = ParseArgument(cursor);
      if (!argument.ok()) return argument.error();
      arguments.push_back(std::move(argument.value()));
    } while (cursor.accept(TokenKind::kComma));
  }
  const Token& close = cursor.peek();
  if (!cursor.accept(TokenKind::kRParen)) return Expected(cursor.file(), close, "',' or ')'");
  if (arguments.size() < signature->min_arguments || arguments.size() > signature->max_arguments) {
    std::string expected = signature->min_arguments == signature->max_arguments
                               ? std::to_string(signature->min_arguments)
                               : std::to_string(signature->min_arguments) + " or " +
                                     std::to_string(signature->max_arguments);
    return ErrorAt(cursor.file(), function.location,
                   function.text + " takes " + expected + " argument(s): " + signature->usage +
                       ", found " + std::to_string(arguments.size()));
  }
  SemanticRule rule;
  rule.function = signature->function;
  if (Status status = FillRule(cursor.file(), *signature, arguments, rule); !status.ok()) {
    return status.error();
  }
  return rule;
}

}  // namespace

Result<std::vector<SemanticRule>> ParseRuleList(TokenCursor& cursor) {
  std::vector<SemanticRule> rules;
  if (cursor.at_end())
    return Expected(cursor.file(), cursor.peek(), "a rule (pos, dir, synch, dist or line)");
  for (;;) {
    auto rule = ParseRule(cursor);
    if (!rule.ok()) return rule.error();
    rules.push_back(std::move(rule.value()));
    if (cursor.at_end()) break;
    bool separated = cursor.accept(TokenKind::kComma);
    if (!separated && cursor.peek().kind == TokenKind::kIdentifier && cursor.peek().text == "and") {
      cursor.next();
      separated = true;
    }
    if (!separated) return Expected(cursor.file(), cursor.peek(), "',' or 'and' between rules");
  }
  return rules;
}

}  // namespace mg
}  // namespace mogra
