// relate clip:A clip:B KIND: a reciprocal relation with Δt and the partner's relative pose.
#include <cmath>
#include <cstdio>
#include <memory>

#include "annotate/partner_pose.h"
#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"

namespace mogra::cli {
namespace {

struct RelateArgs {
  std::string clip_a, clip_b, kind;
  int64_t frame_a = -1, frame_b = -1;
};

// The frame of a clip's event: the one given, else the clip's first event, else its first frame.
// A bad --frame is a usage error of this command.
Result<std::pair<uint32_t, std::optional<int64_t>>> EventFrame(ClipStore& store, const Clip& clip,
                                                               int64_t given) {
  auto frame = RelationEventFrame(store, clip, given);
  if (!frame.ok() && frame.error().code == ErrorCode::kInvalidInput) {
    return MakeError(ErrorCode::kInvalidInput, "usage: " + frame.error().message);
  }
  return frame;
}

int RunRelate(Library& library, const Context& context, const RelateArgs& args) {
  const auto a_id = ParseClipRef(args.clip_a), b_id = ParseClipRef(args.clip_b);
  if (!a_id || !b_id)
    return ReportError(MakeError(ErrorCode::kInvalidInput, "usage: expected clip:<id> clip:<id>"));
  ClipStore store(library, context.Author());
  auto a = store.Get(*a_id);
  auto b = store.Get(*b_id);
  if (!a) return ReportError(a.error());
  if (!b) return ReportError(b.error());
  auto event_a = EventFrame(store, *a, args.frame_a);
  auto event_b = EventFrame(store, *b, args.frame_b);
  if (!event_a) return ReportError(event_a.error());
  if (!event_b) return ReportError(event_b.error());
  auto take_a = library.LoadTake(a->take_id);
  auto take_b = library.LoadTake(b->take_id);
  if (!take_a) return ReportError(take_a.error());
  if (!take_b) return ReportError(take_b.error());
  auto pose = ComputePartnerPose(*take_a, event_a->first, *take_b, event_b->first);
  if (!pose) return ReportError(pose.error());
  Relation relation;
  relation.kind = args.kind;
  relation.clip_a = a->id;
  relation.clip_b = b->id;
  relation.event_a = event_a->second;
  relation.event_b = event_b->second;
  relation.dt = pose->dt;
  relation.rel_x = pose->x;
  relation.rel_z = pose->z;
  relation.rel_heading = pose->heading;
  auto stored = store.AddRelation(relation);
  if (!stored) return ReportError(stored.error());
  std::printf(
      "relation:%lld %s clip:%lld (frame %u) -> clip:%lld (frame %u): dt %.3f s, partner at x %.3f "
      "m "
      "(left), z %.3f m (ahead), heading %.1f deg\n",
      static_cast<long long>(stored->id), args.kind.c_str(), static_cast<long long>(a->id),
      event_a->first, static_cast<long long>(b->id), event_b->first, pose->dt, pose->x, pose->z,
      pose->heading * 180.0 / M_PI);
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
  relate->add_option("--frame-a", args->frame_a,
                     "A's event frame (default: A's first event, else its first frame)");
  relate->add_option("--frame-b", args->frame_b,
                     "B's event frame (default: B's first event, else its first frame)");
  relate->callback([&context, args] {
    context.run = [&context, args] {
      auto library = context.OpenLibrary();
      if (!library) return ReportError(library.error());
      return RunRelate(*library, context, *args);
    };
  });
}

}  // namespace mogra::cli
