// ReadAsf: Acclaim skeleton text -> Skeleton.
//
// The file is read line by line into sections (":units", ":root", ":bonedata",
// ":hierarchy"; ":version", ":name" and ":documentation" are kept or skipped),
// then the joint tree is built depth-first from "root" without recursion.
// Joint j sits at the start of its bone: its offset is the parent bone's
// direction * length (zero under the root, whose offset is ":root position"),
// and a leaf bone's own direction * length is its end site. "limits" are
// parsed for shape and ignored. Rotation orders are stored reversed (acclaim.h).
// A section, :root entry, bone entry or unit of another dialect (":skin",
// "bodymass" ...) is skipped with a warning naming its line (import.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/io/acclaim.h"
#include "engine/io/import.h"
#include "engine/io/number_text.h"
#include "engine/io/text_scanner.h"

namespace motiondb::io {

namespace {

std::vector<std::string_view> SplitTokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

struct Bone {
  std::string name;
  std::array<double, 3> direction{};
  double length = 0;
  std::array<double, 3> axis{};
  std::string axis_order = "XYZ";
  std::vector<Channel> dof;  // file order
  size_t line = 0;
  bool has_direction = false, has_length = false;
};

struct Root {
  std::vector<Channel> order;  // file order
  std::string axis_order = "XYZ";
  std::array<double, 3> position{};
  std::array<double, 3> orientation{};
};

class AsfParser {
 public:
  AsfParser(std::string_view text, std::string_view source, const ImportLimits& limits, ImportWarnings* warnings)
      : in_(text, source), limits_(limits), warnings_(warnings) {}

  Status Parse(Skeleton* out) {
    *out = Skeleton();
    skeleton_ = out;
    while (!in_.AtEnd()) {
      line_ = in_.line();
      std::string_view text = in_.RestOfLine();
      if (text.empty() || text[0] == '#') continue;
      if (HasBinaryByte(text)) return Err("binary data " + Quote(text) + " in a text file");
      std::vector<std::string_view> t = SplitTokens(text);
      MOTIONDB_RETURN_IF_ERROR(t[0][0] == ':' ? Section(t) : Entry(t));
    }
    if (open_bone_) return Err("file ends inside a bone's begin/end");
    if (section_ == kHierarchy && in_hierarchy_block_) return Err("file ends inside :hierarchy (missing 'end')");
    return Build();
  }

 private:
  enum SectionKind { kNone, kSkip, kUnits, kRoot, kBones, kHierarchy };

  Status Err(std::string_view reason) const { return in_.ErrorAt(line_, reason); }

  // A line of another dialect: skipped, with a warning.
  Status Skip(std::string_view what) {
    if (warnings_ != nullptr) warnings_->push_back(Located(in_.source(), line_, std::string(what) + " (skipped)"));
    return Status::OK();
  }

  Status Section(const std::vector<std::string_view>& t) {
    if (open_bone_) return Err("section " + Quote(t[0]) + " inside a bone's begin/end");
    std::string_view k = t[0];
    if (k == ":version" || k == ":documentation") section_ = kSkip;
    else if (k == ":name") { section_ = kNone; if (t.size() > 1) skeleton_->name = std::string(t[1]); }
    else if (k == ":units") section_ = kUnits;
    else if (k == ":root") {
      if (seen_root_) return Err("a second :root section");
      section_ = kRoot;
      seen_root_ = true;
    }
    else if (k == ":bonedata") section_ = kBones;
    else if (k == ":hierarchy") section_ = kHierarchy;
    else {
      section_ = kSkip;
      return Skip("unknown ASF section " + Quote(k) + ", with its lines");
    }
    return Status::OK();
  }

  Status Entry(const std::vector<std::string_view>& t) {
    switch (section_) {
      case kSkip: return Status::OK();  // free text of :documentation
      case kUnits: return Units(t);
      case kRoot: return RootEntry(t);
      case kBones: return BoneEntry(t);
      case kHierarchy: return HierarchyEntry(t);
      case kNone: break;
    }
    return Err("unexpected " + Quote(t[0]) + " outside any ASF section");
  }

  Status Numbers(const std::vector<std::string_view>& t, size_t first, double* out, size_t n) {
    if (t.size() < first + n) return Err(Quote(t[0]) + " needs " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i) {
      NumberError e = ParseDouble(t[first + i], &out[i]);
      if (e != NumberError::kOk) return Err("bad number " + Quote(t[first + i]) + " in " + Quote(t[0]));
    }
    return Status::OK();
  }

  Status Units(const std::vector<std::string_view>& t) {
    if (t[0] != "angle" && t[0] != "length" && t[0] != "mass") return Skip("unknown unit " + Quote(t[0]));
    if (t.size() != 2) return Err("expected '<unit> <value>' in :units");
    if (t[0] == "angle") {
      if (EqualsIgnoreCase(t[1], "deg") || EqualsIgnoreCase(t[1], "degree") || EqualsIgnoreCase(t[1], "degrees"))
        skeleton_->angles_in_radians = false;
      else if (EqualsIgnoreCase(t[1], "rad") || EqualsIgnoreCase(t[1], "radian") || EqualsIgnoreCase(t[1], "radians"))
        skeleton_->angles_in_radians = true;
      else return Err("unknown angle unit " + Quote(t[1]));
      return Status::OK();
    }
    double v = 0;
    MOTIONDB_RETURN_IF_ERROR(Numbers(t, 1, &v, 1));
    if (!(v > 0)) return Err("unit " + Quote(t[0]) + " must be positive");
    if (t[0] == "length") skeleton_->length_unit = v;
    return Status::OK();
  }

  Status Order(std::string_view token, std::string* out) {
    std::string upper;
    for (char c : token) upper += static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
    std::string sorted = upper;
    std::sort(sorted.begin(), sorted.end());
    if (sorted != "XYZ") return Err("bad axis order " + Quote(token) + " (a permutation of XYZ)");
    *out = upper;
    return Status::OK();
  }

  Status Dofs(const std::vector<std::string_view>& t, std::vector<Channel>* out) {
    if (!out->empty()) return Err("a second " + Quote(t[0]) + " line");
    bool seen[kChannelKinds] = {};
    for (size_t i = 1; i < t.size(); ++i) {
      std::optional<Channel> c = ParseAcclaimChannel(t[i]);
      if (!c) {
        if (EqualsIgnoreCase(t[i], "l")) return Err("the bone-length dof 'l' is not supported");
        return Err("bad dof " + Quote(t[i]));
      }
      if (seen[static_cast<int>(*c)]) return Err("duplicate dof " + Quote(t[i]));
      seen[static_cast<int>(*c)] = true;
      out->push_back(*c);
    }
    return Status::OK();
  }

  Status RootEntry(const std::vector<std::string_view>& t) {
    if (t[0] == "order") return Dofs(t, &root_.order);
    if (t[0] == "axis") {
      if (t.size() != 2) return Err("expected 'axis <order>' in :root");
      return Order(t[1], &root_.axis_order);
    }
    if (t[0] == "position") return Numbers(t, 1, root_.position.data(), 3);
    if (t[0] == "orientation") return Numbers(t, 1, root_.orientation.data(), 3);
    return Skip("unknown :root entry " + Quote(t[0]));
  }

  Status BoneEntry(const std::vector<std::string_view>& t) {
    if (t[0] == "begin") {
      if (open_bone_) return Err("'begin' inside a bone (missing 'end')");
      if (bones_.size() >= limits_.max_joints)
        return in_.LimitErrorAt(line_, "more than " + std::to_string(limits_.max_joints) + " bones");
      bones_.emplace_back();
      bones_.back().line = line_;
      open_bone_ = true;
      in_limits_ = false;
      return Status::OK();
    }
    if (!open_bone_) return Err("unexpected " + Quote(t[0]) + " outside a bone's begin/end");
    Bone& b = bones_.back();
    if (t[0] == "end") {
      open_bone_ = false;
      if (b.name.empty()) return Err("bone without a name");
      if (!b.has_direction || !b.has_length) return Err("bone " + Quote(b.name) + " lacks direction or length");
      if (by_name_.count(b.name) || b.name == "root") return Err("duplicate bone name " + Quote(b.name));
      by_name_[b.name] = bones_.size() - 1;
      return Status::OK();
    }
    // "limits (lo hi)" and its continuation lines "(lo hi)": shape only, the
    // values (often -inf/inf) play no part in playback.
    if (t[0][0] == '(' && in_limits_) return Status::OK();
    in_limits_ = false;
    if (t[0] == "id" || t[0] == "bodymass" || t[0] == "cofmass") return Status::OK();
    if (t[0] == "name") {
      if (t.size() != 2) return Err("expected 'name <bone>'");
      if (by_name_.count(std::string(t[1])) || t[1] == "root") return Err("duplicate bone name " + Quote(t[1]));
      // Names that would read back as syntax in :hierarchy or in a BVH export.
      if (t[1] == "begin" || t[1] == "end" || t[1] == "{" || std::string_view("#:(").find(t[1][0]) != std::string_view::npos)
        return Err("bone name " + Quote(t[1]) + " would be read as syntax");
      b.name = std::string(t[1]);
      return Status::OK();
    }
    if (t[0] == "direction") { b.has_direction = true; return Numbers(t, 1, b.direction.data(), 3); }
    if (t[0] == "length") { b.has_length = true; return Numbers(t, 1, &b.length, 1); }
    if (t[0] == "axis") {
      if (t.size() != 5) return Err("expected 'axis <x> <y> <z> <order>'");
      MOTIONDB_RETURN_IF_ERROR(Numbers(t, 1, b.axis.data(), 3));
      return Order(t[4], &b.axis_order);
    }
    if (t[0] == "dof") return Dofs(t, &b.dof);
    if (t[0] == "limits") {
      in_limits_ = true;
      return Status::OK();
    }
    return Skip("unknown bone entry " + Quote(t[0]));
  }

  Status HierarchyEntry(const std::vector<std::string_view>& t) {
    if (t[0] == "begin") { in_hierarchy_block_ = true; return Status::OK(); }
    if (t[0] == "end") { in_hierarchy_block_ = false; return Status::OK(); }
    if (!in_hierarchy_block_) return Err("unexpected " + Quote(t[0]) + " outside :hierarchy begin/end");
    std::string parent(t[0]);
    if (parent != "root" && !by_name_.count(parent)) return Err("unknown bone " + Quote(t[0]) + " in :hierarchy");
    for (size_t i = 1; i < t.size(); ++i) {
      std::string child(t[i]);
      auto it = by_name_.find(child);
      if (it == by_name_.end()) return Err("unknown bone " + Quote(t[i]) + " in :hierarchy");
      if (parent_of_.count(child)) return Err("bone " + Quote(t[i]) + " has two parents");
      parent_of_[child] = parent;
      children_[parent].push_back(it->second);
    }
    return Status::OK();
  }

  Status Build() {
    line_ = in_.line();
    if (!seen_root_) return Err("no :root section");
    Joint root;
    root.name = "root";
    root.offset = root_.position;
    root.channels = ReverseRotationOrder(root_.order);
    root.axis = root_.orientation;
    root.axis_order = ReverseAxisOrder(root_.axis_order);
    skeleton_->joints.push_back(std::move(root));
    // Depth-first from the root; (bone index, parent joint, depth).
    struct Item { size_t bone; int parent; size_t depth; };
    std::vector<Item> stack;
    PushChildren("root", 0, 1, &stack);
    while (!stack.empty()) {
      Item item = stack.back();
      stack.pop_back();
      if (item.depth > limits_.max_depth)
        return in_.LimitErrorAt(line_, "bones nested deeper than " + std::to_string(limits_.max_depth));
      const Bone& b = bones_[item.bone];
      Joint j;
      j.name = b.name;
      j.parent = item.parent;
      if (item.parent > 0) j.offset = BoneVector(bones_[joint_bone_[static_cast<size_t>(item.parent)]]);
      j.channels = ReverseRotationOrder(b.dof);
      j.axis = b.axis;
      j.axis_order = ReverseAxisOrder(b.axis_order);
      if (!children_.count(b.name)) j.end_site = BoneVector(b);
      for (double v : BoneVector(b))
        if (!std::isfinite(v)) return in_.ErrorAt(b.line, "bone " + Quote(b.name) + ": direction * length overflows");
      skeleton_->joints.push_back(std::move(j));
      joint_bone_.resize(skeleton_->joints.size());
      joint_bone_.back() = item.bone;
      PushChildren(b.name, static_cast<int>(skeleton_->joints.size() - 1), item.depth + 1, &stack);
    }
    for (const Bone& b : bones_)
      if (!parent_of_.count(b.name)) return in_.ErrorAt(b.line, "bone " + Quote(b.name) + " is not in :hierarchy");
    // Every bone has one parent and all parents are known, so a bone the
    // depth-first walk did not reach lies on a cycle.
    if (skeleton_->joints.size() != bones_.size() + 1) return Err(":hierarchy has a cycle");
    return Status::OK();
  }

  template <typename Stack>
  void PushChildren(const std::string& parent, int joint, size_t depth, Stack* stack) {
    auto it = children_.find(parent);
    if (it == children_.end()) return;
    // Reversed so the first listed child is written first.
    for (auto c = it->second.rbegin(); c != it->second.rend(); ++c) stack->push_back({*c, joint, depth});
  }

  static std::array<double, 3> BoneVector(const Bone& b) {
    return {b.direction[0] * b.length, b.direction[1] * b.length, b.direction[2] * b.length};
  }

  TextScanner in_;
  const ImportLimits& limits_;
  ImportWarnings* warnings_;
  Skeleton* skeleton_ = nullptr;
  size_t line_ = 1;
  SectionKind section_ = kNone;
  bool open_bone_ = false, in_limits_ = false, in_hierarchy_block_ = false, seen_root_ = false;
  Root root_;
  std::vector<Bone> bones_;
  std::unordered_map<std::string, size_t> by_name_;
  std::unordered_map<std::string, std::string> parent_of_;
  std::unordered_map<std::string, std::vector<size_t>> children_;
  std::vector<size_t> joint_bone_{0};  // the bone of each joint (joint 0: none)
};

}  // namespace

Status ReadAsf(std::string_view text, std::string_view source, const ImportLimits& limits,
               Skeleton* out, ImportWarnings* warnings) {
  AsfParser parser(text, source, limits, warnings);
  return parser.Parse(out);
}

}  // namespace motiondb::io
