// grammar check FILE; validate --grammar FILE (ACTIONS… | take:ID… | --all); suggest.
// Exit codes: 0 valid, 1 invalid, 2 usage or grammar error.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"
#include "db/take_actions.h"
#include "grammars/determinism.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "grammars/parse_tree.h"
#include "grammars/parse_tree_json.h"
#include "grammars/take_validation.h"

namespace mogra::cli {
namespace {

using nlohmann::json;

// A grammar file error is a usage error (exit 2), whatever its kind.
Result<Grammar> LoadGrammarForCli(const std::string& path) {
  auto grammar = LoadGrammar(path);
  if (!grammar.ok()) {
    std::fprintf(stderr, "mogra: error: %s\n", grammar.error().message.c_str());
  }
  return grammar;
}

Result<SymbolId> ResolveStart(const Grammar& grammar, const std::string& start) {
  return grammar.ResolveStart(start, "--start");
}

// Actions may come as separate arguments or as one quoted, space- or comma-separated string.
std::vector<std::string> SplitActions(const std::vector<std::string>& arguments) {
  std::vector<std::string> actions;
  for (std::string argument : arguments) {
    std::replace(argument.begin(), argument.end(), ',', ' ');
    std::istringstream in(argument);
    for (std::string word; in >> word;) actions.push_back(word);
  }
  return actions;
}

json SymbolsJson(const Grammar& grammar, const std::vector<SymbolId>& symbols) {
  json list = json::array();
  for (SymbolId s : symbols) list.push_back(grammar.symbol_name(s));
  return list;
}

std::string SymbolList(const Grammar& grammar, const std::vector<SymbolId>& symbols) {
  std::string text;
  for (SymbolId s : symbols) text += (text.empty() ? "" : " ") + grammar.symbol_name(s);
  return text;
}

// --- grammar check

json ConflictsJson(const Grammar& grammar, const std::vector<GrammarConflict>& conflicts) {
  json list = json::array();
  for (const GrammarConflict& c : conflicts) {
    json productions = json::array();
    for (uint32_t p : c.productions) productions.push_back(ProductionText(grammar, p));
    list.push_back(
        {{"productions", productions}, {"more_productions", c.more_productions}, {"text", c.text}});
  }
  return list;
}

int RunGrammarCheck(const std::string& path, bool json_output) {
  auto grammar = LoadGrammarForCli(path);
  if (!grammar.ok()) return kExitUsage;
  const Grammar& g = grammar.value();
  const DeterminismReport report = AnalyzeDeterminism(g);
  size_t rules = 0, ruled = 0, with_events = 0, with_relations = 0;
  for (SymbolId t = 0; t < g.terminal_count(); ++t) {
    const TerminalInfo& info = g.terminal_info(t);
    rules += info.rules.size();
    ruled += !info.rules.empty();
    with_events += !info.required_events.empty();
    with_relations += !info.required_relations.empty();
  }
  std::vector<SymbolId> starts(g.starts().begin(), g.starts().end());
  auto start_name = [&](SymbolId s) {
    return s == kNoSymbol ? std::string("any start") : g.symbol_name(s);
  };
  if (json_output) {
    json lr = json::array();
    for (const auto& r : report.lr1) {
      lr.push_back({{"start", start_name(r.start)},
                    {"lr1", r.skipped.empty() ? json(r.lr1) : json()},
                    {"skipped", r.skipped.empty() ? json() : json(r.skipped)},
                    {"states", r.states},
                    {"conflict_count", r.conflict_count},
                    {"conflicts", ConflictsJson(g, r.conflicts)}});
    }
    std::vector<SymbolId> terminals(g.terminal_count());
    for (SymbolId t = 0; t < g.terminal_count(); ++t) terminals[t] = t;
    std::printf("%s\n", json{{"file", path},
                             {"name", g.name()},
                             {"terminals", g.terminal_count()},
                             {"nonterminals", g.user_symbol_count() - g.terminal_count()},
                             {"productions", g.user_production_count()},
                             {"starts", SymbolsJson(g, starts)},
                             {"terminal_symbols", SymbolsJson(g, terminals)},
                             {"semantic_rules", rules},
                             {"ll1", report.ll1},
                             {"ll1_conflict_count", report.ll1_conflict_count},
                             {"ll1_conflicts", ConflictsJson(g, report.ll1_conflicts)},
                             {"lr1", lr},
                             {"problems", json::array()}}
                            .dump(2)
                            .c_str());
    return kExitOk;
  }
  std::printf("grammar %s (%s)\n", g.name().empty() ? "(unnamed)" : g.name().c_str(), path.c_str());
  std::printf("  %u terminals, %u nonterminals, %u productions; start symbols: %s\n",
              g.terminal_count(), g.user_symbol_count() - g.terminal_count(),
              g.user_production_count(), SymbolList(g, starts).c_str());
  std::printf(
      "  semantic rules: %zu on %zu terminals; clips must carry events for %zu and relations for "
      "%zu terminals\n",
      rules, ruled, with_events, with_relations);
  const auto print_conflicts = [](const std::vector<GrammarConflict>& conflicts, uint64_t count) {
    for (const GrammarConflict& c : conflicts) std::printf("  %s\n", c.text.c_str());
    if (count > conflicts.size())
      std::printf("  … and %llu more\n", static_cast<unsigned long long>(count - conflicts.size()));
  };
  std::printf("LL(1): %s\n",
              report.ll1
                  ? "yes"
                  : ("no, " + std::to_string(report.ll1_conflict_count) + " conflict(s)").c_str());
  print_conflicts(report.ll1_conflicts, report.ll1_conflict_count);
  for (const auto& r : report.lr1) {
    if (!r.skipped.empty()) {
      std::printf("LR(1) from %s: report skipped: %s; validation is unaffected\n",
                  start_name(r.start).c_str(), r.skipped.c_str());
      continue;
    }
    std::printf(
        "LR(1) from %s: %s (%u canonical LR(1) states)\n", start_name(r.start).c_str(),
        r.lr1 ? "yes" : ("no, " + std::to_string(r.conflict_count) + " conflict(s)").c_str(),
        r.states);
    print_conflicts(r.conflicts, r.conflict_count);
  }
  std::printf("problems: none\n");
  return kExitOk;
}

// --- validate and suggest on strings

int ValidateString(const Grammar& g, SymbolId start, const std::vector<std::string>& actions,
                   bool tree, bool json_output) {
  EarleyParser parser(g);
  const std::vector<SymbolId> ids = ActionIds(g, actions);
  ParseResult result = tree || json_output ? ParseWithTree(parser, ids, start) : ParseResult{};
  if (!result.valid && (tree || json_output))
    result.diagnostic = parser.Diagnose(ids, start, actions);
  if (!tree && !json_output) {
    result.diagnostic = parser.Diagnose(ids, start, actions);
    result.valid = result.diagnostic.valid;
  }
  const Diagnostic& d = result.diagnostic;
  if (json_output) {
    json out{{"valid", result.valid}, {"actions", actions}};
    if (result.valid) {
      out["trees"] = result.trees.saturated ? json("infinite or > 2^63") : json(result.trees.count);
      out["tree"] = ParseTreeJson(g, result.tree);
    } else {
      out["position"] = d.position;
      out["expected"] = SymbolsJson(g, d.expected);
      out["end_expected"] = d.end_expected;
      out["unknown_symbol"] = d.unknown_symbol;
      out["message"] = d.message;
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else if (result.valid) {
    std::printf("valid");
    if (tree) {
      std::printf(
          " (%s parse tree%s)\n%s",
          result.trees.saturated ? "infinitely many" : std::to_string(result.trees.count).c_str(),
          result.trees.count == 1 && !result.trees.saturated ? "" : "s; the first",
          FormatTree(g, result.tree).c_str());
    } else {
      std::printf("\n");
    }
  } else {
    std::printf("invalid: %s\n", d.message.c_str());
    if (d.position < actions.size()) {
      // Point at the offending action under the echoed string.
      std::string line, caret;
      for (size_t i = 0; i < actions.size(); ++i) {
        if (i) line += ' ';
        if (i == d.position)
          caret = std::string(line.size(), ' ') + std::string(actions[i].size(), '^');
        line += actions[i];
      }
      std::printf("  %s\n  %s\n", line.c_str(), caret.c_str());
    }
  }
  return result.valid ? kExitOk : kExitFailure;
}

int RunSuggest(const std::string& path, const std::string& start_name,
               const std::vector<std::string>& arguments, bool json_output) {
  auto grammar = LoadGrammarForCli(path);
  if (!grammar.ok()) return kExitUsage;
  auto start = ResolveStart(grammar.value(), start_name);
  if (!start.ok()) {
    ReportError(start.error());
    return kExitUsage;
  }
  const std::vector<std::string> actions = SplitActions(arguments);
  EarleyParser parser(grammar.value());
  const std::vector<SymbolId> ids = ActionIds(grammar.value(), actions);
  Suggestion s = parser.Suggest(ids, start.value());
  if (!s.prefix_valid) {
    Diagnostic d = parser.Diagnose(ids, start.value(), actions);
    if (json_output) {
      std::printf("%s\n",
                  json{{"prefix_valid", false}, {"position", s.failed_at}, {"message", d.message}}
                      .dump(2)
                      .c_str());
    } else {
      std::printf("invalid prefix: %s\n", d.message.c_str());
    }
    return kExitFailure;
  }
  if (json_output) {
    std::printf("%s\n", json{{"prefix_valid", true},
                             {"complete", s.complete},
                             {"next", SymbolsJson(grammar.value(), s.next)}}
                            .dump(2)
                            .c_str());
  } else {
    std::printf("next: %s\n",
                s.next.empty() ? "(none)" : SymbolList(grammar.value(), s.next).c_str());
    std::printf("complete: %s\n",
                s.complete ? "yes (the actions so far are already a valid string)" : "no");
  }
  return kExitOk;
}

// --- validate takes

int ValidateTakes(const Context& context, const Grammar& g, SymbolId start,
                  const std::vector<std::string>& refs, bool all, bool json_output) {
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  std::vector<TakeRecord> takes;
  if (all) {
    auto listed = library->ListTakes();
    if (!listed) return ReportError(listed.error());
    takes = std::move(listed.value());
  }
  for (const std::string& ref : refs) {
    auto id = ParseTakeRef(ref);
    if (!id) {
      std::fprintf(stderr, "mogra: error: expected take:<id>, found '%s'\n", ref.c_str());
      return kExitUsage;
    }
    auto take = library->GetTake(*id);
    if (!take) return ReportError(take.error());
    takes.push_back(std::move(take.value()));
  }
  ClipStore store(library.value(), context.Author(), context.track);
  EarleyParser parser(g);
  size_t valid = 0, invalid = 0, empty = 0;
  json results = json::array();
  for (const TakeRecord& take : takes) {
    auto clips = TakeActions(store, take.id);
    if (!clips) return ReportError(clips.error());
    if (clips->empty()) {
      ++empty;
      if (json_output) {
        results.push_back({{"take", "take:" + std::to_string(take.id)},
                           {"name", take.name},
                           {"status", "no-confirmed-clips"}});
      } else if (!all) {
        std::printf("take:%lld %s: no confirmed clips\n", static_cast<long long>(take.id),
                    take.name.c_str());
      }
      continue;
    }
    TakeValidation v = ValidateClips(parser, clips.value(), start);
    (v.valid() ? valid : invalid) += 1;
    if (json_output) {
      json requirements = json::array();
      for (const RequirementViolation& r : v.requirements) {
        requirements.push_back(
            {{"clip", "clip:" + std::to_string(clips.value()[r.clip_index].clip_id)},
             {"message", r.message}});
      }
      json entry{{"take", "take:" + std::to_string(take.id)},
                 {"name", take.name},
                 {"status", v.valid() ? "valid" : "invalid"},
                 {"clips", clips->size()},
                 {"parses", v.parses},
                 {"message", v.message},
                 {"requirements", requirements}};
      if (!v.parses && v.violating_clip < clips->size()) {
        const ActionClip& c = clips.value()[v.violating_clip];
        entry["violation"] = {{"clip", "clip:" + std::to_string(c.clip_id)},
                              {"first", c.first},
                              {"end", c.end},
                              {"position", v.violating_clip},
                              {"expected", SymbolsJson(g, v.diagnostic.expected)}};
      }
      results.push_back(entry);
      continue;
    }
    std::printf("take:%lld %s: %s, %zu clip(s)%s%s\n", static_cast<long long>(take.id),
                take.name.c_str(), v.valid() ? "valid" : "INVALID", clips->size(),
                v.valid() ? "" : ": ", v.valid() ? "" : v.message.c_str());
    for (size_t i = v.parses ? 1 : 0; i < v.requirements.size(); ++i)
      std::printf("  %s\n", v.requirements[i].message.c_str());
  }
  if (json_output) {
    std::printf("%s\n", json{{"grammar", g.file()},
                             {"valid", valid},
                             {"invalid", invalid},
                             {"without_confirmed_clips", empty},
                             {"takes", results}}
                            .dump(2)
                            .c_str());
  } else {
    std::printf("%zu take(s) valid, %zu invalid, %zu without confirmed clips\n", valid, invalid,
                empty);
  }
  return invalid == 0 ? kExitOk : kExitFailure;
}

// suggest's actions: as given, or the symbols of one take's confirmed clips in frame order.
Result<std::vector<std::string>> SuggestActions(const Context& context,
                                                const std::vector<std::string>& positional) {
  const auto is_take = [](const std::string& a) { return a.rfind("take:", 0) == 0; };
  if (std::none_of(positional.begin(), positional.end(), is_take)) return positional;
  if (positional.size() != 1) return UsageError("give actions or one take:<id>, not both");
  auto id = TakeArg(positional[0]);
  if (!id) return id.error();
  auto library = context.OpenLibrary();
  if (!library) return library.error();
  auto take = library->GetTake(*id);
  if (!take) return take.error();
  ClipStore store(*library, context.Author(), context.track);
  auto clips = TakeActions(store, *id);
  if (!clips) return clips.error();
  std::vector<std::string> actions;
  std::string line;
  for (const ActionClip& clip : *clips) {
    actions.push_back(clip.symbol);
    line += " " + clip.symbol;
  }
  std::printf("take:%lld %s:%s\n", static_cast<long long>(*id), take->name.c_str(),
              line.empty() ? " no confirmed clips" : line.c_str());
  return actions;
}

struct ValidateArgs {
  std::string grammar, start;
  std::vector<std::string> positional;
  bool all = false, tree = false, json = false;
};

int RunValidate(const Context& context, const ValidateArgs& args) {
  const bool takes_mode =
      args.all || std::any_of(args.positional.begin(), args.positional.end(),
                              [](const std::string& a) { return a.rfind("take:", 0) == 0; });
  auto grammar = LoadGrammarForCli(args.grammar);
  if (!grammar.ok()) return kExitUsage;
  auto start = ResolveStart(grammar.value(), args.start);
  if (!start.ok()) {
    ReportError(start.error());
    return kExitUsage;
  }
  if (takes_mode) {
    if (args.tree) {
      std::fprintf(stderr, "mogra: error: --tree applies to an action string, not to takes\n");
      return kExitUsage;
    }
    return ValidateTakes(context, grammar.value(), start.value(), args.positional, args.all,
                         args.json);
  }
  return ValidateString(grammar.value(), start.value(), SplitActions(args.positional), args.tree,
                        args.json);
}

}  // namespace

void RegisterGrammarCommands(CLI::App& app, Context& context) {
  auto* grammar = app.add_subcommand("grammar", "Motion grammar files (.mg)");
  grammar->require_subcommand(1);
  auto check_args = std::make_shared<std::pair<std::string, bool>>();
  auto* check = grammar->add_subcommand(
      "check", "Load a grammar: symbol and production counts, LL(1)/LR(1) report, problems");
  check->add_option("file", check_args->first, "Grammar file (.mg)")->required();
  check->add_flag("--json", check_args->second, "Print the report as JSON");
  check->callback([&context, check_args] {
    context.run = [check_args] { return RunGrammarCheck(check_args->first, check_args->second); };
  });

  auto args = std::make_shared<ValidateArgs>();
  auto* validate = app.add_subcommand("validate",
                                      "Validate an action string, or the confirmed clips of takes, "
                                      "against a grammar (exit 0 valid, 1 invalid)");
  validate->add_option("--grammar", args->grammar, "Grammar file (.mg)")->required();
  validate->add_option("--start", args->start,
                       "Start symbol (default: any of the grammar's start symbols)");
  validate->add_option("actions", args->positional,
                       "Actions (catch dribble shoot), or take:<id> references");
  validate->add_flag("--all", args->all, "Validate every take of the database (--db)");
  validate->add_flag("--tree", args->tree, "Print the parse tree of a valid action string");
  validate->add_flag("--json", args->json, "Print the result as JSON");
  validate->callback(
      [&context, args] { context.run = [&context, args] { return RunValidate(context, *args); }; });

  auto suggest_args = std::make_shared<ValidateArgs>();
  auto* suggest = app.add_subcommand(
      "suggest", "The valid next actions after a prefix, and whether it is already complete");
  suggest->add_option("--grammar", suggest_args->grammar, "Grammar file (.mg)")->required();
  suggest->add_option("--start", suggest_args->start, "Start symbol (default: any)");
  suggest->add_option(
      "actions", suggest_args->positional,
      "The actions so far (may be none), or one take:<id>: the symbols of its confirmed clips");
  suggest->add_flag("--json", suggest_args->json, "Print the result as JSON");
  suggest->callback([&context, suggest_args] {
    context.run = [&context, suggest_args] {
      auto actions = SuggestActions(context, suggest_args->positional);
      if (!actions) return ReportError(actions.error());
      return RunSuggest(suggest_args->grammar, suggest_args->start, *actions, suggest_args->json);
    };
  });
}

}  // namespace mogra::cli
