// mogra: the command-line front end. Argument parsing and output only; behaviour lives in the
// modules.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "cli/context.h"
#include "cli/output.h"
#include "cli/suggest.h"
#include "core/guarded_main.h"

namespace mogra::cli {
namespace {

constexpr const char* kTrackHelp =
    "Label track that clip commands read and write: an annotator's own (a second person labels "
    "the same takes without editing the first's clips), or 'default' (default: $MOGRA_TRACK, then "
    "the default track)";

// --db, --who and --track belong to the whole command line, as in git: `mogra takes --db x` and
// `mogra --db x label clip:5 run --who a1` both work. Every subcommand gets them, bound to the same
// settings, so its --help lists them too.
void AddGlobalOptions(CLI::App& app, Context& context) {
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    // A subcommand with an option of its own by that name keeps it.
    if (!command->get_option_no_throw("--db")) {
      command
          ->add_option("--db", context.db_option,
                       "Database directory (default: $MOGRA_DB or ./motion.mogra)")
          ->group("Global options");
    }
    if (!command->get_option_no_throw("--who")) {
      command
          ->add_option("--who", context.who_option,
                       "Author of edits, for the annotation log (default: $MOGRA_USER, $USER, the "
                       "login name)")
          ->group("Global options");
    }
    if (!command->get_option_no_throw("--track")) {
      command->add_option("--track", context.track_option, kTrackHelp)->group("Global options");
    }
    AddGlobalOptions(*command, context);
  }
}

// The names a typo is matched against include the aliases; a list for people does not.
std::vector<std::string> SubcommandNames(CLI::App& app, bool with_aliases = true) {
  std::vector<std::string> names;
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    names.push_back(command->get_name());
    if (!with_aliases) continue;
    for (const std::string& alias : command->get_aliases()) names.push_back(alias);
  }
  return names;
}

std::vector<std::string> OptionNames(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  return names;
}

// The innermost subcommand that the parser entered: where an unexpected word was met.
CLI::App* Innermost(CLI::App& app) {
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    if (command->parsed()) return Innermost(*command);
  }
  return &app;
}

// "mogra clip add": the words that name a (sub)command.
std::string CommandPath(const CLI::App* where) {
  std::vector<const CLI::App*> chain;
  for (const CLI::App* command = where; command; command = command->get_parent()) {
    chain.push_back(command);
  }
  std::string path;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    if (!path.empty()) path += ' ';
    path += (*it)->get_name();
  }
  return path;
}

// A parse error in the same form as every other error: what, and where its --help is.
int ReportParseError(CLI::App& app, const CLI::ParseError& error) {
  const std::string path = CommandPath(Innermost(app));
  std::fprintf(stderr, "mogra: error: %s (%s --help)\n", error.what(), path.c_str());
  return kExitUsage;
}

// Bare `mogra`: every command, from what is registered (so nothing can be left out).
int ListCommands(CLI::App& app) {
  std::fprintf(stderr, "mogra: error: a command is required. The commands:\n");
  size_t width = 0;
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    width = std::max(width, command->get_name().size());
  }
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    std::fprintf(stderr, "  %-*s  %s\n", static_cast<int>(width), command->get_name().c_str(),
                 command->get_description().c_str());
  }
  std::fprintf(stderr, "mogra COMMAND --help shows a command's options.\n");
  return kExitUsage;
}

// "The following argument was not expected: tkaes" → which word, and what was probably meant.
int ReportUnexpected(CLI::App& app, const CLI::ParseError& error) {
  CLI::App* where = Innermost(app);
  const std::vector<std::string> extras = where->remaining(false);
  const std::string word = extras.empty() ? std::string() : extras.front();
  const bool option = !word.empty() && word.front() == '-';
  const std::vector<std::string> known = option ? OptionNames(*where) : SubcommandNames(*where);
  const std::string path = CommandPath(where);
  if (auto guess = word.empty() ? std::nullopt : Nearest(word.substr(0, word.find('=')), known)) {
    std::fprintf(stderr, "mogra: error: %s '%s' is not known to %s: did you mean %s? (%s --help)\n",
                 option                               ? "option"
                 : where->get_subcommands({}).empty() ? "argument"
                                                      : "command",
                 word.c_str(), path.c_str(), guess->c_str(), path.c_str());
    return kExitUsage;
  }
  if (!word.empty() && !option && where == &app) {
    std::fprintf(
        stderr, "mogra: error: unknown command '%s' (mogra with no arguments lists the commands)\n",
        word.c_str());
    return kExitUsage;
  }
  return ReportParseError(app, error);
}

int Main(int argc, char** argv) {
  CLI::App app{
      "mogra: motion-capture database, annotation and synthesis (Motion Grammars, EG 2016)",
      "mogra"};
  app.set_version_flag("--version", "mogra 0.1.0");
  app.require_subcommand(0, 1);
  Context context;
  app.add_option("--db", context.db_option,
                 "Database directory (default: $MOGRA_DB or ./motion.mogra)")
      ->group("Global options");
  app.add_option(
         "--who", context.who_option,
         "Author of edits, for the annotation log (default: $MOGRA_USER, $USER, the login name)")
      ->group("Global options");
  app.add_option("--track", context.track_option, kTrackHelp)->group("Global options");
  RegisterTakeCommands(app, context);
  RegisterAgreementCommands(app, context);
  RegisterImportCommand(app, context);
  RegisterExportCommand(app, context);
  RegisterCheckCommand(app, context);
  RegisterMigrateCommand(app, context);
  RegisterClipCommands(app, context);
  RegisterEventCommands(app, context);
  RegisterSegmentCommands(app, context);
  RegisterRelateCommand(app, context);
  RegisterIndexCommands(app, context);
  RegisterGrammarCommands(app, context);
  RegisterSynthCommand(app, context);
  RegisterDiagramCommands(app, context);
  RegisterAnnotateCommand(app, context);
  AddGlobalOptions(app, context);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    return ReportUnexpected(app, e);
  } catch (const CLI::RequiredError& e) {
    // `mogra clip shwo clip:1`: the missing subcommand is the word that was not understood.
    CLI::App* where = Innermost(app);
    if (!where->remaining(false).empty()) return ReportUnexpected(app, e);
    const auto parsed = [](CLI::App* command) { return command->parsed(); };
    if (where != &app && !where->get_subcommands({}).empty() &&
        where->get_subcommands(parsed).empty()) {
      std::string names;
      for (const std::string& name : SubcommandNames(*where, false)) {
        if (!names.empty()) names += ", ";
        names += name;
      }
      const std::string path = CommandPath(where);
      std::fprintf(stderr, "mogra: error: %s needs one of: %s (%s --help)\n", path.c_str(),
                   names.c_str(), path.c_str());
      return kExitUsage;
    }
    return ReportParseError(app, e);
  } catch (const CLI::ParseError& e) {
    return ReportParseError(app, e);
  }
  if (!context.run) return ListCommands(app);
  if (Status track = context.ResolveTrack(); !track) {
    std::fprintf(stderr, "mogra: error: --track: %s\n", track.error().message.c_str());
    return kExitUsage;
  }
  return context.run();
}

}  // namespace
}  // namespace mogra::cli

int main(int argc, char** argv) {
  return mogra::GuardedMain("mogra", argc, argv, mogra::cli::Main);
}
