// motiondb/body.h: the public face of the body mapping.
#include "motiondb/body.h"

#include "engine/body/body_map.h"

namespace motiondb::body {

Status CheckMappingFile(std::string_view text, std::string_view source) {
  MappingOverride mapping;
  return ReadMappingFile(text, source, &mapping);
}

namespace {

// `motion` may be null: the skeleton alone.
Status Describe(const Skeleton& skeleton, const Motion* motion, std::string_view mapping_text,
                std::string_view mapping_source, std::string* out) {
  MappingOverride mapping;
  if (!mapping_text.empty()) MOTIONDB_RETURN_IF_ERROR(ReadMappingFile(mapping_text, mapping_source, &mapping));
  const MappingOverride* file = mapping_text.empty() ? nullptr : &mapping;
  BodyMap map;
  MOTIONDB_RETURN_IF_ERROR(motion ? MapMotion(*motion, file, &map) : MapSkeleton(skeleton, file, &map));
  *out = DescribeMapping(skeleton, map);
  return Status::OK();
}

}  // namespace

Status DescribeBodyMapping(const Skeleton& skeleton, std::string_view mapping_text,
                           std::string_view mapping_source, std::string* out) {
  return Describe(skeleton, nullptr, mapping_text, mapping_source, out);
}

Status DescribeBodyMapping(const Motion& motion, std::string_view mapping_text, std::string_view mapping_source,
                           std::string* out) {
  return Describe(motion.skeleton, &motion, mapping_text, mapping_source, out);
}

}  // namespace motiondb::body
