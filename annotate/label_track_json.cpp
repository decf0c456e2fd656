// Label tracks as JSON rows, and the JSON reading BABEL shares: nesting limit, parse errors at
// their byte, values in messages, frames from JSON numbers.
#include "annotate/label_track_internal.h"

#include <exception>
#include <string>

#include "core/json_nesting.h"
#include "core/text.h"

namespace mogra::label_track_internal {

// Deep nesting is refused before nlohmann builds it (core/json_nesting.h): no label file needs
// it, and copies and dump() of deep documents recurse.
Status CheckNesting(const Context& ctx) {
  const size_t at = FindJsonNestingBeyond(ctx.text);
  if (at == std::string_view::npos) return Status::Ok();
  return ctx.problems.Fatal(at, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                    " levels of arrays and objects (expected at most " +
                                    std::to_string(kMaxJsonDepth) + ", found more)");
}

Result<Json> ParseJson(const Context& ctx) {
  MOGRA_TRY(CheckNesting(ctx));
  try {
    return Json::parse(ctx.text.data(), ctx.text.data() + ctx.text.size());
  } catch (const Json::parse_error& e) {
    // e.byte counts the characters read, the offending one included.
    const size_t at = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, ctx.text.size());
    const std::string what = e.what();
    const size_t syntax = what.find("syntax error");
    return ctx.problems.Fatal(
        at, "invalid JSON: " + Escape(what.substr(syntax == std::string::npos ? 0 : syntax), 200));
  } catch (const Json::out_of_range& e) {  // a number beyond double, reported without position
    const std::string what = e.what();
    const size_t quote = what.find('\'');
    const std::string token =
        quote == std::string::npos ? "" : what.substr(quote + 1, what.size() - quote - 2);
    const size_t at = token.empty() ? 0 : ctx.text.find(token);
    return ctx.problems.Fatal(
        at == std::string_view::npos ? 0 : at,
        "expected a number within the range of a double, found " + Describe(token));
  } catch (const std::exception& e) {
    return ctx.problems.Fatal(0, "invalid JSON: " + Escape(e.what(), 200));
  }
}

std::string Found(const Json& v) {
  if (v.is_string()) return "the string " + Describe(v.get<std::string>());
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  return v.dump();
}

std::string ExtraText(const Json& v) {
  return v.is_string() ? v.get<std::string>()
                       : v.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Result<uint32_t> FrameFromJson(const Json& v, std::string_view what) {
  if (v.is_number_unsigned()) {
    const uint64_t n = v.get<uint64_t>();
    return FrameFromDouble(n < kFrameLimit ? static_cast<double>(n) : kFrameLimit, what, v.dump());
  }
  if (v.is_number()) return FrameFromDouble(v.get<double>(), what, v.dump());
  return MakeError(ErrorCode::kInvalidInput,
                   "expected a frame number for '" + std::string(what) + "', found " + Found(v));
}

// ---- JSON rows -----------------------------------------------------------------------------
void ReadJsonTake(const Context& ctx, const JsonPositions& pos, const Json& take, Candidate& c) {
  c.take_at = pos(take);
  if (take.is_string()) c.take_ref = take.get<std::string>();
  if (take.is_number_unsigned()) c.take_ref = "take:" + std::to_string(take.get<uint64_t>());
  c.has_take = take.is_string() || take.is_number_unsigned();
  if (!c.has_take) {
    ctx.problems.Add(c.at, c.take_at, "expected a take (an id or a name), found " + Found(take));
  }
}

void ReadJsonSymbol(const Context& ctx, const JsonPositions& pos, const Json& symbol,
                    Candidate& c) {
  c.symbol_at = pos(symbol);
  c.has_symbol = symbol.is_string();
  if (c.has_symbol) {
    c.row.symbol = symbol.get<std::string>();
  } else {
    ctx.problems.Add(c.at, c.symbol_at, "expected a symbol string, found " + Found(symbol));
  }
}

void ReadJsonRow(const Context& ctx, const JsonPositions& pos, const Json& item,
                 std::vector<Candidate>& rows) {
  static constexpr const char* kNames[] = {"take", "first", "end", "symbol"};
  Candidate& c = ctx.Start(rows, pos(item));
  if (!item.is_object()) {
    ctx.problems.Add(
        c.at, c.at,
        "expected a label row {\"take\", \"first\", \"end\", \"symbol\"}, found " + Found(item));
    return;
  }
  const Json* fields[4] = {nullptr, nullptr, nullptr, nullptr};
  for (auto it = item.begin(); it != item.end(); ++it) {
    const auto k = std::find(std::begin(kNames), std::end(kNames), it.key()) - std::begin(kNames);
    if (k < 4) {
      fields[k] = &it.value();
    } else if (std::string text = ExtraText(it.value()); !text.empty()) {
      c.row.extras[it.key()] = std::move(text);
    }
  }
  for (size_t k = 0; k < 4; ++k) {
    if (fields[k]) continue;
    ctx.problems.Add(c.at, c.at,
                     std::string("expected a member \"") + kNames[k] + "\" in the row, found none");
  }
  if (fields[0]) ReadJsonTake(ctx, pos, *fields[0], c);
  if (fields[1] && fields[2]) {
    c.first_at = pos(*fields[1]);
    c.end_at = pos(*fields[2]);
    SetFrames(ctx, c, FrameFromJson(*fields[1], "first"), FrameFromJson(*fields[2], "end"));
  }
  if (fields[3]) ReadJsonSymbol(ctx, pos, *fields[3], c);
}

Status ParseJsonRows(const Context& ctx, std::vector<Candidate>& rows) {
  auto doc = ParseJson(ctx);
  if (!doc) return doc.error();
  JsonPositions pos;
  MOGRA_TRY(pos.Build(ctx, *doc));
  if (!doc->is_array()) {
    return ctx.problems.Fatal(pos(*doc), "expected an array of label rows, found " + Found(*doc));
  }
  for (const Json& item : *doc) ReadJsonRow(ctx, pos, item, rows);
  return Status::Ok();
}

}  // namespace mogra::label_track_internal
