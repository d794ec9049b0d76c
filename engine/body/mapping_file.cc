// ReadMappingFile: the text format of `--map FILE` (see README.md here).
//
//   # a comment; blank lines are skipped
//   Bip01 L Thigh = left_thigh       joint name = landmark
//   Bip01 Ponytail1 = head           joint name = leaf (when not a landmark name)
//   Bip01 Head = leaf:head           "leaf:" forces the leaf where a landmark
//                                    has the same name (head, left_hand, left_foot)
//   ignore Bip01 Prop1               the joint and its subtree are left out
//
// Joint names are everything before the last '=', trimmed, so they may hold
// spaces; matching is exact. A joint or a landmark named twice is an error.
#include <string>
#include <unordered_map>

#include "engine/body/body_map.h"

namespace motiondb::body {

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// 'text', quoted for a message.
std::string Quote(std::string_view text) {
  std::string q = "'";
  q += text;
  q += '\'';
  return q;
}

class Parser {
 public:
  Parser(std::string_view source, MappingOverride* out) : source_(source), out_(out) {}

  Status Line(size_t number, std::string_view line) {
    line_ = number;
    if (size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = Trim(line);
    if (line.empty()) return Status::OK();
    size_t eq = line.rfind('=');
    if (eq == std::string_view::npos) {
      if (line.starts_with("ignore") && line.size() > 6 && (line[6] == ' ' || line[6] == '\t'))
        return Ignore(Trim(line.substr(6)));
      return Error("expected 'joint = landmark_or_leaf' or 'ignore joint', got " + Quote(line));
    }
    return Assign(Trim(line.substr(0, eq)), Trim(line.substr(eq + 1)));
  }

 private:
  Status Error(const std::string& why) const {
    return Status::InvalidArgument(std::string(source_) + ":" + std::to_string(line_) + ": " + why);
  }

  Status Claim(std::unordered_map<std::string, size_t>* seen, const std::string& key, std::string_view what) {
    auto [it, fresh] = seen->emplace(key, line_);
    if (fresh) return Status::OK();
    return Error(std::string(what) + " " + Quote(key) + " is already mapped at line " + std::to_string(it->second));
  }

  Status Ignore(std::string_view joint) {
    if (joint.empty()) return Error("'ignore' needs a joint name");
    MOTIONDB_RETURN_IF_ERROR(Claim(&joints_, std::string(joint), "joint"));
    out_->ignored.emplace_back(joint);
    return Status::OK();
  }

  Status Assign(std::string_view joint, std::string_view target) {
    if (joint.empty()) return Error("missing joint name before '='");
    if (target.empty()) return Error("missing landmark or leaf after '='");
    const bool force_leaf = target.starts_with("leaf:");
    if (force_leaf) target = Trim(target.substr(5));
    if (auto l = force_leaf ? std::nullopt : ParseLandmark(target)) {
      MOTIONDB_RETURN_IF_ERROR(Claim(&joints_, std::string(joint), "joint"));
      MOTIONDB_RETURN_IF_ERROR(Claim(&landmarks_, std::string(target), "landmark"));
      out_->landmarks.emplace_back(std::string(joint), *l);
      return Status::OK();
    }
    auto node = ParseNode(target);
    if (!node) return Error("unknown landmark or leaf " + Quote(target));
    if (!IsLeaf(*node)) return Error(Quote(target) + " is not a leaf of the body tree");
    MOTIONDB_RETURN_IF_ERROR(Claim(&joints_, std::string(joint), "joint"));
    out_->leaves.emplace_back(std::string(joint), *node);
    return Status::OK();
  }

  std::string_view source_;
  MappingOverride* out_;
  size_t line_ = 0;
  std::unordered_map<std::string, size_t> joints_, landmarks_;
};

}  // namespace

Status ReadMappingFile(std::string_view text, std::string_view source, MappingOverride* out) {
  *out = MappingOverride();
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte order mark
  Parser parser(source, out);
  size_t number = 1;
  while (!text.empty()) {
    size_t nl = text.find('\n');
    MOTIONDB_RETURN_IF_ERROR(parser.Line(number++, text.substr(0, nl)));
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return Status::OK();
}

}  // namespace motiondb::body
