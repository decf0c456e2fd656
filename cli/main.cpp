// mogra: the command-line front end. Argument parsing and output only; behaviour lives in the
// modules.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>

#include "cli/context.h"
#include "cli/output.h"

namespace mogra::cli {

std::string Context::DatabasePath() const {
  if (!db_option.empty()) return db_option;
  if (const char* env = std::getenv("MOGRA_DB"); env && *env) return env;
  return "motion.mogra";
}

std::string DefaultGrammarPath() {
  const std::string local = "grammars/basketball.mg";
  if (std::FILE* f = std::fopen(local.c_str(), "rb")) {
    std::fclose(f);
    return local;
  }
  return std::string(MOGRA_SOURCE_DIR) + "/" + local;
}

Result<Library> Context::OpenLibrary() const {
  return Library::Open(DatabasePath());
}

std::string Context::Author() const {
  if (!who_option.empty()) return who_option;
  for (const char* name : {"MOGRA_USER", "USER"}) {
    if (const char* env = std::getenv(name); env && *env) return env;
  }
  return "unknown";
}

}  // namespace mogra::cli

int main(int argc, char** argv) {
  using namespace mogra::cli;
  // Import allocates and frees file-sized buffers per take. glibc would hand each one back to the
  // kernel (mmap/munmap) and fault it in again; keeping them in the heap saves ~15% of the time.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{
      "mogra: motion-capture database, annotation and synthesis (Motion Grammars, EG 2016)",
      "mogra"};
  app.set_version_flag("--version", "mogra 0.1.0");
  app.require_subcommand(0, 1);
  Context context;
  app.add_option("--db", context.db_option,
                 "Database directory (default: $MOGRA_DB or ./motion.mogra)");
  app.add_option("--who", context.who_option,
                 "Author of edits, for the annotation log (default: $MOGRA_USER or $USER)");
  RegisterTakeCommands(app, context);
  RegisterImportCommand(app, context);
  RegisterExportCommand(app, context);
  RegisterCheckCommand(app, context);
  RegisterClipCommands(app, context);
  RegisterSegmentCommands(app, context);
  RegisterRelateCommand(app, context);
  RegisterIndexCommands(app, context);
  RegisterGrammarCommands(app, context);
  RegisterSynthCommand(app, context);
  RegisterDiagramCommands(app, context);
  RegisterAnnotateCommand(app, context);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  if (!context.run) {
    std::fprintf(stderr,
                 "mogra: error: a command is required: init, import, takes, info, export, check, "
                 "segment, labels, clip, label, confirm, undo, query, stats, log, event, relate, "
                 "index, transitions, "
                 "grammar, validate, suggest, diagram, synth (mogra --help)\n");
    return kExitUsage;
  }
  return context.run();
}
