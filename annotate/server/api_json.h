// The API's JSON forms of the db rows (docs/annotator.md): the db's (db/records_json.h), so the
// API and the CLI's --json speak one vocabulary.
#pragma once

#include <nlohmann/json.hpp>

#include "db/records_json.h"

namespace mogra::annotate_http {

using json = nlohmann::json;

using mogra::ClipJson;
using mogra::EventJson;
using mogra::RelationJson;
using mogra::TakeJson;

}  // namespace mogra::annotate_http
