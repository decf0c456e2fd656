// A take's action string: the one rule that turns a take's labelling into what a grammar reads
// (`mogra validate take:N`, `mogra suggest take:N`, the annotator's validation panel).
#pragma once

#include <cstdint>
#include <vector>

#include "core/result.h"
#include "db/clips.h"
#include "grammars/take_validation.h"

namespace mogra {

// The take's confirmed clips in time order: by first frame, and by id among clips starting at one
// frame (so the order never depends on the query plan). Each carries the kinds of the take's
// events inside its frames and of the relations it takes part in, for the grammar's
// requirements. kNotFound when the take does not exist; empty when it has no confirmed clip.
Result<std::vector<ActionClip>> TakeActions(ClipStore& store, int64_t take_id);

}  // namespace mogra
