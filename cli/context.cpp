#include "cli/context.h"

#include <cstdio>
#include <cstdlib>

#include "cli/output.h"
#include "db/annotation_log.h"
#include "db/clips.h"

namespace mogra::cli {

std::string Context::DatabasePath() const {
  if (!db_option.empty()) return db_option;
  if (const char* env = std::getenv("MOGRA_DB"); env && *env) return env;
  return "motion.mogra";
}

std::string DefaultGrammarPath() {
  constexpr const char* kLocal = "grammars/basketball.mg";
  if (std::FILE* f = std::fopen(kLocal, "rb")) {
    std::fclose(f);
    return kLocal;
  }
  return std::string(MOGRA_SOURCE_DIR) + "/" + kLocal;
}

std::string DefaultGrammarHelp() {
  return "default: grammars/basketball.mg in the working directory when it is there, else the copy "
         "in the "
         "source tree this mogra was built from, " +
         std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg";
}

Result<Library> Context::OpenLibrary() const {
  return Library::Open(DatabasePath());
}

Status Context::ResolveTrack() {
  std::string name = track_option;
  if (name.empty()) {
    if (const char* env = std::getenv("MOGRA_TRACK")) name = env;
  }
  auto parsed = ParseTrack(name);
  if (!parsed) return parsed.error();
  track = *parsed;
  return Status::Ok();
}

std::string Context::Author() const {
  return who_option.empty() ? DefaultAuthor() : who_option;
}

Result<int64_t> TakeArg(const std::string& text) {
  if (auto id = ParseTakeRef(text)) return *id;
  return UsageError("expected take:<id> (or the take's number), found '" + text + "'");
}

Result<int64_t> ClipArg(const std::string& text) {
  if (auto id = ParseClipRef(text)) return *id;
  return UsageError("expected clip:<id> (or the clip's number), found '" + text + "'");
}

Error UsageError(const std::string& message) {
  return MakeError(ErrorCode::kInvalidInput, "usage: " + message);
}

CLI::App* AddDatabaseCommand(CLI::App& parent, Context& context, const std::string& name,
                             const std::string& help, std::function<int(Library&)> body) {
  auto* command = parent.add_subcommand(name, help);
  command->callback([&context, body = std::move(body)] {
    context.run = [&context, body] {
      auto library = context.OpenLibrary();
      if (!library) return ReportError(library.error());
      return body(*library);
    };
  });
  return command;
}

}  // namespace mogra::cli
