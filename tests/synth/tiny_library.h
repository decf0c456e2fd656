// A tiny synthesis world for the sampler tests: a two-terminal grammar, a handful of clips on
// TinyBvh's skeleton that walk forward at different speeds and lengths, and a transition index
// over random boundary features (so that seams cost differently per clip pair).
#pragma once

#include <cstdint>

#include "grammars/grammar.h"
#include "synth/clip_library.h"
#include "synth/problem.h"
#include "synth/transition_index.h"

namespace mogra::test {

// S -> a B | a; B -> b | b b.
inline constexpr const char* kTinyGrammarText = "start S\nS -> a B | a\nB -> b | b b\n";

Grammar TinyGrammar(const char* text = kTinyGrammarText);
// Clips: a (10 frames, 2 cm/frame), a (14, 5), b (8, 3), b (12, 1), b (6, 6). `grammar` must
// have the terminals a and b.
ClipLibrary TinyLibrary(const Grammar& grammar);
// One attacker A (start symbol S, X̂ = a) whose a must end at (0, 0.5).
SynthesisProblem TinyProblem();
// TinyProblem plus a defender D marking A from (0.3, 0.2), kept 0.5 to 1 m from A at the end
// of its a, and a pass-like synch from A's a to D's a: two characters that read each other.
SynthesisProblem TinyDuelProblem();
// An exact index whose boundary features are drawn from N(0, 1) with `seed`.
TransitionIndex RandomBoundaryIndex(const ClipLibrary& library, uint64_t seed);

}  // namespace mogra::test
