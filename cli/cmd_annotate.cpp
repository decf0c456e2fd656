// annotate: serve the annotator web app and its JSON API over one database (annotate/server).
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "annotate/server/server.h"
#include "cli/context.h"
#include "cli/output.h"

namespace mogra::cli {
namespace {

struct AnnotateArgs {
  int port = 8080;
  std::string bind = "127.0.0.1";
  std::string token;
  std::optional<std::string> grammar;  // "" (given empty): no grammar
  std::string board_grammar;           // the tactics board's; default grammars/basketball.mg
  size_t max_body = 1 << 20;
};

bool IsLoopback(const std::string& address) {
  return address == "127.0.0.1" || address == "localhost" || address == "::1" ||
         address.rfind("127.", 0) == 0;
}

int RunAnnotate(const Context& context, const AnnotateArgs& args) {
  if (!IsLoopback(args.bind)) {
    if (args.token.empty()) {
      return ReportError(
          MakeError(ErrorCode::kInvalidInput,
                    "usage: --bind " + args.bind +
                        " opens the annotator to the network; give --token "
                        "SECRET too (clients send Authorization: Bearer SECRET or ?token=SECRET)"));
    }
    std::fprintf(
        stderr,
        "warning: listening on %s: anyone who can reach this machine and knows the token can edit "
        "the database\n",
        args.bind.c_str());
  }
  if (args.token.size() > 0 && args.token.size() < 8) {
    return ReportError(
        MakeError(ErrorCode::kInvalidInput, "usage: --token must be at least 8 characters"));
  }
  AnnotateOptions options;
  options.db_path = context.DatabasePath();
  options.grammar_path = args.grammar ? *args.grammar : DefaultGrammarPath();
  options.board_grammar_path =
      args.board_grammar.empty() ? DefaultGrammarPath() : args.board_grammar;
  options.bind = args.bind;
  options.port = args.port;
  options.token = args.token;
  options.who = context.Author();
  options.track = context.track;
  options.max_body_bytes = args.max_body;

  // SIGINT/SIGTERM go to one thread that stops the server: requests in flight finish, and every
  // edit already answered is a committed SQLite transaction.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = AnnotateServer::Create(options);
  if (!server) return ReportError(server.error());
  AnnotateServer* raw = server->get();
  std::thread watcher([raw, signals] {
    int signal = 0;
    sigwait(&signals, &signal);
    std::fprintf(stderr, "annotate: %s, stopping\n", signal == SIGINT ? "SIGINT" : "SIGTERM");
    raw->Stop();
  });
  std::string url = "http://" + (args.bind == "0.0.0.0" ? std::string("127.0.0.1") : args.bind) +
                    ":" + std::to_string(raw->port()) + "/";
  if (!args.token.empty()) url += "?token=" + args.token;
  std::printf(
      "annotate: serving %s on %s (%s)\n", options.db_path.c_str(), url.c_str(),
      options.grammar_path.empty() ? "no grammar" : ("grammar " + options.grammar_path).c_str());
  std::string board_url = url.substr(0, url.find('?')) + "board.html";
  if (!args.token.empty()) board_url += "?token=" + args.token;
  std::printf("annotate: the tactics board is %s (grammar %s)\n", board_url.c_str(),
              options.board_grammar_path.c_str());
  if (auto outside = raw->SymbolsOutsideGrammar(); !outside.empty()) {
    std::string names;
    for (size_t i = 0; i < outside.size() && i < 6; ++i) names += (i ? ", " : "") + outside[i];
    if (outside.size() > 6) names += ", ...";
    std::printf(
        "annotate: %zu symbol(s) of the database are not terminals of the grammar (%s): the page "
        "offers them marked as outside it, and confirmed clips with them are violations\n",
        outside.size(), names.c_str());
  }
  std::fflush(stdout);
  raw->Run();
  watcher.join();
  std::printf("annotate: stopped\n");
  return kExitOk;
}

}  // namespace

void RegisterAnnotateCommand(CLI::App& app, Context& context) {
  auto args = std::make_shared<AnnotateArgs>();
  auto* cmd = app.add_subcommand(
      "annotate", "Serve the annotator web app (label takes in a browser) and its JSON API");
  cmd->add_option("--port", args->port, "TCP port (0: any free port; printed at start)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--bind", args->bind, "Address to listen on; anything but loopback needs --token")
      ->capture_default_str();
  cmd->add_option("--token", args->token,
                  "Secret every API request must carry (Bearer header or ?token=)");
  cmd->add_option("--grammar", args->grammar,
                  "Grammar for terminals, validation and suggestions (" + DefaultGrammarHelp() +
                      "; grammars/locomotion.mg suits locomotion takes; \"\" for none: any "
                      "symbol, no validation)");
  cmd->add_option("--board-grammar", args->board_grammar,
                  "Grammar the tactics board's plays compile and synthesise against, as `mogra "
                  "synth --grammar` (" +
                      DefaultGrammarHelp() + ")");
  cmd->add_option("--max-body", args->max_body, "Largest request body accepted, bytes")
      ->capture_default_str();
  cmd->callback(
      [&context, args] { context.run = [&context, args] { return RunAnnotate(context, *args); }; });
}

}  // namespace mogra::cli
