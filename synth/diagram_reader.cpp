// Diagram JSON → Diagram (structure and types; references are checked by CompileDiagram).
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/file_io.h"
#include "core/json_nesting.h"
#include "synth/diagram.h"

namespace mogra {
namespace {

using Json = nlohmann::ordered_json;

// A JSON value as it appears in messages: strings quoted, long values cut.
std::string Shown(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  if (value.is_object()) return "an object " + text;
  if (value.is_array()) return "an array " + text;
  if (value.is_null()) return "null";
  return text;
}

class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  Error Fail(const std::string& pointer, const std::string& expected, const Json& found) const {
    return MakeError(ErrorCode::kInvalidInput, file_ + ": " + (pointer.empty() ? "/" : pointer) +
                                                   ": expected " + expected + ", found " +
                                                   Shown(found));
  }
  Error FailText(const std::string& pointer, const std::string& text) const {
    return MakeError(ErrorCode::kInvalidInput,
                     file_ + ": " + (pointer.empty() ? "/" : pointer) + ": " + text);
  }

  // Every key of `object` must be one of `allowed`.
  Status Keys(const Json& object, const std::string& pointer,
              std::initializer_list<const char*> allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* key : allowed) {
        known = known || it.key() == key;
        list += (list.empty() ? "" : ", ") + std::string(key);
      }
      if (!known) {
        return FailText(pointer + "/" + it.key(),
                        "unknown key \"" + it.key() + "\" (expected one of: " + list + ")");
      }
    }
    return Status::Ok();
  }

  Result<const Json*> Member(const Json& object, const std::string& pointer, const char* key,
                             bool required) const {
    auto it = object.find(key);
    if (it == object.end()) {
      if (required) return FailText(pointer, std::string("missing required key \"") + key + "\"");
      return static_cast<const Json*>(nullptr);
    }
    return &*it;
  }

  Result<std::string> String(const Json& object, const std::string& pointer, const char* key,
                             bool required) const {
    auto member = Member(object, pointer, key, required);
    if (!member.ok()) return member.error();
    if (!member.value()) return std::string();
    const Json& v = *member.value();
    if (!v.is_string() || v.get<std::string>().empty())
      return Fail(pointer + "/" + key, "a non-empty string", v);
    return v.get<std::string>();
  }

  Result<glm::vec2> Point(const Json& v, const std::string& pointer) const {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      return Fail(pointer, "a point [x, z] (two numbers, metres)", v);
    const double x = v[0].get<double>(), z = v[1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(z) || std::abs(x) > 1000 || std::abs(z) > 1000)
      return Fail(pointer, "a point within 1000 m of the origin", v);
    return glm::vec2(static_cast<float>(x), static_cast<float>(z));
  }

  Result<std::vector<glm::vec2>> Path(const Json& object, const std::string& pointer,
                                      bool required) const {
    auto member = Member(object, pointer, "path", required);
    if (!member.ok()) return member.error();
    std::vector<glm::vec2> path;
    if (!member.value()) return path;
    const Json& v = *member.value();
    const std::string at = pointer + "/path";
    if (!v.is_array() || v.empty() || v.size() > 64)
      return Fail(at, "a path: an array of 1 to 64 points [x, z]", v);
    for (size_t i = 0; i < v.size(); ++i) {
      auto p = Point(v[i], at + "/" + std::to_string(i));
      if (!p.ok()) return p.error();
      path.push_back(p.value());
    }
    return path;
  }

  // One of `names` (index into it), or `fallback` when the key is absent.
  Result<int> Choice(const Json& object, const std::string& pointer, const char* key,
                     std::initializer_list<const char*> names, int fallback) const {
    auto member = Member(object, pointer, key, false);
    if (!member.ok()) return member.error();
    if (!member.value()) return fallback;
    const Json& v = *member.value();
    std::string list;
    int index = 0, found = -1;
    for (const char* name : names) {
      if (v.is_string() && v.get<std::string>() == name) found = index;
      const bool last = index + 1 == static_cast<int>(names.size());
      list += (index == 0 ? "\"" : last ? " or \"" : ", \"") + std::string(name) + "\"";
      ++index;
    }
    if (found < 0) return Fail(pointer + "/" + key, list, v);
    return found;
  }

  Result<Diagram> Read(const Json& root) const {
    Diagram d;
    d.file = file_;
    if (!root.is_object())
      return Fail("", "a diagram object {\"court\", \"players\", \"elements\"}", root);
    if (Status s = Keys(root, "", {"name", "description", "court", "players", "elements"}); !s)
      return s.error();
    auto name = String(root, "", "name", false);
    if (!name.ok()) return name.error();
    d.name = name.value();
    if (auto it = root.find("description"); it != root.end() && !it->is_string())
      return Fail("/description", "a string", *it);

    auto court = Member(root, "", "court", true);
    if (!court.ok()) return court.error();
    const Json& c = *court.value();
    if (!c.is_object()) return Fail("/court", "an object {\"rim\": [x, z]}", c);
    if (Status s = Keys(c, "/court", {"rim"}); !s) return s.error();
    auto rim = Member(c, "/court", "rim", true);
    if (!rim.ok()) return rim.error();
    auto rim_point = Point(*rim.value(), "/court/rim");
    if (!rim_point.ok()) return rim_point.error();
    d.rim = rim_point.value();

    auto players = Member(root, "", "players", true);
    if (!players.ok()) return players.error();
    const Json& ps = *players.value();
    if (!ps.is_array() || ps.empty() || ps.size() > 32)
      return Fail("/players", "an array of 1 to 32 players", ps);
    for (size_t i = 0; i < ps.size(); ++i) {
      auto player = ReadPlayer(ps[i], "/players/" + std::to_string(i));
      if (!player.ok()) return player.error();
      d.players.push_back(std::move(player.value()));
    }

    auto elements = Member(root, "", "elements", true);
    if (!elements.ok()) return elements.error();
    const Json& es = *elements.value();
    if (!es.is_array() || es.size() > 256)
      return Fail("/elements", "an array of at most 256 elements", es);
    for (size_t i = 0; i < es.size(); ++i) {
      auto element = ReadElement(es[i], "/elements/" + std::to_string(i), i);
      if (!element.ok()) return element.error();
      d.elements.push_back(std::move(element.value()));
    }
    return d;
  }

 private:
  Result<DiagramPlayer> ReadPlayer(const Json& v, const std::string& at) const {
    DiagramPlayer p;
    if (!v.is_object()) return Fail(at, "a player {\"id\", \"team\", \"start\"}", v);
    if (Status s = Keys(v, at, {"id", "team", "start", "heading", "marks", "ball"}); !s)
      return s.error();
    auto id = String(v, at, "id", true);
    if (!id.ok()) return id.error();
    p.id = id.value();
    auto team = Member(v, at, "team", true);
    if (!team.ok()) return team.error();
    auto team_choice = Choice(v, at, "team", {"offense", "defense"}, 0);
    if (!team_choice.ok()) return team_choice.error();
    p.team = team_choice.value() == 0 ? DiagramTeam::kOffense : DiagramTeam::kDefense;
    auto start = Member(v, at, "start", true);
    if (!start.ok()) return start.error();
    auto point = Point(*start.value(), at + "/start");
    if (!point.ok()) return point.error();
    p.start = point.value();
    if (auto it = v.find("heading"); it != v.end()) {
      if (!it->is_number() || !std::isfinite(it->get<double>()))
        return Fail(at + "/heading", "a heading in degrees (0 = +z, 90 = +x)", *it);
      p.has_heading = true;
      p.heading = static_cast<float>(it->get<double>() * std::numbers::pi / 180.0);
    }
    auto marks = String(v, at, "marks", false);
    if (!marks.ok()) return marks.error();
    p.marks = marks.value();
    if (auto it = v.find("ball"); it != v.end()) {
      if (!it->is_boolean()) return Fail(at + "/ball", "true or false", *it);
      p.ball = it->get<bool>();
    }
    return p;
  }

  Result<DiagramElement> ReadElement(const Json& v, const std::string& at, size_t index) const {
    DiagramElement e;
    e.step = static_cast<uint32_t>(index + 1);
    if (!v.is_object()) return Fail(at, "an element {\"type\": …}", v);
    auto type = Member(v, at, "type", true);
    if (!type.ok()) return type.error();
    auto choice = Choice(v, at, "type", {"move", "pass", "shoot", "screen", "feint"}, 0);
    if (!choice.ok()) return choice.error();
    e.type = static_cast<ElementType>(choice.value());
    Status keys;
    switch (e.type) {
      case ElementType::kMove:
        keys = Keys(v, at, {"type", "step", "player", "path", "style"});
        break;
      case ElementType::kPass:
        keys = Keys(v, at, {"type", "step", "from", "to"});
        break;
      case ElementType::kShoot:
        keys = Keys(v, at, {"type", "step", "player", "shot", "blocked_by"});
        break;
      case ElementType::kScreen:
        keys = Keys(v, at, {"type", "step", "player", "path", "style", "defender"});
        break;
      case ElementType::kFeint:
        keys = Keys(v, at, {"type", "step", "player", "path", "pivot"});
        break;
    }
    if (!keys) return keys.error();
    if (auto it = v.find("step"); it != v.end()) {
      if (!it->is_number_integer() || it->get<int64_t>() < 1 || it->get<int64_t>() > 1000000)
        return Fail(at + "/step", "a time step: an integer >= 1", *it);
      e.step = static_cast<uint32_t>(it->get<int64_t>());
    }
    const bool pass = e.type == ElementType::kPass;
    auto player = String(v, at, pass ? "from" : "player", true);
    if (!player.ok()) return player.error();
    e.player = player.value();
    if (pass) {
      auto to = String(v, at, "to", true);
      if (!to.ok()) return to.error();
      e.receiver = to.value();
    }
    if (e.type == ElementType::kMove || e.type == ElementType::kScreen ||
        e.type == ElementType::kFeint) {
      auto path = Path(v, at, e.type == ElementType::kMove);
      if (!path.ok()) return path.error();
      e.path = std::move(path.value());
    }
    if (e.type == ElementType::kMove || e.type == ElementType::kScreen) {
      auto style = e.type == ElementType::kMove
                       ? Choice(v, at, "style", {"auto", "walk", "run", "dribble"}, 0)
                       : Choice(v, at, "style", {"auto", "walk", "run"}, 0);
      if (!style.ok()) return style.error();
      e.style = static_cast<MoveStyle>(style.value());
    }
    if (e.type == ElementType::kScreen) {
      auto defender = String(v, at, "defender", true);
      if (!defender.ok()) return defender.error();
      e.defender = defender.value();
    }
    if (e.type == ElementType::kShoot) {
      auto shot = Choice(v, at, "shot", {"auto", "shoot", "layup"}, 0);
      if (!shot.ok()) return shot.error();
      e.shot = static_cast<ShotKind>(shot.value());
      auto blocked = String(v, at, "blocked_by", false);
      if (!blocked.ok()) return blocked.error();
      e.blocked_by = blocked.value();
    }
    if (e.type == ElementType::kFeint) {
      auto side = Choice(v, at, "pivot", {"left", "right"}, 0);
      if (!side.ok()) return side.error();
      e.pivot = static_cast<PivotSide>(side.value());
    }
    return e;
  }

  const std::string& file_;
};

}  // namespace

const char* ElementTypeName(ElementType type) {
  switch (type) {
    case ElementType::kMove:
      return "move";
    case ElementType::kPass:
      return "pass";
    case ElementType::kShoot:
      return "shoot";
    case ElementType::kScreen:
      return "screen";
    case ElementType::kFeint:
      return "feint";
  }
  return "?";
}

const char* TeamName(DiagramTeam team) {
  return team == DiagramTeam::kOffense ? "offense" : "defense";
}

std::string DescribeElement(const Diagram& diagram, size_t index) {
  const DiagramElement& e = diagram.elements[index];
  std::string text =
      "element " + std::to_string(index + 1) + " (" + ElementTypeName(e.type) + " " + e.player;
  if (e.type == ElementType::kPass) text += " → " + e.receiver;
  if (e.type == ElementType::kScreen) text += " on " + e.defender;
  return text + ")";
}

Result<Diagram> ParseDiagram(std::string_view text, const std::string& file) {
  MOGRA_TRY(CheckJsonNesting(text, file));
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error …"
    std::string what = e.what();
    if (size_t colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    return MakeError(ErrorCode::kInvalidInput,
                     file + ":" + TextLineColumn(text, offset) + ": invalid JSON: " + what);
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInvalidInput, file + ": invalid JSON: " + e.what());
  }
  try {
    return Reader(file).Read(root);
  } catch (const std::exception& e) {  // nlohmann type errors: not expected after the checks
    return MakeError(ErrorCode::kInvalidInput, file + ": " + e.what());
  }
}

Result<Diagram> ReadDiagram(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text.ok()) return text.error();
  return ParseDiagram(text.value(), path);
}

}  // namespace mogra
