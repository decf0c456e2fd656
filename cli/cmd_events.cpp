// event add|list|edit|rm: keyframe events (release, catch, contact_left, …) at take frames.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"
#include "db/records_json.h"

namespace mogra::cli {
namespace {

struct EventArgs {
  std::string take, event, kind, new_kind;
  uint32_t frame = 0;
  int64_t new_frame = -1, expect_version = 0;
  bool json = false;
};

Result<int64_t> EventArg(const std::string& text) {
  std::string_view digits = text;
  if (digits.rfind("event:", 0) == 0) digits.remove_prefix(6);
  if (auto id = ParseClipRef(std::string(digits))) return *id;  // same digits rule as clip:N
  return UsageError("expected event:<id> (or the event's number), found '" + text + "'");
}

std::optional<int64_t> Expected(const EventArgs& args) {
  return args.expect_version > 0 ? std::optional<int64_t>(args.expect_version) : std::nullopt;
}

std::string Describe(const Event& event) {
  return "event:" + std::to_string(event.id) + " " + event.kind +
         " at take:" + std::to_string(event.take_id) + " frame " + std::to_string(event.frame) +
         " (version " + std::to_string(event.row_version) + ")";
}

int RunAdd(Library& library, const Context& context, const EventArgs& args) {
  auto take = TakeArg(args.take);
  if (!take) return ReportError(take.error());
  auto event =
      ClipStore(library, context.Author()).AddEvent(*take, args.frame, args.kind, "manual");
  if (!event) return ReportError(event.error());
  std::printf("added %s\n", Describe(*event).c_str());
  return kExitOk;
}

int RunList(Library& library, const Context& context, const EventArgs& args) {
  EventQuery query;
  if (!args.take.empty()) {
    auto take = TakeArg(args.take);
    if (!take) return ReportError(take.error());
    if (auto record = library.GetTake(*take); !record) return ReportError(record.error());
    query.take_id = *take;
  }
  if (!args.kind.empty()) query.kind = args.kind;
  auto events = ClipStore(library, context.Author()).FindEvents(query);
  if (!events) return ReportError(events.error());
  if (args.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const Event& e : *events) out.push_back(EventJson(e));
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  Table table({"EVENT", "TAKE", "FRAME", "KIND", "ORIGIN", "VERSION"});
  for (const Event& e : *events) {
    table.AddRow({"event:" + std::to_string(e.id), "take:" + std::to_string(e.take_id),
                  std::to_string(e.frame), e.kind, e.origin.value_or("-"),
                  std::to_string(e.row_version)});
  }
  std::fputs(table.Render({2, 5}).c_str(), stdout);
  std::printf("%zu event(s)\n", events->size());
  return kExitOk;
}

int RunEdit(Library& library, const Context& context, const EventArgs& args) {
  auto id = EventArg(args.event);
  if (!id) return ReportError(id.error());
  EventEdit edit;
  if (!args.new_kind.empty()) edit.kind = args.new_kind;
  if (args.new_frame >= 0) edit.frame = static_cast<uint32_t>(args.new_frame);
  if (!edit.kind && !edit.frame)
    return ReportError(UsageError("event edit needs --kind KIND and/or --frame FRAME"));
  ClipStore store(library, context.Author());
  auto before = store.GetEvent(*id);
  if (!before) return ReportError(before.error());
  auto event = store.EditEvent(*id, edit, Expected(args));
  if (!event) return ReportError(event.error());
  if (event->row_version == before->row_version) {
    std::printf("nothing to change: %s\n", Describe(*event).c_str());
  } else {
    std::printf("edited %s\n", Describe(*event).c_str());
  }
  return kExitOk;
}

int RunRemove(Library& library, const Context& context, const EventArgs& args) {
  auto id = EventArg(args.event);
  if (!id) return ReportError(id.error());
  ClipStore store(library, context.Author());
  auto event = store.GetEvent(*id);
  if (!event) return ReportError(event.error());
  if (Status removed = store.RemoveEvent(*id, Expected(args)); !removed)
    return ReportError(removed.error());
  std::printf("removed event:%lld %s at take:%lld frame %u (mogra undo brings it back)\n",
              static_cast<long long>(*id), event->kind.c_str(),
              static_cast<long long>(event->take_id), event->frame);
  return kExitOk;
}

}  // namespace

void RegisterEventCommands(CLI::App& app, Context& context) {
  auto args = std::make_shared<EventArgs>();
  const Context& c = context;
  auto* event = app.add_subcommand("event", "Keyframe events: add, list, edit, rm");
  event->require_subcommand(1);
  auto* add = AddDatabaseCommand(*event, context, "add",
                                 "Add an event (release, catch, impact, …) at a take frame",
                                 [args, &c](Library& l) { return RunAdd(l, c, *args); });
  add->add_option("take", args->take, "take:<id>")->required();
  add->add_option("frame", args->frame, "Take frame")->required();
  add->add_option("kind", args->kind, "Event kind, one word")->required();
  auto* list = AddDatabaseCommand(*event, context, "list", "List events, by take and frame",
                                  [args, &c](Library& l) { return RunList(l, c, *args); });
  list->add_option("take", args->take, "take:<id> (default: every take)");
  list->add_option("--kind", args->kind, "Only events of this kind");
  list->add_flag("--json", args->json, "Print JSON");
  auto* edit =
      AddDatabaseCommand(*event, context, "edit", "Rename an event (--kind) or move it (--frame)",
                         [args, &c](Library& l) { return RunEdit(l, c, *args); });
  edit->add_option("event", args->event, "event:<id>")->required();
  edit->add_option("--kind", args->new_kind, "New kind");
  edit->add_option("--frame", args->new_frame,
                   "New take frame (not for an event a relation is measured at)");
  edit->add_option("--expect-version", args->expect_version,
                   "Fail with a conflict unless the event is still at this row version");
  auto* rm = AddDatabaseCommand(*event, context, "rm",
                                "Remove an event (relations measured at it keep their frame)",
                                [args, &c](Library& l) { return RunRemove(l, c, *args); });
  rm->add_option("event", args->event, "event:<id>")->required();
  rm->add_option("--expect-version", args->expect_version,
                 "Fail with a conflict unless the event is still at this row version");
  rm->alias("remove");
}

}  // namespace mogra::cli
