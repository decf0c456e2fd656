#include "db/take_actions.h"

#include <algorithm>

namespace mogra {

Result<std::vector<ActionClip>> TakeActions(ClipStore& store, int64_t take_id) {
  if (auto take = store.library().GetTake(take_id); !take) return take.error();
  ClipQuery query;
  query.take_id = take_id;
  query.status = kConfirmed;
  auto clips = store.Find(query);
  if (!clips) return clips.error();
  std::sort(clips->begin(), clips->end(), [](const Clip& a, const Clip& b) {
    return a.first != b.first ? a.first < b.first : a.id < b.id;
  });
  auto events = store.EventsOf(take_id);
  if (!events) return events.error();
  std::vector<ActionClip> actions;
  actions.reserve(clips->size());
  for (const Clip& clip : *clips) {
    ActionClip action{clip.id, clip.first, clip.end, clip.symbol, {}, {}};
    for (const Event& e : *events) {
      if (e.frame >= clip.first && e.frame < clip.end) action.events.push_back(e.kind);
    }
    auto relations = store.RelationsOf(clip.id);
    if (!relations) return relations.error();
    for (const Relation& r : *relations) action.relations.push_back(r.kind);
    actions.push_back(std::move(action));
  }
  return actions;
}

}  // namespace mogra
