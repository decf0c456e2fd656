// diagram check FILE [--grammar FILE] [--json]: what a tactics diagram derives (role strings,
// auxiliary rules, synchs, the ball holder), or why it is infeasible.
// Exit codes: 0 feasible, 1 infeasible (the reason on stdout), 2 usage, unreadable or malformed
// diagram, grammar error (on stderr).
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "grammars/mg_reader.h"
#include "synth/diagram.h"

namespace mogra::cli {
namespace {

using nlohmann::ordered_json;

struct DiagramArgs {
  std::string file;
  std::string grammar = DefaultGrammarPath();
  bool json = false;
};

std::string Point(glm::vec2 p) {
  return "(" + FormatFixed(p.x, 2) + ", " + FormatFixed(p.y, 2) + ")";
}

ordered_json PointJson(glm::vec2 p) {
  return ordered_json::array({p.x, p.y});
}

double Degrees(float radians) {
  return radians * 180.0 / std::numbers::pi;
}

const char* KindName(ActionConstraint::Kind kind) {
  switch (kind) {
    case ActionConstraint::Kind::kPosition:
      return "pos";
    case ActionConstraint::Kind::kDirection:
      return "dir";
    case ActionConstraint::Kind::kDistance:
      return "dist";
    case ActionConstraint::Kind::kLine:
      return "line";
  }
  return "?";
}

std::string Action(const CharacterProblem& ch, uint32_t index) {
  const std::string symbol = index < ch.role.size() ? ch.role[index] : "?";
  return symbol + "[" + std::to_string(index) + "]";
}

std::string ConstraintText(const SynthesisProblem& problem, const ActionConstraint& a) {
  const std::string target = a.target != kNoCharacter && a.target < problem.characters.size()
                                 ? problem.characters[a.target].id
                                 : Point(a.point);
  switch (a.kind) {
    case ActionConstraint::Kind::kPosition:
      return "pos " + Point(a.point) + (a.at_start ? " at the start" : " at the end");
    case ActionConstraint::Kind::kDirection:
      return "dir " + (a.target == kNoCharacter && a.point == problem.rim ? "rim " + Point(a.point)
                                                                          : target);
    case ActionConstraint::Kind::kDistance:
      return "dist " + target + " in [" + FormatFixed(a.near_m, 2) + ", " +
             FormatFixed(a.far_m, 2) + "] m";
    case ActionConstraint::Kind::kLine:
      return "line " + Point(a.line_a) + " to " + target;
  }
  return "?";
}

std::string SynchText(const SynthesisProblem& problem, const SynchConstraint& s) {
  const CharacterProblem& a = problem.characters[s.character_a];
  const CharacterProblem& b = problem.characters[s.character_b];
  return a.id + " " + Action(a, s.role_index_a) + " " +
         (s.event_a.empty() ? std::string("end") : s.event_a) + " → " + b.id + " " +
         Action(b, s.role_index_b) + " " + (s.event_b.empty() ? std::string("start") : s.event_b) +
         ": " +
         (s.flight_time ? std::string("ball flight time") : FormatFixed(s.offset_s, 2) + " s");
}

std::string Words(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : " ") + w;
  return text;
}

int RunDiagramCheck(const DiagramArgs& args) {
  auto diagram = ReadDiagram(args.file);
  if (!diagram.ok()) return ReportError(diagram.error()), kExitUsage;
  auto grammar = LoadGrammar(args.grammar);
  if (!grammar.ok()) return ReportError(grammar.error()), kExitUsage;
  const Diagram& d = diagram.value();
  auto problem = CompileDiagram(d, grammar.value());
  if (!problem.ok()) {
    if (args.json) {
      std::printf("%s\n", ordered_json{{"file", args.file},
                                       {"name", d.name},
                                       {"feasible", false},
                                       {"reason", problem.error().message}}
                              .dump(2)
                              .c_str());
    } else {
      std::printf("%s: infeasible: %s\n", args.file.c_str(), problem.error().message.c_str());
    }
    return kExitFailure;
  }
  const SynthesisProblem& p = problem.value();
  auto checker = RoleChecker::Create(grammar.value());
  if (!checker.ok()) return ReportError(checker.error());
  std::string holder = "nobody";
  for (const CharacterProblem& ch : p.characters)
    if (ch.has_ball) holder = ch.id;

  if (args.json) {
    ordered_json players = ordered_json::array();
    for (const CharacterProblem& ch : p.characters) {
      ordered_json constraints = ordered_json::array();
      for (const ActionConstraint& a : ch.constraints) {
        ordered_json c{{"kind", KindName(a.kind)},
                       {"role_index", a.role_index},
                       {"action", a.role_index < ch.role.size() ? ch.role[a.role_index] : "?"}};
        if (a.kind == ActionConstraint::Kind::kPosition) c["at_start"] = a.at_start;
        if (a.target != kNoCharacter) {
          c["target"] = p.characters[a.target].id;
        } else {
          c["point"] = PointJson(a.point);
        }
        c["text"] = ConstraintText(p, a);
        c["source"] = a.source;
        constraints.push_back(c);
      }
      ordered_json entry{{"id", ch.id},
                         {"team", ch.team},
                         {"start_symbol", ch.start_symbol},
                         {"start", PointJson(ch.start_position)},
                         {"heading_deg", Degrees(ch.start_heading)},
                         {"has_ball", ch.has_ball}};
      if (ch.marks != kNoCharacter) entry["marks"] = p.characters[ch.marks].id;
      entry["role"] = ch.role;
      entry["example"] = checker->Verify(ch.role, ch.start_symbol).example;
      entry["constraints"] = constraints;
      players.push_back(entry);
    }
    ordered_json synchs = ordered_json::array();
    for (const SynchConstraint& s : p.synchs) {
      synchs.push_back({{"a", p.characters[s.character_a].id},
                        {"role_index_a", s.role_index_a},
                        {"event_a", s.event_a},
                        {"b", p.characters[s.character_b].id},
                        {"role_index_b", s.role_index_b},
                        {"event_b", s.event_b},
                        {"flight_time", s.flight_time},
                        {"offset_s", s.offset_s},
                        {"text", SynchText(p, s)},
                        {"source", s.source}});
    }
    std::printf("%s\n", ordered_json{{"file", args.file},
                                     {"name", d.name},
                                     {"feasible", true},
                                     {"grammar", args.grammar},
                                     {"rim", PointJson(p.rim)},
                                     {"ball_holder", holder},
                                     {"players", players},
                                     {"synchs", synchs}}
                            .dump(2)
                            .c_str());
    return kExitOk;
  }

  std::printf("diagram '%s' (%s): feasible\n", p.name.c_str(), args.file.c_str());
  std::printf("rim %s; %zu players, %zu elements; the ball starts with %s; grammar %s\n",
              Point(p.rim).c_str(), p.characters.size(), d.elements.size(), holder.c_str(),
              args.grammar.c_str());
  for (const CharacterProblem& ch : p.characters) {
    std::printf("\n%s  %s  start %s  heading %s°%s%s\n", ch.id.c_str(), ch.team.c_str(),
                Point(ch.start_position).c_str(), FormatFixed(Degrees(ch.start_heading), 1).c_str(),
                ch.has_ball ? "  has the ball" : "",
                ch.marks != kNoCharacter ? ("  marks " + p.characters[ch.marks].id).c_str() : "");
    std::printf("  role (%s): %s\n", ch.start_symbol.c_str(), Words(ch.role).c_str());
    const RoleChecker::Check check = checker->Verify(ch.role, ch.start_symbol);
    if (!check.example.empty()) std::printf("  e.g.: %s\n", Words(check.example).c_str());
    for (const ActionConstraint& a : ch.constraints) {
      std::printf("  %s: %s   (%s)\n", Action(ch, a.role_index).c_str(),
                  ConstraintText(p, a).c_str(), a.source.c_str());
    }
  }
  std::printf("\nsynchs:%s\n", p.synchs.empty() ? " none" : "");
  for (const SynchConstraint& s : p.synchs)
    std::printf("  %s   (%s)\n", SynchText(p, s).c_str(), s.source.c_str());
  return kExitOk;
}

}  // namespace

void RegisterDiagramCommands(CLI::App& app, Context& context) {
  auto* diagram = app.add_subcommand("diagram", "Basketball tactics diagrams (JSON)");
  diagram->require_subcommand(1);
  auto args = std::make_shared<DiagramArgs>();
  auto* check = diagram->add_subcommand(
      "check",
      "Derive each player's role string, the auxiliary rules and synchs, and the ball holder; "
      "reject an infeasible diagram with its reason (exit 0 feasible, 1 infeasible)");
  check->add_option("file", args->file, "Diagram file (.json)")->required();
  check->add_option("--grammar", args->grammar, "Grammar file (.mg; " + DefaultGrammarHelp() + ")");
  check->add_flag("--json", args->json, "Print the result as JSON");
  check->callback([&context, args] { context.run = [args] { return RunDiagramCheck(*args); }; });
}

}  // namespace mogra::cli
