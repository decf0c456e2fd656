#include "grammars/take_validation.h"

#include <algorithm>

namespace mogra {
namespace {

std::string ClipName(const ActionClip& clip) {
  return "clip:" + std::to_string(clip.clip_id) + " (frames [" + std::to_string(clip.first) + ", " +
         std::to_string(clip.end) + ")) '" + clip.symbol + "'";
}

bool Contains(const std::vector<std::string>& list, const std::string& value) {
  return std::find(list.begin(), list.end(), value) != list.end();
}

void CheckRequirements(const Grammar& grammar, std::span<const ActionClip> clips,
                       TakeValidation& out) {
  for (size_t i = 0; i < clips.size(); ++i) {
    const SymbolId s = grammar.find_symbol(clips[i].symbol);
    if (s == kNoSymbol || !grammar.is_terminal(s)) continue;  // reported by the parse
    const TerminalInfo& info = grammar.terminal_info(s);
    for (const std::string& event : info.required_events) {
      if (!Contains(clips[i].events, event)) {
        out.requirements.push_back({i, ClipName(clips[i]) + ": no '" + event + "' event (" +
                                           clips[i].symbol + " clips must mark it)"});
      }
    }
    for (const std::string& relation : info.required_relations) {
      if (!Contains(clips[i].relations, relation)) {
        out.requirements.push_back({i, ClipName(clips[i]) + ": no '" + relation + "' relation (" +
                                           clips[i].symbol +
                                           " clips must be linked to their partner)"});
      }
    }
  }
}

}  // namespace

TakeValidation ValidateClips(EarleyParser& parser, std::span<const ActionClip> clips,
                             SymbolId start) {
  const Grammar& grammar = parser.grammar();
  std::vector<SymbolId> actions;
  std::vector<std::string> names;
  actions.reserve(clips.size());
  for (const ActionClip& clip : clips) {
    names.push_back(clip.symbol);
    const SymbolId s = grammar.find_symbol(clip.symbol);
    actions.push_back(s != kNoSymbol && grammar.is_terminal(s) ? s : kNoSymbol);
  }
  TakeValidation out;
  out.diagnostic = parser.Diagnose(actions, start, names);
  out.parses = out.diagnostic.valid;
  CheckRequirements(grammar, clips, out);
  if (out.parses) {
    out.message = out.requirements.empty() ? "valid" : out.requirements.front().message;
    return out;
  }
  out.violating_clip = out.diagnostic.position;
  if (out.violating_clip < clips.size()) {
    const ActionClip& clip = clips[out.violating_clip];
    out.message = ClipName(clip) + ": " + out.diagnostic.message;
  } else {
    out.message = clips.empty() ? "no confirmed clips: " + out.diagnostic.message
                                : "after " + ClipName(clips.back()) + ": " + out.diagnostic.message;
  }
  return out;
}

}  // namespace mogra
