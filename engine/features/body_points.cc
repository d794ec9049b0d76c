#include "engine/features/body_points.h"

#include <string>

#include "engine/features/landmark_kinematics.h"

namespace motiondb::features {

namespace {

using body::Landmark;

// An optional joint closer than this fraction of its bone's neighbour length to
// the joint it should be apart from is a placeholder (CMU puts lclavicle and
// lowerneck exactly on thorax; Bandai's end sites have zero offsets). Real
// anatomical segments are far longer: the smallest one used, the hand or the
// toe, is ~40% of the forearm or shin, so 10% separates the two cases with a
// 4x margin on any body size.
constexpr double kPlaceholderFraction = 0.10;

// How far below a wrist or ankle to look for the joints that give the hand's or
// foot's direction: the children and grandchildren cover "hand -> fingers" and
// "wrist(0 offset) -> hand -> fingers" layouts without posing whole finger chains.
constexpr int kEndSearchDepth = 2;

}  // namespace

// Chooses each point's recipe from the skeleton and frame 0's pose.
class PointResolver {
 public:
  PointResolver(const Skeleton& s, const body::BodyMap& map, BodyPoints* out)
      : s_(s), map_(map), out_(out) {}

  Status Validate() const {
    const int n = static_cast<int>(s_.joints.size());
    for (int i = 0; i < body::kLandmarkCount; ++i) {
      const Landmark l = static_cast<Landmark>(i);
      const int j = map_.landmarks[static_cast<size_t>(i)];
      if (j >= n || (j < 0 && !body::IsOptional(l)))
        return Status::InvalidArgument("features: landmark " + std::string(body::LandmarkName(l)) +
                                       " has no valid joint (index " + std::to_string(j) + ")");
    }
    return Status::OK();
  }

  // Joints whose poses the recipes may read.
  std::vector<int> Targets() const {
    std::vector<int> t;
    for (int j : map_.landmarks)
      if (j >= 0) t.push_back(j);
    for (Landmark l : {Landmark::kLeftHand, Landmark::kRightHand, Landmark::kLeftFoot,
                       Landmark::kRightFoot})
      AppendDescendants(map_.landmark(l), kEndSearchDepth, &t);
    return t;
  }

  Status Resolve(const LandmarkKinematics& fk) {
    auto& r = out_->recipes_;
    auto joint = [&](Landmark l) { return Recipe{{map_.landmark(l), false, 1.0}}; };
    auto pos = [&](Landmark l) { return fk.position(map_.landmark(l)); };
    r[P(Point::kPelvis)] = joint(Landmark::kPelvis);
    r[P(Point::kChest)] = joint(Landmark::kChest);
    r[P(Point::kHead)] = joint(Landmark::kHead);
    MOTIONDB_RETURN_IF_ERROR(RequireLength(pos(Landmark::kChest) - pos(Landmark::kPelvis), "spine"));
    MOTIONDB_RETURN_IF_ERROR(RequireLength(pos(Landmark::kHead) - pos(Landmark::kChest), "neck"));

    // Neck: a real joint between chest and head, else their midpoint, so that
    // chest->neck and neck->head both read as the neck's direction.
    const double neck_span = (pos(Landmark::kHead) - pos(Landmark::kChest)).norm();
    const int neck = map_.landmark(Landmark::kNeck);
    if (neck >= 0 && Apart(fk.position(neck), pos(Landmark::kChest), neck_span) &&
        Apart(fk.position(neck), pos(Landmark::kHead), neck_span)) {
      r[P(Point::kNeck)] = joint(Landmark::kNeck);
    } else {
      r[P(Point::kNeck)] = {{map_.landmark(Landmark::kChest), false, 0.5},
                            {map_.landmark(Landmark::kHead), false, 0.5}};
    }
    MOTIONDB_RETURN_IF_ERROR(ResolveArm(fk, true));
    MOTIONDB_RETURN_IF_ERROR(ResolveArm(fk, false));
    MOTIONDB_RETURN_IF_ERROR(ResolveLeg(fk, true));
    MOTIONDB_RETURN_IF_ERROR(ResolveLeg(fk, false));
    return Status::OK();
  }

 private:
  using Recipe = BodyPoints::Recipe;
  static size_t P(Point p) { return static_cast<size_t>(p); }

  static bool Apart(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double reference) {
    return (a - b).norm() >= kPlaceholderFraction * reference;
  }

  static Status RequireLength(const Eigen::Vector3d& v, const char* what) {
    if (!(v.norm() > 0.0))  // also refuses NaN
      return Status::InvalidArgument(std::string("features: the ") + what + " has zero length");
    return Status::OK();
  }

  void AppendDescendants(int joint, int depth, std::vector<int>* out) const {
    if (joint < 0 || depth == 0) return;
    for (size_t c = static_cast<size_t>(joint) + 1; c < s_.joints.size(); ++c) {
      if (s_.joints[c].parent != joint) continue;
      out->push_back(static_cast<int>(c));
      AppendDescendants(static_cast<int>(c), depth - 1, out);
    }
  }

  // The centroid of the points (joints and end sites) just below `joint` that
  // are not placeholders on top of it; empty when there are none.
  Recipe EndCentroid(const LandmarkKinematics& fk, int joint, double reference) const {
    std::vector<int> nearby = {joint};
    AppendDescendants(joint, kEndSearchDepth, &nearby);
    std::vector<BodyPoints::Term> terms;
    const Eigen::Vector3d origin = fk.position(joint);
    for (size_t i = 0; i < nearby.size(); ++i) {
      const int j = nearby[i];
      if (i > 0 && Apart(fk.position(j), origin, reference)) terms.push_back({j, false, 1.0});
      if (s_.joints[static_cast<size_t>(j)].end_site && Apart(fk.EndSite(j), origin, reference))
        terms.push_back({j, true, 1.0});
    }
    for (auto& t : terms) t.weight = 1.0 / static_cast<double>(terms.size());
    return terms;
  }

  Status ResolveArm(const LandmarkKinematics& fk, bool left) {
    auto& r = out_->recipes_;
    const int clavicle = map_.landmark(left ? Landmark::kLeftClavicle : Landmark::kRightClavicle);
    const int shoulder = map_.landmark(left ? Landmark::kLeftUpperArm : Landmark::kRightUpperArm);
    const int elbow = map_.landmark(left ? Landmark::kLeftForearm : Landmark::kRightForearm);
    const int wrist = map_.landmark(left ? Landmark::kLeftHand : Landmark::kRightHand);
    const double upper = (fk.position(elbow) - fk.position(shoulder)).norm();
    const double fore = (fk.position(wrist) - fk.position(elbow)).norm();
    MOTIONDB_RETURN_IF_ERROR(RequireLength(fk.position(elbow) - fk.position(shoulder), "upper arm"));
    MOTIONDB_RETURN_IF_ERROR(RequireLength(fk.position(wrist) - fk.position(elbow), "forearm"));

    const bool real_clavicle =
        clavicle >= 0 && Apart(fk.position(shoulder), fk.position(clavicle), upper);
    const int root = real_clavicle ? clavicle : map_.landmark(Landmark::kChest);
    const Point base = left ? Point::kLeftArmRoot : Point::kRightArmRoot;
    r[P(base)] = {{root, false, 1.0}};
    r[P(base) + 1] = {{shoulder, false, 1.0}};
    r[P(base) + 2] = {{elbow, false, 1.0}};
    r[P(base) + 3] = {{wrist, false, 1.0}};
    Recipe hand = EndCentroid(fk, wrist, fore);
    // No hand bones: read the wrist as straight, continuing the forearm.
    if (hand.empty()) hand = {{wrist, false, 2.0}, {elbow, false, -1.0}};
    r[P(base) + 4] = hand;
    return Status::OK();
  }

  Status ResolveLeg(const LandmarkKinematics& fk, bool left) {
    auto& r = out_->recipes_;
    const int hip = map_.landmark(left ? Landmark::kLeftThigh : Landmark::kRightThigh);
    const int knee = map_.landmark(left ? Landmark::kLeftShin : Landmark::kRightShin);
    const int ankle = map_.landmark(left ? Landmark::kLeftFoot : Landmark::kRightFoot);
    const int toe = map_.landmark(left ? Landmark::kLeftToe : Landmark::kRightToe);
    MOTIONDB_RETURN_IF_ERROR(RequireLength(fk.position(knee) - fk.position(hip), "thigh"));
    MOTIONDB_RETURN_IF_ERROR(RequireLength(fk.position(ankle) - fk.position(knee), "shin"));
    const double shin = (fk.position(ankle) - fk.position(knee)).norm();

    const Point base = left ? Point::kLeftHip : Point::kRightHip;
    r[P(base)] = {{hip, false, 1.0}};
    r[P(base) + 1] = {{knee, false, 1.0}};
    r[P(base) + 2] = {{ankle, false, 1.0}};
    Recipe toe_recipe;
    if (toe >= 0 && Apart(fk.position(toe), fk.position(ankle), shin))
      toe_recipe = {{toe, false, 1.0}};
    else
      toe_recipe = EndCentroid(fk, ankle, shin);
    out_->toe_resolved_[left ? 0 : 1] = !toe_recipe.empty();
    if (toe_recipe.empty()) toe_recipe = {{ankle, false, 1.0}};  // unused; see toe_resolved
    r[P(base) + 3] = toe_recipe;
    return Status::OK();
  }

  const Skeleton& s_;
  const body::BodyMap& map_;
  BodyPoints* out_;
};

Status BodyPoints::Resolve(const Motion& motion, const body::BodyMap& map) {
  PointResolver resolver(motion.skeleton, map, this);
  MOTIONDB_RETURN_IF_ERROR(resolver.Validate());
  frames_ = motion.frame_count;
  positions_.clear();
  if (frames_ == 0) return Status::OK();

  LandmarkKinematics fk;
  const std::vector<int> targets = resolver.Targets();
  fk.Init(motion.skeleton, targets);
  posed_joint_count_ = fk.posed_joint_count();
  // Bone lengths are the same in every frame, so frame 0 decides the recipes.
  fk.Compute(motion.frame(0));
  MOTIONDB_RETURN_IF_ERROR(resolver.Resolve(fk));

  positions_.resize(static_cast<size_t>(frames_) * kPointCount);
  for (uint32_t f = 0; f < frames_; ++f) {
    fk.Compute(motion.frame(f));
    Eigen::Vector3d* row = &positions_[static_cast<size_t>(f) * kPointCount];
    for (int p = 0; p < kPointCount; ++p) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const Term& t : recipes_[static_cast<size_t>(p)])
        sum += t.weight * (t.end_site ? fk.EndSite(t.joint) : fk.position(t.joint));
      row[p] = sum;
    }
  }
  return Status::OK();
}

}  // namespace motiondb::features
