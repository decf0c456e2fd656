// State shared by the mogra subcommands: global options, and the database they resolve to.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "core/result.h"
#include "db/library.h"

namespace mogra::cli {

struct Context {
  std::string db_option;  // --db; empty means $MOGRA_DB or ./motion.mogra
  std::function<int()> run;  // the chosen subcommand's body

  std::string who_option;  // --who; empty means $MOGRA_USER, $USER, then "unknown"

  std::string DatabasePath() const;
  Result<Library> OpenLibrary() const;
  // The author recorded in the annotation log.
  std::string Author() const;
};

// The grammar used when --grammar is not given: grammars/basketball.mg in the working directory
// when it is there, else the one in the source tree mogra was built from.
std::string DefaultGrammarPath();

// Each file registers its subcommands; the callback stores what to run in `context.run`.
void RegisterTakeCommands(CLI::App& app, Context& context);    // init, takes, info
void RegisterImportCommand(CLI::App& app, Context& context);   // import
void RegisterExportCommand(CLI::App& app, Context& context);   // export
void RegisterCheckCommand(CLI::App& app, Context& context);    // check
void RegisterClipCommands(CLI::App& app, Context& context);
void RegisterSegmentCommands(CLI::App& app, Context& context);  // segment, labels export
void RegisterRelateCommand(CLI::App& app, Context& context);    // relate    // clip, label, confirm, undo, query, stats, log, event
void RegisterGrammarCommands(CLI::App& app, Context& context);  // grammar check, validate, suggest
void RegisterDiagramCommands(CLI::App& app, Context& context);  // diagram check
void RegisterIndexCommands(CLI::App& app, Context& context);
void RegisterSynthCommand(CLI::App& app, Context& context);  // synth    // index, transitions
void RegisterAnnotateCommand(CLI::App& app, Context& context);  // annotate (web app)

}  // namespace mogra::cli
