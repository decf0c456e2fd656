// An undecided label: a clip the rules could not tell between two or more symbols carries them
// all, as "run/dash?" (candidates joined by '/', then '?').
//
// One home for the concept, so every part of mogra reads it alike:
//  - the rule labeller (annotate/session_gaits.h) writes it, with a confidence below 0.5, when
//    a session's own data cannot separate the candidates;
//  - a clip with such a symbol stays proposed: ClipStore::Confirm and confirmed label-track
//    rows refuse it (a person picks one of the candidates), so grammar validation, which reads
//    confirmed clips only, and kNN propagation, which learns from confirmed clips only, never
//    see it;
//  - the JSON of a clip (db/records_json.h) lists the candidates beside the symbol.
// '/' and '?' are not name characters of a grammar (docs/grammar-format.md), so an undecided
// label is never a terminal and never mistaken for one.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mogra {

// "run/dash?" for {"run", "dash"}; the single candidate itself for one; "" for none.
std::string UndecidedLabel(std::span<const std::string> candidates);

// True for "a/b?" forms: ends in '?' and names at least two non-empty candidates.
bool IsUndecidedLabel(std::string_view symbol);

// {"run", "dash"} for "run/dash?"; {symbol} for any other symbol (a decided label).
std::vector<std::string> LabelCandidates(std::string_view symbol);

}  // namespace mogra
