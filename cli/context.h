// State shared by the mogra subcommands: global options, and the database they resolve to.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "core/result.h"
#include "db/library.h"

namespace mogra::cli {

struct Context {
  std::string db_option;     // --db; empty means $MOGRA_DB or ./motion.mogra
  std::function<int()> run;  // the chosen subcommand's body

  std::string who_option;    // --who; empty means $MOGRA_USER, $USER, then the login name
  std::string track_option;  // --track; empty means $MOGRA_TRACK, then the default track
  // The label track clip commands read and write (nullopt: the default track), from
  // track_option once the command line is parsed (ResolveTrack).
  std::optional<std::string> track;
  // Sets `track` from --track or $MOGRA_TRACK; kInvalidInput for a name that is not one word.
  Status ResolveTrack();

  std::string DatabasePath() const;
  Result<Library> OpenLibrary() const;
  // The author recorded in the annotation log.
  std::string Author() const;
};

// A take or clip named on the command line: "take:12" or "12" (likewise "clip:12"). Every command
// reads references through these, so each takes the same forms; anything else is a usage error
// naming what was expected.
Result<int64_t> TakeArg(const std::string& text);
Result<int64_t> ClipArg(const std::string& text);
// "usage: <message>": exit code 2.
Error UsageError(const std::string& message);

// Registers subcommand `name` of `parent` whose body needs the open database.
CLI::App* AddDatabaseCommand(CLI::App& parent, Context& context, const std::string& name,
                             const std::string& help, std::function<int(Library&)> body);

// The grammar used when --grammar is not given: grammars/basketball.mg in the working directory
// when it is there, else the one in the source tree mogra was built from.
std::string DefaultGrammarPath();
// That rule in words, for --help: "default: grammars/basketball.mg in the working directory when
// it is there, else <source tree>/grammars/basketball.mg".
std::string DefaultGrammarHelp();

// Each file registers its subcommands; the callback stores what to run in `context.run`.
void RegisterTakeCommands(CLI::App& app, Context& context);    // init, takes, info
void RegisterImportCommand(CLI::App& app, Context& context);   // import
void RegisterExportCommand(CLI::App& app, Context& context);   // export
void RegisterCheckCommand(CLI::App& app, Context& context);    // check
void RegisterMigrateCommand(CLI::App& app, Context& context);  // migrate
void RegisterClipCommands(CLI::App& app,
                          Context& context);  // clip, label, confirm, undo, query, stats, log
void RegisterEventCommands(CLI::App& app, Context& context);    // event add|list|edit|rm
void RegisterSegmentCommands(CLI::App& app, Context& context);  // segment, labels export
void RegisterRelateCommand(CLI::App& app, Context& context);    // relate
void RegisterGrammarCommands(CLI::App& app, Context& context);  // grammar check, validate, suggest
void RegisterDiagramCommands(CLI::App& app, Context& context);  // diagram check
void RegisterIndexCommands(CLI::App& app, Context& context);    // index, transitions
void RegisterSynthCommand(CLI::App& app, Context& context);     // synth
void RegisterAnnotateCommand(CLI::App& app, Context& context);  // annotate (web app)
void RegisterAgreementCommands(CLI::App& app, Context& context);  // agreement, tracks

}  // namespace mogra::cli
