// The board's JSON vocabulary (docs/board.md, "API"): the same words as report.json and
// `mogra diagram check --json` where they overlap (feasible, reason, role, actions, clip, …).
#pragma once

#include <nlohmann/json.hpp>

#include "board/board_service.h"

namespace mogra {

// {feasible, readable, reason, message, fault: {element, players}, players: [{id, team, role,
// has_ball}], ball_holder}. `message` is the CLI's line after the file name ("infeasible: …").
nlohmann::json DiagramCheckJson(const DiagramCheck& check);

// {state, message, clips, terminals_missing, character, catalog_revision}
nlohmann::json LibraryStatusJson(const BoardLibraryStatus& status);

// {board, version, run: {run, state, iteration, restarts, neg_log_p, plausible, seconds,
// from_previous, error}, result: ResultJson or null}
nlohmann::json SnapshotJson(const BoardSnapshot& snapshot, const Grammar& grammar,
                            const BoardOptions& options);

// A finished run: {run, seed, chains, from_previous, restored, cancelled, plausible, neg_log_p,
// iterations, restarts, frames, frame_time, constraint_errors, times_s: {queue, sampler,
// post_processing, glb, server}, players: [{id, team, role, restored, actions: [{symbol, clip,
// take, take_first, start_frame, frames, events}]}], files, command}
nlohmann::json ResultJson(const BoardResult& result, const Grammar& grammar,
                          const BoardOptions& options);

// FibaHalfCourt (synth/court_dimensions.h) as {half_width, depth, …}, metres.
nlohmann::json CourtJson();

}  // namespace mogra
