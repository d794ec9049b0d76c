// motiondb/body.h: the public face of the body mapping.
#include "motiondb/body.h"

#include "engine/body/body_map.h"

namespace motiondb::body {

Status CheckMappingFile(std::string_view text, std::string_view source) {
  MappingOverride mapping;
  return ReadMappingFile(text, source, &mapping);
}

Status DescribeBodyMapping(const Skeleton& skeleton, std::string_view mapping_text,
                           std::string_view mapping_source, std::string* out) {
  MappingOverride mapping;
  if (!mapping_text.empty()) MOTIONDB_RETURN_IF_ERROR(ReadMappingFile(mapping_text, mapping_source, &mapping));
  BodyMap map;
  MOTIONDB_RETURN_IF_ERROR(MapSkeleton(skeleton, mapping_text.empty() ? nullptr : &mapping, &map));
  *out = DescribeMapping(skeleton, map);
  return Status::OK();
}

}  // namespace motiondb::body
