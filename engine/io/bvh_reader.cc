// ReadBvh: BVH text -> Motion.
//
// The hierarchy is parsed iteratively with an explicit stack (a 10^5-deep file
// cannot overflow the call stack; nesting is bounded by ImportLimits::max_depth),
// and the motion section line by line with std::from_chars, growing the value
// array as lines arrive so a header's frame count is never trusted for
// allocation. Multiple ROOT hierarchies are refused: a Motion has one root.
#include <string>
#include <unordered_set>
#include <vector>

#include "engine/io/import.h"
#include "engine/io/number_text.h"
#include "engine/io/text_scanner.h"

namespace motiondb::io {

namespace {

// BVH allows six channel kinds, each at most once per joint.
constexpr size_t kMaxChannelsPerJoint = kChannelKinds;

bool ParseChannelName(std::string_view token, Channel* out) {
  for (int c = 0; c < kChannelKinds; ++c) {
    if (EqualsIgnoreCase(token, ChannelName(static_cast<Channel>(c)))) {
      *out = static_cast<Channel>(c);
      return true;
    }
  }
  return false;
}

// One open '{' of the hierarchy: a joint's block or an End Site's.
struct Block {
  int joint;
  bool end_site;
  bool has_offset = false;
  bool has_channels = false;
};

// A word that may be another exporter's keyword: a letter or '_', then
// letters, digits and '_' ("JOINT_ORIENT", "RotationOrder"), and not one of
// BVH's own in another case ("offset" is a malformed OFFSET line, not an
// unknown one).
bool IsUnknownWord(std::string_view t) {
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (t.empty() || !letter(t[0])) return false;
  for (char c : t)
    if (!letter(c) && !(c >= '0' && c <= '9')) return false;
  for (std::string_view k : {"HIERARCHY", "ROOT", "JOINT", "OFFSET", "CHANNELS", "End", "Site", "MOTION"})
    if (EqualsIgnoreCase(t, k)) return false;
  return true;
}

class HierarchyParser {
 public:
  HierarchyParser(std::string_view text, TextScanner* in, const ImportLimits& limits, Skeleton* out,
                  ImportWarnings* warnings)
      : in_(*in), limits_(limits), skeleton_(*out), warnings_(warnings), text_begin_(text.data()) {}

  // Parses "HIERARCHY ROOT ... }" and stops before "MOTION".
  Status Parse() {
    std::string_view t = in_.Token();
    if (t != "HIERARCHY") return in_.Unexpected(t, "'HIERARCHY' at the start of a BVH file");
    for (t = in_.Token(); t != "ROOT"; t = in_.Token())
      if (!StartsLine(t) || !IsUnknownWord(t)) return in_.Unexpected(t, "'ROOT'");
      else MOTIONDB_RETURN_IF_ERROR(SkipUnknownLine(t, "before ROOT"));
    MOTIONDB_RETURN_IF_ERROR(OpenJoint(-1));
    while (!stack_.empty()) MOTIONDB_RETURN_IF_ERROR(Step());
    return Status::OK();
  }

 private:
  // True when nothing but blanks precedes `token` on its line (tokens are
  // views into the text; the end of the text is an empty view that points
  // nowhere, so it starts no line).
  bool StartsLine(std::string_view token) const {
    if (token.empty()) return false;
    const char* p = token.data();
    while (p > text_begin_ && IsInlineSpace(p[-1])) --p;
    return p == text_begin_ || p[-1] == '\n';
  }

  // An exporter's line the format does not define: skipped with a warning,
  // unless it opens or closes a block.
  Status SkipUnknownLine(std::string_view keyword, std::string_view where) {
    const size_t line = in_.line();
    std::string_view rest = in_.RestOfLine();
    if (rest.find_first_of("{}") != std::string_view::npos)
      return in_.ErrorAt(line, "unknown keyword " + Quote(keyword) + " " + std::string(where) +
                                   " with a block that cannot be skipped");
    if (warnings_ != nullptr)
      warnings_->push_back(Located(in_.source(), line, "unknown keyword " + Quote(keyword) + " " +
                                                           std::string(where) + " (line skipped)"));
    return Status::OK();
  }

  // Handles one token inside the open blocks.
  Status Step() {
    std::string_view t = in_.Token();
    Block& top = stack_.back();
    if (awaiting_brace_) {
      if (t != "{") return in_.Unexpected(t, "'{' after " + BlockName(top));
      awaiting_brace_ = false;
      return Status::OK();
    }
    if (t == "OFFSET") return ParseOffset(&top);
    if (t == "CHANNELS") return ParseChannels(&top);
    if (t == "JOINT") {
      if (top.end_site) return in_.Error("JOINT inside an End Site");
      return OpenJoint(top.joint);
    }
    if (t == "End") return OpenEndSite(&top);
    if (t == "}") return Close();
    if (t.empty()) return in_.Error("file ends inside " + BlockName(top) + " (missing '}')");
    if (t == "ROOT") return in_.Error("ROOT inside " + BlockName(top) + " (missing '}'?)");
    if (t == "MOTION") return in_.Error("MOTION before " + BlockName(top) + " is closed (missing '}')");
    if (t == "{") return in_.Error("unexpected '{' in " + BlockName(top));
    if (HasBinaryByte(t)) return in_.Unexpected(t, "");
    if (StartsLine(t) && IsUnknownWord(t)) return SkipUnknownLine(t, "in " + BlockName(top));
    return in_.Error("unexpected " + Quote(t) + " in " + BlockName(top));
  }

  std::string BlockName(const Block& b) const {
    std::string name = "joint " + Quote(skeleton_.joints[static_cast<size_t>(b.joint)].name);
    return b.end_site ? "the End Site of " + name : name;
  }

  // After "ROOT" or "JOINT": the name is the rest of the line (3ds Max Biped
  // names have spaces: "Bip01 L Thigh"), optionally followed by the '{'.
  Status OpenJoint(int parent) {
    size_t line = in_.line();
    std::string_view name = in_.RestOfLine();
    awaiting_brace_ = true;
    if (name == "{") name = {};
    if (name.size() >= 2 && name.back() == '{' && IsInlineSpace(name[name.size() - 2])) {
      name = Trim(name.substr(0, name.size() - 1));
      awaiting_brace_ = false;
    }
    if (name.empty()) return in_.ErrorAt(line, "joint without a name");
    if (HasBinaryByte(name)) return in_.ErrorAt(line, "binary data " + Quote(name) + " in a text file");
    if (skeleton_.joints.size() >= limits_.max_joints)
      return in_.LimitErrorAt(line, "more than " + std::to_string(limits_.max_joints) + " joints");
    if (stack_.size() >= limits_.max_depth)
      return in_.LimitErrorAt(line, "joints nested deeper than " + std::to_string(limits_.max_depth));
    if (!names_.insert(std::string(name)).second)
      return in_.ErrorAt(line, "duplicate joint name " + Quote(name));
    Joint joint;
    joint.name = std::string(name);
    joint.parent = parent;
    skeleton_.joints.push_back(std::move(joint));
    stack_.push_back(Block{static_cast<int>(skeleton_.joints.size() - 1), false});
    return Status::OK();
  }

  Status OpenEndSite(Block* top) {
    std::string_view site = in_.TokenOnLine();
    if (site != "Site") return in_.Unexpected(site, "'Site' after 'End'");
    if (top->end_site) return in_.Error("End Site inside an End Site");
    Joint& joint = skeleton_.joints[static_cast<size_t>(top->joint)];
    if (joint.end_site) return in_.Error(BlockName(*top) + " has two End Sites");
    if (stack_.size() >= limits_.max_depth)
      return in_.LimitError("joints nested deeper than " + std::to_string(limits_.max_depth));
    joint.end_site.emplace();
    int index = top->joint;  // `top` dangles once the stack grows
    stack_.push_back(Block{index, true});
    std::string_view brace = in_.TokenOnLine();
    if (brace.empty()) awaiting_brace_ = true;
    else if (brace != "{") return in_.Unexpected(brace, "'{' after End Site");
    return Status::OK();
  }

  Status ParseOffset(Block* top) {
    if (top->has_offset) return in_.Error(BlockName(*top) + " has two OFFSETs");
    top->has_offset = true;
    Joint& joint = skeleton_.joints[static_cast<size_t>(top->joint)];
    std::array<double, 3>& target = top->end_site ? *joint.end_site : joint.offset;
    for (double& v : target) {
      std::string_view t = in_.Token();
      NumberError e = ParseDouble(t, &v);
      if (e == NumberError::kNonFinite) return in_.Error("non-finite OFFSET value " + Quote(t));
      if (e != NumberError::kOk) return in_.Unexpected(t, "3 OFFSET numbers");
    }
    return Status::OK();
  }

  Status ParseChannels(Block* top) {
    if (top->end_site) return in_.Error("CHANNELS in an End Site");
    if (top->has_channels) return in_.Error(BlockName(*top) + " has two CHANNELS lines");
    top->has_channels = true;
    std::string_view t = in_.Token();
    uint64_t n = 0;
    if (ParseUint(t, &n) != NumberError::kOk) return in_.Unexpected(t, "a channel count");
    if (n > kMaxChannelsPerJoint)
      return in_.Error("CHANNELS " + std::to_string(n) + " (a joint has at most 6)");
    Joint& joint = skeleton_.joints[static_cast<size_t>(top->joint)];
    bool seen[kChannelKinds] = {};
    for (uint64_t i = 0; i < n; ++i) {
      t = in_.Token();
      Channel c;
      if (!ParseChannelName(t, &c))
        return t.empty() || t == "JOINT" || t == "End" || t == "}" || t == "OFFSET"
                   ? in_.Error("CHANNELS " + std::to_string(n) + " lists only " +
                               std::to_string(i) + " channel names")
                   : in_.Error("bad channel name " + Quote(t));
      if (seen[static_cast<int>(c)]) return in_.Error("duplicate channel " + Quote(t));
      seen[static_cast<int>(c)] = true;
      joint.channels.push_back(c);
    }
    return Status::OK();
  }

  Status Close() {
    const Block& top = stack_.back();
    if (!top.has_offset) return in_.Error(BlockName(top) + " has no OFFSET");
    stack_.pop_back();
    return Status::OK();
  }

  TextScanner& in_;
  const ImportLimits& limits_;
  Skeleton& skeleton_;
  std::vector<Block> stack_;
  std::unordered_set<std::string> names_;
  ImportWarnings* warnings_;
  const char* text_begin_;
  bool awaiting_brace_ = false;
};

// One "Key: value" line of the MOTION header ("Frames: 120", "Frame Time: .0083").
Status ReadHeaderLine(TextScanner* in, std::string_view key, std::string_view* value,
                      size_t* line_out) {
  if (!in->SkipBlank()) return in->Error("file ends before '" + std::string(key) + ":'");
  const size_t line = in->line();
  *line_out = line;
  std::string_view text = in->RestOfLine();
  size_t colon = text.find(':');
  std::string_view found = Trim(text.substr(0, colon));
  // Collapse "Frame   Time" to the key's single spaces before comparing.
  std::string normalized;
  for (size_t i = 0; i < found.size(); ++i) {
    if (IsInlineSpace(found[i])) {
      if (!normalized.empty() && normalized.back() != ' ') normalized += ' ';
    } else {
      normalized += found[i];
    }
  }
  if (colon == std::string_view::npos || !EqualsIgnoreCase(normalized, key))
    return in->ErrorAt(line, "expected '" + std::string(key) + ": ...', got " + Quote(text));
  *value = Trim(text.substr(colon + 1));
  return Status::OK();
}

Status ParseMotionHeader(TextScanner* in, const ImportLimits& limits, size_t channels,
                         uint64_t* frames, double* frame_time) {
  std::string_view t = in->Token();
  if (t == "ROOT") return in->Error("more than one ROOT hierarchy (not supported)");
  if (t != "MOTION") return in->Unexpected(t, "'MOTION' after the hierarchy");
  std::string_view value;
  size_t frames_line = 0, time_line = 0;
  MOTIONDB_RETURN_IF_ERROR(ReadHeaderLine(in, "Frames", &value, &frames_line));
  NumberError e = ParseUint(value, frames);
  if (e == NumberError::kNotANumber) return in->ErrorAt(frames_line, "bad frame count " + Quote(value));
  if (e != NumberError::kOk || *frames > UINT32_MAX)
    return in->LimitErrorAt(frames_line, "Frames: " + std::string(value) + " is beyond 2^32-1 frames");
  if (*frames * channels > limits.max_values)
    return in->LimitErrorAt(frames_line, "Frames: " + std::to_string(*frames) + " x " +
                                             std::to_string(channels) + " channels exceeds " +
                                             std::to_string(limits.max_values) + " values");
  MOTIONDB_RETURN_IF_ERROR(ReadHeaderLine(in, "Frame Time", &value, &time_line));
  e = ParseDouble(value, frame_time);
  if (e != NumberError::kOk || !(*frame_time > 0))
    return in->ErrorAt(time_line, "bad frame time " + Quote(value) + " (must be a positive number)");
  if (*frames > 0 && channels == 0) return in->Error("frames given but the skeleton has no channels");
  return Status::OK();
}

// Parses one frame line of `n` values at the cursor into `out`.
Status ParseFrameLine(TextScanner* in, size_t n, float* out) {
  const char* p = in->cursor();
  const char* end = in->end();
  for (size_t i = 0; i < n; ++i) {
    while (p < end && IsInlineSpace(*p)) ++p;
    if (p == end || *p == '\n') {
      in->AdvanceTo(p);
      return in->Error("expected " + std::to_string(n) + " channel values, got " + std::to_string(i));
    }
    const char* next = ParseFloatPrefix(p, end, &out[i]);
    if (next == nullptr || (next < end && !IsSpace(*next))) {
      const char* token_end = p;
      while (token_end < end && !IsSpace(*token_end)) ++token_end;
      in->AdvanceTo(p);
      std::string_view token(p, static_cast<size_t>(token_end - p));
      if (HasBinaryByte(token)) return in->Unexpected(token, "");
      float ignored;
      if (ParseFloat(token, &ignored) == NumberError::kNonFinite)
        return in->Error("non-finite channel value " + Quote(token));
      return in->Error("bad channel value " + Quote(token));
    }
    p = next;
  }
  while (p < end && IsInlineSpace(*p)) ++p;
  if (p < end && *p != '\n') {
    in->AdvanceTo(p);
    size_t extra = 0;
    for (std::string_view t = in->TokenOnLine(); !t.empty(); t = in->TokenOnLine()) ++extra;
    return in->Error("expected " + std::to_string(n) + " channel values, got " +
                     std::to_string(n + extra));
  }
  in->AdvanceTo(p);
  return Status::OK();
}

Status ParseFrames(TextScanner* in, uint64_t frames, size_t channels, Motion* out) {
  // Each value takes at least two bytes (a digit and a separator), so the text
  // left bounds what can be real; reserve no more than that.
  uint64_t room = static_cast<uint64_t>(in->end() - in->cursor()) / 2 + 1;
  out->values.reserve(static_cast<size_t>(std::min<uint64_t>(frames * channels, room)));
  for (uint64_t f = 0; f < frames; ++f) {
    if (!in->SkipBlank())
      return in->Error("file ends after " + std::to_string(f) + " of " + std::to_string(frames) +
                       " frames (truncated?)");
    size_t old = out->values.size();
    out->values.resize(old + channels);
    MOTIONDB_RETURN_IF_ERROR(ParseFrameLine(in, channels, out->values.data() + old));
  }
  if (in->SkipBlank())
    return in->Error("more frame lines than 'Frames: " + std::to_string(frames) + "'");
  return Status::OK();
}

}  // namespace

Status ReadBvh(std::string_view text, std::string_view source, const ImportLimits& limits,
               Motion* out, ImportWarnings* warnings) {
  *out = Motion();
  out->source = SourceFormat::kBvh;
  TextScanner in(text, source);
  HierarchyParser hierarchy(text, &in, limits, &out->skeleton, warnings);
  MOTIONDB_RETURN_IF_ERROR(hierarchy.Parse());
  const size_t channels = out->skeleton.channel_count();
  uint64_t frames = 0;
  MOTIONDB_RETURN_IF_ERROR(ParseMotionHeader(&in, limits, channels, &frames, &out->frame_time));
  MOTIONDB_RETURN_IF_ERROR(ParseFrames(&in, frames, channels, out));
  out->frame_count = static_cast<uint32_t>(frames);
  return Status::OK();
}

}  // namespace motiondb::io
