// JSON forms of the catalog's rows (takes, clips, events, relations): one vocabulary for the
// CLI's --json, the annotator's API and scripts. Every row carries its "id" and its "ref"
// ("clip:3"), ranges are [first, end) frames, lengths are metres, angles radians.
#pragma once

#include <nlohmann/json.hpp>

#include "db/clips.h"
#include "db/library.h"

namespace mogra {

// Frames per second for people and plots, to 6 significant digits: a 0.0083333 s frame time is
// 120.00048… fps, given as 120. frame_time stays exact; compute with it.
double RoundedFps(double frame_time);

nlohmann::json TakeJson(const TakeRecord& take);
// "performer" is the clip's own, else its take's; "performer_from" says which ("clip", "take").
nlohmann::json ClipJson(const Clip& clip);
nlohmann::json EventJson(const Event& event);
nlohmann::json RelationJson(const Relation& relation);

}  // namespace mogra
