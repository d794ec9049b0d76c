// The Acclaim (ASF/AMC) conventions, and how motiondb stores them.
//
// Acclaim lists Euler angles in the order they are *applied*: dof "rx ry rz" and
// axis "XYZ" mean x first, i.e. the matrix Rz * Ry * Rx (column vectors), as in
// CMU's own viewer. motiondb composes in listed order the other way round
// (motion.h: channels "Z X Y" are Rz * Rx * Ry; rotation.h EulerRotation), like
// BVH. So ReadAsf stores each joint's rotation channels and its axis order
// reversed, and ReadAmc permutes each line's values to match; LocalRotation
// then yields C * R(dof) * C^-1 exactly as Acclaim defines it. Position
// channels keep their slots. The reversal is its own inverse, so WriteAsf and
// WriteAmc apply the same maps to give back the file's order.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/motion.h"

namespace motiondb::io {

// `channels` with the rotation channels reversed among their own slots
// ([TX TY TZ RX RY RZ] <-> [TX TY TZ RZ RY RX]).
std::vector<Channel> ReverseRotationOrder(std::span<const Channel> channels);

// For each channel of a file line, the slot it takes in the stored order.
std::vector<size_t> AcclaimSlots(std::span<const Channel> channels);

// "XYZ" <-> "ZYX".
std::string ReverseAxisOrder(std::string_view order);

// An Acclaim dof or root-order token ("rx", "TX", ...), case-insensitive;
// nullopt when it is not one of the six.
std::optional<Channel> ParseAcclaimChannel(std::string_view token);
// "rx" ... "tz" for writing.
std::string_view AcclaimChannelName(Channel c, bool upper);

}  // namespace motiondb::io
