// The API's JSON forms of the db rows (docs/annotator.md): one vocabulary for every endpoint.
#pragma once

#include <nlohmann/json.hpp>

#include "db/clips.h"
#include "db/library.h"

namespace mogra::annotate_http {

using json = nlohmann::json;

json ClipJson(const Clip& clip);
json EventJson(const Event& event);
json RelationJson(const Relation& relation);
json TakeJson(const TakeRecord& take);

}  // namespace mogra::annotate_http
