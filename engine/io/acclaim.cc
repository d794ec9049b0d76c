#include "engine/io/acclaim.h"

#include <algorithm>

#include "engine/io/text_scanner.h"

namespace motiondb::io {

std::vector<Channel> ReverseRotationOrder(std::span<const Channel> channels) {
  std::vector<Channel> out(channels.begin(), channels.end());
  std::vector<size_t> rotation_slots;
  for (size_t i = 0; i < out.size(); ++i)
    if (IsRotation(out[i])) rotation_slots.push_back(i);
  for (size_t a = 0, b = rotation_slots.size(); a + 1 < b; ++a, --b)
    std::swap(out[rotation_slots[a]], out[rotation_slots[b - 1]]);
  return out;
}

std::vector<size_t> AcclaimSlots(std::span<const Channel> channels) {
  std::vector<size_t> slots(channels.size());
  std::vector<size_t> rotation_slots;
  for (size_t i = 0; i < channels.size(); ++i) {
    slots[i] = i;
    if (IsRotation(channels[i])) rotation_slots.push_back(i);
  }
  for (size_t k = 0; k < rotation_slots.size(); ++k)
    slots[rotation_slots[k]] = rotation_slots[rotation_slots.size() - 1 - k];
  return slots;
}

std::string ReverseAxisOrder(std::string_view order) { return std::string(order.rbegin(), order.rend()); }

std::optional<Channel> ParseAcclaimChannel(std::string_view token) {
  static constexpr std::string_view kNames[kChannelKinds] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  for (int c = 0; c < kChannelKinds; ++c)
    if (EqualsIgnoreCase(token, kNames[c])) return static_cast<Channel>(c);
  return std::nullopt;
}

std::string_view AcclaimChannelName(Channel c, bool upper) {
  static constexpr std::string_view kLower[kChannelKinds] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  static constexpr std::string_view kUpper[kChannelKinds] = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
  return (upper ? kUpper : kLower)[static_cast<int>(c) % kChannelKinds];
}

}  // namespace motiondb::io
