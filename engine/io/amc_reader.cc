// ReadAmc: Acclaim motion text -> Motion, for a skeleton from ReadAsf.
//
// Line by line: ':' keywords and '#' comments in the header, then frames, each
// a frame-number line followed by one line per bone that has dofs, in any
// order. Values are stored raw (the AMC's own numbers and unit), each line
// permuted into the skeleton's stored channel order (acclaim.h). Every frame
// must give every such bone exactly once, and frame numbers must count up by
// one; a skeleton without any dof takes no frames. The value array grows as
// frames arrive and is checked against ImportLimits::max_values.
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/io/acclaim.h"
#include "engine/io/import.h"
#include "engine/io/number_text.h"
#include "engine/io/text_scanner.h"

namespace motiondb::io {

namespace {

struct BoneSlot {
  size_t joint;
  size_t first_value;        // offset of the joint's channels in a frame
  std::vector<size_t> slot;  // file value i -> stored channel slot[i]
};

class AmcParser {
 public:
  AmcParser(std::string_view text, std::string_view source, const Skeleton& skeleton,
            const ImportLimits& limits, Motion* out)
      : in_(text, source), skeleton_(skeleton), limits_(limits), out_(*out) {}

  Status Parse() {
    out_ = Motion();
    out_.source = SourceFormat::kAsfAmc;
    out_.skeleton = skeleton_;
    out_.frame_time = 1.0 / kDefaultAmcFramesPerSecond;
    channels_ = skeleton_.channel_count();
    MOTIONDB_RETURN_IF_ERROR(IndexBones());
    while (!in_.AtEnd()) {
      line_ = in_.line();
      std::string_view text = in_.RestOfLine();
      if (text.empty() || text[0] == '#') continue;
      if (HasBinaryByte(text)) return Err("binary data " + Quote(text) + " in a text file");
      MOTIONDB_RETURN_IF_ERROR(Line(text));
    }
    line_ = in_.line();
    MOTIONDB_RETURN_IF_ERROR(FinishFrame());
    out_.frame_count = static_cast<uint32_t>(frames_);
    return Status::OK();
  }

 private:
  Status Err(std::string_view reason) const { return in_.ErrorAt(line_, reason); }

  Status IndexBones() {
    size_t first = 0;
    for (size_t j = 0; j < skeleton_.joints.size(); ++j) {
      const Joint& joint = skeleton_.joints[j];
      // The stored order is the file order with rotations reversed, and the
      // reversal is its own inverse, so the file order comes back from it.
      std::vector<Channel> file_order = ReverseRotationOrder(joint.channels);
      if (!joint.channels.empty()) {
        bones_.emplace(joint.name, BoneSlot{j, first, AcclaimSlots(file_order)});
        ++required_;
      }
      first += joint.channels.size();
    }
    seen_.assign(skeleton_.joints.size(), 0);
    return Status::OK();
  }

  Status Line(std::string_view text) {
    if (text[0] == ':') return Keyword(text);
    // A frame-number line is one token of digits; a bone line has values after
    // its name, so bone names may start with digits.
    uint64_t number = 0;
    if (text.find_first_of(" \t") == std::string_view::npos && text[0] >= '0' && text[0] <= '9') {
      NumberError e = ParseUint(text, &number);
      if (e == NumberError::kNonFinite) return Err("frame number " + Quote(text) + " is too large");
      if (e == NumberError::kOk) return StartFrame(number);
    }
    if (frames_ == 0) return Err("bone line " + Quote(text) + " before the first frame number");
    return BoneLine(text);
  }

  Status Keyword(std::string_view text) {
    if (frames_ > 0) return Err("keyword " + Quote(text) + " after the first frame");
    size_t space = text.find_first_of(" \t");
    std::string_view key = text.substr(0, space);
    std::string_view value = space == std::string_view::npos ? std::string_view() : Trim(text.substr(space));
    if (EqualsIgnoreCase(key, ":FULLY-SPECIFIED")) return Status::OK();
    if (EqualsIgnoreCase(key, ":DEGREES") || EqualsIgnoreCase(key, ":RADIANS")) {
      bool radians = EqualsIgnoreCase(key, ":RADIANS");
      if (radians != skeleton_.angles_in_radians)
        return Err(std::string(key) + " contradicts the ASF's angle unit (" +
                   (skeleton_.angles_in_radians ? "rad" : "deg") + ")");
      return Status::OK();
    }
    if (EqualsIgnoreCase(key, ":SAMPLES-PER-SECOND")) {
      double fps = 0;
      if (ParseDouble(value, &fps) != NumberError::kOk || !(fps > 0))
        return Err("bad :SAMPLES-PER-SECOND " + Quote(value));
      out_.frame_time = 1.0 / fps;
      return Status::OK();
    }
    return Err("unknown AMC keyword " + Quote(key));
  }

  Status StartFrame(uint64_t number) {
    // A skeleton without a dof has no values to give per frame. ReadBvh
    // refuses frames for a skeleton without channels, so the BVH export of
    // such a motion would not read back: refuse it here the same way.
    if (channels_ == 0) return Err("frame " + std::to_string(number) + " given but the ASF skeleton has no dof");
    if (frames_ > 0 && number != last_number_ + 1)
      return Err("frame " + std::to_string(number) + " follows frame " + std::to_string(last_number_));
    MOTIONDB_RETURN_IF_ERROR(FinishFrame());
    if (frames_ >= UINT32_MAX) return in_.LimitErrorAt(line_, "more than 2^32-1 frames");
    if (out_.values.size() + channels_ > limits_.max_values)
      return in_.LimitErrorAt(line_, "more than " + std::to_string(limits_.max_values) + " values");
    last_number_ = number;
    ++frames_;
    frame_line_ = line_;
    out_.values.resize(out_.values.size() + channels_);
    std::fill(seen_.begin(), seen_.end(), 0);
    seen_count_ = 0;
    return Status::OK();
  }

  Status FinishFrame() {
    if (frames_ == 0 || seen_count_ == required_) return Status::OK();
    for (const Joint& joint : skeleton_.joints) {
      auto it = bones_.find(joint.name);
      if (it != bones_.end() && !seen_[it->second.joint])
        return Err("frame " + std::to_string(last_number_) + " (line " + std::to_string(frame_line_) +
                   ") has no line for bone " + Quote(joint.name));
    }
    return Status::OK();
  }

  Status BoneLine(std::string_view text) {
    size_t space = text.find_first_of(" \t");
    std::string_view name = text.substr(0, space);
    auto it = bones_.find(std::string(name));
    if (it == bones_.end()) {
      if (skeleton_.find(name) >= 0 && space == std::string_view::npos) return Status::OK();  // no dof, no values
      return Err(skeleton_.find(name) >= 0 ? "bone " + Quote(name) + " has no dof in the ASF"
                                           : "unknown bone " + Quote(name));
    }
    const BoneSlot& bone = it->second;
    if (seen_[bone.joint]) return Err("bone " + Quote(name) + " given twice in frame " + std::to_string(last_number_));
    seen_[bone.joint] = 1;
    ++seen_count_;
    float* frame = out_.values.data() + out_.values.size() - channels_ + bone.first_value;
    const char* p = text.data() + name.size();
    const char* end = text.data() + text.size();
    size_t n = bone.slot.size();
    size_t got = 0;
    while (true) {
      while (p < end && IsInlineSpace(*p)) ++p;
      if (p == end) break;
      float v = 0;
      const char* next = ParseFloatPrefix(p, end, &v);
      if (next == nullptr || (next < end && !IsInlineSpace(*next))) {
        const char* e = p;
        while (e < end && !IsInlineSpace(*e)) ++e;
        std::string_view token(p, static_cast<size_t>(e - p));
        float ignored;
        const char* kind = ParseFloat(token, &ignored) == NumberError::kNonFinite ? "non-finite value " : "bad value ";
        return Err(kind + Quote(token) + " for bone " + Quote(name));
      }
      if (got < n) frame[bone.slot[got]] = v;
      ++got;
      p = next;
    }
    if (got != n)
      return Err("bone " + Quote(name) + " expects " + std::to_string(n) + " values, got " + std::to_string(got));
    return Status::OK();
  }

  TextScanner in_;
  const Skeleton& skeleton_;
  const ImportLimits& limits_;
  Motion& out_;
  size_t channels_ = 0;
  size_t line_ = 1, frame_line_ = 0;
  std::unordered_map<std::string, BoneSlot> bones_;
  std::vector<uint8_t> seen_;
  size_t required_ = 0, seen_count_ = 0;
  uint64_t frames_ = 0, last_number_ = 0;
};

}  // namespace

Status ReadAmc(std::string_view text, std::string_view source, const Skeleton& skeleton,
               const ImportLimits& limits, Motion* out) {
  AmcParser parser(text, source, skeleton, limits, out);
  return parser.Parse();
}

}  // namespace motiondb::io
