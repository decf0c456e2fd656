#include "synth/actions_json.h"

#include "db/records_json.h"
#include "grammars/grammar.h"
#include "synth/synthesis.h"

namespace mogra {

nlohmann::json ActionsJson(const Grammar& grammar, const SynthesisOutcome& outcome, uint32_t c) {
  const CharacterState& s = outcome.result.best.characters[c];
  const ClipLibrary& library = outcome.library;
  nlohmann::json actions = nlohmann::json::array();
  for (size_t a = 0; a < s.actions.size(); ++a) {
    const LibraryClip& clip = library.clips[s.clips[a]];
    nlohmann::json events = nlohmann::json::array();
    for (const LibraryEvent& e : clip.events) {
      events.push_back({{"kind", e.kind},
                        {"frame", s.start_frame[a] + e.frame},
                        {"time", (s.start_frame[a] + e.frame) * library.frame_time}});
    }
    actions.push_back({{"symbol", grammar.symbol_name(s.actions[a])},
                       {"clip", RecordRef("clip", clip.clip_id)},
                       {"take", RecordRef("take", clip.take_id)},
                       {"take_first", clip.take_first},
                       {"start_frame", s.start_frame[a]},
                       {"frames", clip.frames},
                       {"start_time", s.start_frame[a] * library.frame_time},
                       {"events", events}});
  }
  return actions;
}

}  // namespace mogra
