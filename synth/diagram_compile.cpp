// CompileDiagram: references and teams, ball tracing, role strings and auxiliary rules, and the
// grammar check of every role. The rules are documented in docs/diagram-format.md; every
// rejection message there comes from this file.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <unordered_map>

#include "synth/diagram.h"

namespace mogra {
namespace {

constexpr float kLayupRange = 2.5f;  // metres to the rim: an unspecified shot closer is a layup
constexpr const char* kOffenseStart = "SA";
constexpr const char* kDefenseStart = "SD";

std::string Quoted(const std::vector<std::string>& role) {
  std::string text;
  for (const std::string& s : role) text += (text.empty() ? "" : " ") + s;
  return "'" + text + "'";
}

float HeadingTowards(glm::vec2 from, glm::vec2 to) {
  const glm::vec2 d = to - from;
  if (std::abs(d.x) < 1e-6f && std::abs(d.y) < 1e-6f) return 0.0f;
  return std::atan2(d.x, d.y);  // 0 = +z, positive towards +x
}

const char* Verb(const DiagramElement& e) {
  switch (e.type) {
    case ElementType::kPass:
      return "passes";
    case ElementType::kShoot:
      return "shoots";
    default:
      return "dribbles";
  }
}

class Compiler {
 public:
  Compiler(const Diagram& d, const Grammar& g, DiagramFault* fault) : d_(d), g_(g), fault_(fault) {}

  Result<SynthesisProblem> Run() {
    for (const char* start : {kOffenseStart, kDefenseStart}) {
      const SymbolId s = g_.find_symbol(start);
      if (s == kNoSymbol || g_.augmented_start(s) == kNoSymbol) {
        return Reject("the grammar '" + g_.file() + "' has no start symbol " + start +
                      " (offense starts at SA, defense at SD)");
      }
    }
    if (Status s = CheckPlayers(); !s) return s.error();
    if (Status s = CheckElements(); !s) return s.error();
    if (Status s = TraceBall(); !s) return s.error();
    if (Status s = Derive(); !s) return s.error();
    if (Status s = CheckRoles(); !s) return s.error();
    return std::move(out_);
  }

 private:
  static Error Reject(std::string message) {
    return MakeError(ErrorCode::kInvalidInput, std::move(message));
  }
  // A rejection that names the players (and element) at fault, for DiagramFault.
  Error RejectOf(std::vector<std::string> players, std::string message,
                 size_t element = SIZE_MAX) const {
    if (fault_) {
      fault_->element = element == SIZE_MAX ? -1 : static_cast<int32_t>(element);
      fault_->players = std::move(players);
    }
    return Reject(std::move(message));
  }
  Error RejectAt(size_t element, const std::string& why) const {
    const DiagramElement& e = d_.elements[element];
    std::vector<std::string> players{e.player};
    for (const std::string* other : {&e.receiver, &e.defender, &e.blocked_by})
      if (!other->empty()) players.push_back(*other);
    return RejectOf(std::move(players), DescribeElement(d_, element) + ": " + why, element);
  }
  bool Offense(uint32_t c) const { return d_.players[c].team == DiagramTeam::kOffense; }
  const std::string& Id(uint32_t c) const { return d_.players[c].id; }

  std::string PlayerList() const {
    std::string list;
    for (const DiagramPlayer& p : d_.players) list += (list.empty() ? "" : ", ") + p.id;
    return list;
  }

  Result<uint32_t> Lookup(size_t element, const std::string& id) const {
    auto it = index_.find(id);
    if (it == index_.end()) {
      return RejectAt(element, "unknown player '" + id + "' (players: " + PlayerList() + ")");
    }
    return it->second;
  }

  Status CheckPlayers() {
    uint32_t ball = kNoCharacter;
    for (uint32_t c = 0; c < d_.players.size(); ++c) {
      const DiagramPlayer& p = d_.players[c];
      auto [it, added] = index_.emplace(p.id, c);
      if (!added) {
        return RejectOf({p.id}, "players " + std::to_string(it->second + 1) + " and " +
                                    std::to_string(c + 1) + " are both named '" + p.id + "'");
      }
    }
    for (uint32_t c = 0; c < d_.players.size(); ++c) {
      const DiagramPlayer& p = d_.players[c];
      if (!p.marks.empty()) {
        if (Offense(c)) {
          return RejectOf({p.id}, "player " + p.id +
                                      " is an attacker: only defenders mark (\"marks\": \"" +
                                      p.marks + "\")");
        }
        auto it = index_.find(p.marks);
        if (it == index_.end()) {
          return RejectOf({p.id}, "player " + p.id + " marks unknown player '" + p.marks +
                                      "' (players: " + PlayerList() + ")");
        }
        if (!Offense(it->second)) {
          return RejectOf({p.id, p.marks}, "player " + p.id + " marks " + p.marks +
                                               ", a defender: defenders mark attackers");
        }
      }
      if (p.ball) {
        if (!Offense(c)) {
          return RejectOf({p.id}, "player " + p.id +
                                      " is a defender: only an attacker can start with the ball");
        }
        if (ball != kNoCharacter) {
          return RejectOf({Id(ball), p.id}, "two ball holders: " + Id(ball) + " and " + p.id +
                                                " both start with the ball (\"ball\": true)");
        }
        ball = c;
      }
    }
    stated_holder_ = ball;
    return Status::Ok();
  }

  Status CheckElements() {
    for (size_t i = 0; i < d_.elements.size(); ++i) {
      const DiagramElement& e = d_.elements[i];
      if (i > 0 && e.step < d_.elements[i - 1].step) {
        return RejectAt(i, "step " + std::to_string(e.step) + " comes before step " +
                               std::to_string(d_.elements[i - 1].step) + " of element " +
                               std::to_string(i) +
                               ": a link backward in time (list the elements in time order)");
      }
      auto player = Lookup(i, e.player);
      if (!player.ok()) return player.error();
      const uint32_t p = player.value();
      const bool attacker = Offense(p);
      switch (e.type) {
        case ElementType::kPass: {
          if (!attacker) return RejectAt(i, e.player + " is a defender: only attackers pass");
          auto receiver = Lookup(i, e.receiver);
          if (!receiver.ok()) return receiver.error();
          if (receiver.value() == p)
            return RejectAt(i, "a pass to oneself: " + e.player + " passes to " + e.receiver);
          if (!Offense(receiver.value()))
            return RejectAt(i, e.receiver + " is a defender: a pass goes to an attacker");
          break;
        }
        case ElementType::kShoot:
          if (!attacker) return RejectAt(i, e.player + " is a defender: only attackers shoot");
          if (!e.blocked_by.empty()) {
            auto blocker = Lookup(i, e.blocked_by);
            if (!blocker.ok()) return blocker.error();
            if (Offense(blocker.value()))
              return RejectAt(i, e.blocked_by + " is an attacker: only a defender blocks a shot");
          }
          break;
        case ElementType::kScreen: {
          if (!attacker)
            return RejectAt(i, e.player + " is a defender: only attackers set screens");
          auto defender = Lookup(i, e.defender);
          if (!defender.ok()) return defender.error();
          if (Offense(defender.value()))
            return RejectAt(i, e.defender + " is an attacker: a screen is set against a defender");
          break;
        }
        case ElementType::kFeint:
          if (!attacker) return RejectAt(i, e.player + " is a defender: only attackers feint");
          break;
        case ElementType::kMove:
          if (!attacker && e.style == MoveStyle::kDribble)
            return RejectAt(i, e.player + " is a defender: a defender does not dribble");
          break;
      }
    }
    return Status::Ok();
  }

  // Elements that need the ball whatever the state: passes, shots, dribbling moves.
  static bool UsesBall(const DiagramElement& e) {
    return e.type == ElementType::kPass || e.type == ElementType::kShoot ||
           (e.type == ElementType::kMove && e.style == MoveStyle::kDribble);
  }

  Status TraceBall() {
    const size_t n = d_.elements.size();
    holder_before_.assign(n, kNoCharacter);
    // Backward: from the last ball action, follow each user to the pass that gave it the ball.
    uint32_t origin = kNoCharacter;
    size_t traced_from = n;
    for (size_t i = n; i-- > 0;) {
      if (!UsesBall(d_.elements[i])) continue;
      traced_from = i;
      origin = index_.at(d_.elements[i].player);
      for (size_t at = i; at-- > 0;) {
        const DiagramElement& e = d_.elements[at];
        if (e.type == ElementType::kPass && index_.at(e.receiver) == origin)
          origin = index_.at(e.player);
      }
      break;
    }
    if (stated_holder_ != kNoCharacter && origin != kNoCharacter && origin != stated_holder_) {
      return RejectOf({Id(stated_holder_), Id(origin)},
                      "two ball holders: " + Id(stated_holder_) +
                          " starts with the ball (\"ball\": true), but the ball traced backward "
                          "from " +
                          DescribeElement(d_, traced_from) + " starts with " + Id(origin),
                      traced_from);
    }
    initial_holder_ = stated_holder_ != kNoCharacter ? stated_holder_ : origin;

    // Forward: every ball action by the holder, one ball, never used in the step it is caught.
    uint32_t holder = initial_holder_;
    size_t received_at = n, shot_at = n;  // n: from the start / no shot yet
    for (size_t i = 0; i < n; ++i) {
      holder_before_[i] = holder;
      const DiagramElement& e = d_.elements[i];
      if (!UsesBall(e)) continue;
      const uint32_t p = index_.at(e.player);
      if (holder != p) {
        if (holder == kNoCharacter && shot_at < n) {
          return RejectAt(i, e.player + " " + Verb(e) +
                                 " without the ball: nobody holds it after " +
                                 DescribeElement(d_, shot_at));
        }
        for (size_t j = i + 1; j < n; ++j) {
          const DiagramElement& later = d_.elements[j];
          if (later.type == ElementType::kPass && later.receiver == e.player) {
            return RejectAt(i, e.player + " " + Verb(e) + " a ball it receives only later, at " +
                                   DescribeElement(d_, j) + ": a link backward in time");
          }
        }
        for (size_t j = 0; j < n; ++j) {
          const DiagramElement& other = d_.elements[j];
          if (j != i && other.step == e.step && UsesBall(other) && other.player != e.player) {
            return RejectAt(i, e.player + " " + Verb(e) + " in step " + std::to_string(e.step) +
                                   ", and so does " + other.player + " at " +
                                   DescribeElement(d_, j) +
                                   ": the diagram implies two ball holders");
          }
        }
        const std::string where =
            holder == kNoCharacter
                ? std::string("nobody holds it")
                : Id(holder) + " holds it " +
                      (received_at < n ? "since " + DescribeElement(d_, received_at)
                                       : std::string("from the start"));
        return RejectAt(i, e.player + " " + Verb(e) + " without the ball (" + where +
                               "): the diagram implies two ball holders");
      }
      if (received_at < n && d_.elements[received_at].step == e.step) {
        return RejectAt(i, e.player + " " + Verb(e) + " in step " + std::to_string(e.step) +
                               ", the step in which it catches the ball (" +
                               DescribeElement(d_, received_at) +
                               "): a link backward in time (give it a later step)");
      }
      if (e.type == ElementType::kPass) {
        holder = index_.at(e.receiver);
        received_at = i;
      } else if (e.type == ElementType::kShoot) {
        holder = kNoCharacter;
        shot_at = i;
        received_at = n;
      }
    }
    return Status::Ok();
  }

  // Appends `symbol` to character c's role; returns its role index.
  uint32_t Add(uint32_t c, const char* symbol, size_t element) {
    CharacterProblem& ch = out_.characters[c];
    ch.role.push_back(symbol);
    role_elements_[c].push_back(element);
    return static_cast<uint32_t>(ch.role.size() - 1);
  }

  void AddPosition(uint32_t c, uint32_t role_index, bool at_start, glm::vec2 point,
                   std::string source) {
    out_.characters[c].constraints.push_back({.kind = ActionConstraint::Kind::kPosition,
                                              .role_index = role_index,
                                              .at_start = at_start,
                                              .point = point,
                                              .source = std::move(source)});
  }

  void AddDirection(uint32_t c, uint32_t role_index, glm::vec2 point, uint32_t target,
                    std::string source) {
    out_.characters[c].constraints.push_back({.kind = ActionConstraint::Kind::kDirection,
                                              .role_index = role_index,
                                              .point = point,
                                              .target = target,
                                              .source = std::move(source)});
  }

  void AddSynch(uint32_t a, uint32_t ia, const char* event_a, uint32_t b, uint32_t ib,
                const char* event_b, bool flight, std::string source) {
    SynchConstraint s;
    s.character_a = a;
    s.role_index_a = ia;
    s.event_a = event_a;
    s.character_b = b;
    s.role_index_b = ib;
    s.event_b = event_b;
    s.flight_time = flight;
    s.source = std::move(source);
    out_.synchs.push_back(std::move(s));
  }

  // A feint (without the ball) leads to a catch: the player's next action other than running is
  // a pass to it.
  Status CheckFeintLeadsToCatch(size_t i, uint32_t p) const {
    for (size_t j = i + 1; j < d_.elements.size(); ++j) {
      const DiagramElement& e = d_.elements[j];
      if (e.type == ElementType::kPass && e.receiver == Id(p)) return Status::Ok();
      if (e.player != Id(p) && !(e.type == ElementType::kScreen && e.defender == Id(p))) continue;
      if (e.type == ElementType::kMove &&
          (e.style == MoveStyle::kAuto || e.style == MoveStyle::kRun))
        continue;
      return RejectAt(i, "a feint leads to a catch (Catch -> Feint catch), but " + Id(p) +
                             "'s next action is " + DescribeElement(d_, j));
    }
    return RejectAt(i, "a feint leads to a catch (Catch -> Feint catch), but " + Id(p) +
                           " never catches the ball afterwards");
  }

  Status Derive() {
    const size_t players = d_.players.size();
    out_.name = d_.name.empty() ? d_.file : d_.name;
    out_.rim = d_.rim;
    out_.characters.resize(players);
    role_elements_.assign(players, {});
    std::vector<glm::vec2> position(players);
    const size_t none = d_.elements.size();  // role symbols not produced by an element
    for (uint32_t c = 0; c < players; ++c) {
      const DiagramPlayer& p = d_.players[c];
      CharacterProblem& ch = out_.characters[c];
      ch.id = p.id;
      ch.team = TeamName(p.team);
      ch.start_symbol = Offense(c) ? kOffenseStart : kDefenseStart;
      ch.start_position = position[c] = p.start;
      ch.has_ball = c == initial_holder_;
      if (!p.marks.empty()) ch.marks = index_.at(p.marks);
      ch.heading_fixed = p.has_heading;
      if (p.has_heading) {
        ch.start_heading = p.heading;
      } else if (Offense(c)) {
        ch.start_heading = HeadingTowards(p.start, d_.rim);
      } else {
        ch.start_heading = ch.marks != kNoCharacter
                               ? HeadingTowards(p.start, d_.players[ch.marks].start)
                               : HeadingTowards(d_.rim, p.start);
      }
      if (ch.has_ball) Add(c, "hold", none);
      if (ch.marks != kNoCharacter) Add(c, "guard", none);
    }
    for (size_t i = 0; i < d_.elements.size(); ++i) {
      const DiagramElement& e = d_.elements[i];
      const uint32_t p = index_.at(e.player);
      const bool holding = holder_before_[i] == p;
      const std::string at = "diagram: element " + std::to_string(i + 1) + ", ";
      switch (e.type) {
        case ElementType::kMove: {
          const char* symbol = e.style == MoveStyle::kWalk ? "walk" : "run";
          if (holding) {
            if (e.style == MoveStyle::kWalk || e.style == MoveStyle::kRun) {
              return RejectAt(i, e.player +
                                     " holds the ball: a ball holder moves by dribbling "
                                     "(style \"dribble\" or none), not \"" +
                                     std::string(symbol) + "\"");
            }
            symbol = "dribble";
          }
          const uint32_t k = Add(p, symbol, i);
          AddPosition(p, k, false, e.path.back(), at + "path end of " + e.player);
          position[p] = e.path.back();
          break;
        }
        case ElementType::kPass: {
          const uint32_t r = index_.at(e.receiver);
          const uint32_t kp = Add(p, "pass", i);
          const uint32_t kc = Add(r, "catch", i);
          const std::string what = "pass " + e.player + " → " + e.receiver;
          AddDirection(p, kp, {}, r, at + what);
          AddSynch(p, kp, "release", r, kc, "catch", true, at + what);
          break;
        }
        case ElementType::kShoot: {
          const bool layup =
              e.shot == ShotKind::kLayup ||
              (e.shot == ShotKind::kAuto &&
               std::hypot(position[p].x - d_.rim.x, position[p].y - d_.rim.y) <= kLayupRange);
          const uint32_t k = Add(p, layup ? "layup" : "shoot", i);
          AddDirection(p, k, d_.rim, kNoCharacter, at + "shot by " + e.player + " at the rim");
          if (!e.blocked_by.empty()) {
            const uint32_t b = index_.at(e.blocked_by);
            const uint32_t kb = Add(b, "block", i);
            AddSynch(p, k, "release", b, kb, "", false,
                     at + e.blocked_by + " blocks the shot by " + e.player);
          }
          break;
        }
        case ElementType::kScreen: {
          if (holding) {
            return RejectAt(i, e.player + " holds the ball: pass it before setting a screen");
          }
          if (!e.path.empty()) {
            const uint32_t k = Add(p, e.style == MoveStyle::kWalk ? "walk" : "run", i);
            AddPosition(p, k, false, e.path.back(), at + "path end of " + e.player);
            position[p] = e.path.back();
          }
          const uint32_t ks = Add(p, "screen", i);
          const uint32_t d = index_.at(e.defender);
          const uint32_t kd = Add(d, "push", i);
          AddSynch(p, ks, "", d, kd, "", false, at + "screen by " + e.player + " on " + e.defender);
          break;
        }
        case ElementType::kFeint: {
          if (holding) {  // a zigzag by the ball holder: a rapid pivot
            const uint32_t k =
                Add(p, e.pivot == PivotSide::kLeft ? "pivot_left" : "pivot_right", i);
            if (!e.path.empty()) {
              AddDirection(p, k, e.path.back(), kNoCharacter,
                           at + "pivot of " + e.player + " towards the zigzag's end");
            }
            break;
          }
          if (Status s = CheckFeintLeadsToCatch(i, p); !s) return s;
          const uint32_t k = Add(p, "feint", i);
          if (!e.path.empty()) {
            AddPosition(p, k, false, e.path.back(), at + "zigzag end of " + e.player);
            position[p] = e.path.back();
          }
          break;
        }
      }
    }
    for (uint32_t c = 0; c < players; ++c) {
      CharacterProblem& ch = out_.characters[c];
      if (ch.role.empty()) Add(c, Offense(c) ? "idle" : "guard", none);
      // The circle: the first action starts there.
      ch.constraints.insert(ch.constraints.begin(), {.kind = ActionConstraint::Kind::kPosition,
                                                     .role_index = 0,
                                                     .at_start = true,
                                                     .point = d_.players[c].start,
                                                     .source = "diagram: circle of " + ch.id});
    }
    return Status::Ok();
  }

  Status CheckRoles() {
    auto checker = RoleChecker::Create(g_);
    if (!checker.ok()) return checker.error();
    for (uint32_t c = 0; c < out_.characters.size(); ++c) {
      const CharacterProblem& ch = out_.characters[c];
      RoleChecker::Check check = checker->Verify(ch.role, ch.start_symbol);
      if (check.realisable) continue;
      std::string why = ch.id + "'s role " + Quoted(ch.role) + " is not realisable under " +
                        std::filesystem::path(g_.file()).filename().string() + " (" +
                        ch.start_symbol + "): " + check.message;
      const size_t element = check.failed_at < role_elements_[c].size()
                                 ? role_elements_[c][check.failed_at]
                                 : d_.elements.size();
      if (element < d_.elements.size()) return RejectAt(element, why);
      return RejectOf({ch.id}, why);
    }
    return Status::Ok();
  }

  const Diagram& d_;
  const Grammar& g_;
  DiagramFault* fault_;
  SynthesisProblem out_;
  std::unordered_map<std::string, uint32_t> index_;
  uint32_t stated_holder_ = kNoCharacter, initial_holder_ = kNoCharacter;
  std::vector<uint32_t> holder_before_;
  std::vector<std::vector<size_t>> role_elements_;
};

}  // namespace

Result<SynthesisProblem> CompileDiagram(const Diagram& diagram, const Grammar& grammar,
                                        DiagramFault* fault) {
  if (fault) *fault = DiagramFault{};
  return Compiler(diagram, grammar, fault).Run();
}

}  // namespace mogra
