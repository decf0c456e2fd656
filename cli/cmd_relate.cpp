// relate clip:A clip:B KIND: a reciprocal relation with Δt and the partner's relative pose.
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"
#include "db/relate.h"

namespace mogra::cli {
namespace {

struct RelateArgs {
  std::string clip_a, clip_b, kind;
  int64_t frame_a = -1, frame_b = -1;
};

int RunRelate(Library& library, const Context& context, const RelateArgs& args) {
  auto a = ClipArg(args.clip_a);
  if (!a) return ReportError(a.error());
  auto b = ClipArg(args.clip_b);
  if (!b) return ReportError(b.error());
  ClipStore store(library, context.Author(), context.track);
  RelateRequest request{*a, *b, args.kind, std::nullopt, std::nullopt};
  if (args.frame_a >= 0) request.frame_a = static_cast<uint32_t>(args.frame_a);
  if (args.frame_b >= 0) request.frame_b = static_cast<uint32_t>(args.frame_b);
  auto stored = RelateClips(store, request);
  if (!stored) return ReportError(stored.error());
  std::printf("%s\n", FormatRelation(*stored).c_str());
  return kExitOk;
}

}  // namespace

void RegisterRelateCommand(CLI::App& app, Context& context) {
  auto args = std::make_shared<RelateArgs>();
  auto* relate =
      app.add_subcommand("relate",
                         "Link two clips (pass->catch, shoot->block, screen->push, …), "
                         "storing the time between their events and B's pose relative to A");
  relate->add_option("a", args->clip_a, "clip:<id> (the passer, shooter, screener)")->required();
  relate->add_option("b", args->clip_b, "clip:<id> (the partner)")->required();
  relate->add_option("kind", args->kind, "Relation kind, e.g. pass->catch")->required();
  relate->add_option(
      "--frame-a", args->frame_a,
      "Take frame of A's event (default: A's first event that is not a foot contact or lift, "
      "such as release or catch, else A's first frame)");
  relate->add_option(
      "--frame-b", args->frame_b,
      "Take frame of B's event (default: B's first event that is not a foot contact or lift, "
      "else B's first frame)");
  relate->callback([&context, args] {
    context.run = [&context, args] {
      auto library = context.OpenLibrary();
      if (!library) return ReportError(library.error());
      return RunRelate(*library, context, *args);
    };
  });
}

}  // namespace mogra::cli
