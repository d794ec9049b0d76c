#include "tools/serve/query_json.h"

#include <cmath>

namespace motiondb::serve {

nlohmann::json HitJson(const QueryHit& h) {
  nlohmann::json nodes = nlohmann::json::object();
  for (int n = 0; n < kNodeCount; ++n)
    if (!std::isnan(h.node_scores[n])) nodes[std::string(NodeName(static_cast<Node>(n)))] = h.node_scores[n];
  nlohmann::json j = {{"id", h.id}, {"name", h.name}, {"score", h.score}, {"frames", {h.begin, h.end}},
                      {"node_scores", nodes}};
  if (!std::isnan(h.index_score)) j["index_score"] = h.index_score;
  if (!std::isnan(h.distance)) j["distance"] = h.distance;
  return j;
}

nlohmann::json StageJson(const QueryStage& s) {
  return {{"considered", s.considered}, {"passed", s.passed}, {"seconds", s.seconds}};
}

nlohmann::json QueryJson(const std::string& node, const std::vector<QueryHit>& hits, const QueryStats& stats) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& h : hits) arr.push_back(HitJson(h));
  return {{"node", node},
          {"stages", {{"index", StageJson(stats.index)}, {"bound", StageJson(stats.bound)}, {"exact", StageJson(stats.exact)}}},
          {"postings_read", stats.postings_read},
          {"windows", stats.windows},
          {"seconds", stats.seconds},
          {"hits", arr}};
}

}  // namespace motiondb::serve
