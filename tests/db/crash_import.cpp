// A test-only importer for the crash tests: `mogra_crash_import DB INPUT STEP` imports INPUT (a
// file or folder) into DB with two workers, as `mogra import --jobs 2` does, and kills itself with
// SIGKILL when the import reaches STEP of its crash-safety protocol (ImportOptions::
// on_protocol_step: exr-written, renamed, before-commit, after-commit). Production `mogra` has no
// such hook. Exits 0 when the import completed (STEP never reached), 1 when it failed.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "db/import.h"
#include "db/library.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: mogra_crash_import DB INPUT STEP\n");
    return 2;
  }
  auto library = mogra::Library::Open(argv[1]);
  if (!library) {
    std::fprintf(stderr, "%s\n", library.error().message.c_str());
    return 1;
  }
  const std::string step = argv[3];
  mogra::ImportOptions options;
  options.inputs = {argv[2]};
  options.jobs = 2;
  options.on_protocol_step = [&step](const char* reached) {
    if (step == reached) std::raise(SIGKILL);
  };
  auto report = mogra::ImportFiles(*library, options);
  if (!report) {
    std::fprintf(stderr, "%s\n", report.error().message.c_str());
    return 1;
  }
  std::printf("imported %zu, failed %zu\n", report->imported, report->failed);
  return report->failed ? 1 : 0;
}
