#include "format/record.h"

#include <cstring>

#include "format/checksum.h"
#include "format/keys.h"

namespace motiondb::format {

namespace {

uint64_t EnvelopeChecksum(RecordType type, std::string_view key, std::string_view body) {
  Hasher h;
  h.Update(key);
  h.Update(body);  // type, version and payload
  return h.Digest() ^ Hash64(nullptr, 0, static_cast<uint64_t>(type));
}


}  // namespace

std::string_view RecordTypeName(RecordType type) {
  switch (type) {
    case RecordType::kMeta: return "meta";
    case RecordType::kSkeleton: return "skeleton";
    case RecordType::kSequence: return "sequence";
    case RecordType::kFrameChunk: return "frame chunk";
    case RecordType::kNameRef: return "name";
    case RecordType::kHashRef: return "content hash";
    case RecordType::kSkeletonHashRef: return "skeleton hash";
    case RecordType::kSegments: return "segments";
    case RecordType::kPattern: return "pattern";
    case RecordType::kPatternList: return "pattern list";
    case RecordType::kPosting: return "posting";
    case RecordType::kIndexMeta: return "index meta";
    case RecordType::kSignature: return "signature";
    case RecordType::kSummaryBlock: return "summary block";
    case RecordType::kIndexSlot: return "index slot";
    case RecordType::kIndexBuild: return "index build claim";
  }
  return "unknown";
}

std::string SealRecord(RecordType type, std::string_view key, std::string_view payload) {
  std::string value;
  value.reserve(payload.size() + kEnvelopeOverhead);
  value.push_back(static_cast<char>(type));
  value.push_back(static_cast<char>(kRecordVersion));
  value.append(payload);
  uint64_t sum = EnvelopeChecksum(type, key, value);
  for (int i = 0; i < 8; ++i) value.push_back(static_cast<char>((sum >> (8 * i)) & 0xff));
  return value;
}

Status OpenRecord(RecordType expected, std::string_view key, std::string_view value,
                  std::string_view* payload) {
  // Named only when something is wrong: every read of a record passes here.
  auto where = [&] { return std::string(RecordTypeName(expected)) + " record " + HexBytes(key, 16); };
  if (value.size() < kEnvelopeOverhead)
    return Status::Corruption(where() + ": " + std::to_string(value.size()) + " bytes is too short");
  const std::string_view body = value.substr(0, value.size() - 8);
  uint64_t stored = 0;
  for (int i = 0; i < 8; ++i)
    stored |= static_cast<uint64_t>(static_cast<uint8_t>(value[body.size() + i])) << (8 * i);
  if (stored != EnvelopeChecksum(expected, key, body)) {
    if (static_cast<uint8_t>(body[0]) != static_cast<uint8_t>(expected))
      return Status::Corruption(where() + ": holds a record of type " +
                                std::to_string(static_cast<uint8_t>(body[0])));
    return Status::Corruption(where() + ": checksum mismatch");
  }
  if (static_cast<uint8_t>(body[1]) != kRecordVersion)
    return Status::NotSupported(where() + ": record version " +
                                std::to_string(static_cast<uint8_t>(body[1])) +
                                " is newer than this motiondb reads");
  *payload = body.substr(2);
  return Status::OK();
}

}  // namespace motiondb::format
