// The JSON of a query's answer, shared by `motiondb query --json` and the web
// server's /api/query, so both give the same fields.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motiondb/query.h"

namespace motiondb::serve {

// {"id", "name", "score", "frames": [begin, end], "node_scores": {node: score}
// for every scored node, "index_score" when the query computed index scores,
// "distance" when the exact stage ran}.
nlohmann::json HitJson(const QueryHit& hit);

// {"node", "stages": {"index"|"bound"|"exact": {"considered", "passed",
// "seconds"}}, "postings_read", "windows", "seconds", "hits": [HitJson...]}.
nlohmann::json QueryJson(const std::string& node, const std::vector<QueryHit>& hits, const QueryStats& stats);

}  // namespace motiondb::serve
