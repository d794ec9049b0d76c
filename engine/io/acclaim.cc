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
  // A switch rather than a table picked by a conditional: g++ 12 at -O0 with
  // the sanitizers mis-read that table (every name came out "tx").
  switch (c) {
    case Channel::kXposition: return upper ? "TX" : "tx";
    case Channel::kYposition: return upper ? "TY" : "ty";
    case Channel::kZposition: return upper ? "TZ" : "tz";
    case Channel::kXrotation: return upper ? "RX" : "rx";
    case Channel::kYrotation: return upper ? "RY" : "ry";
    case Channel::kZrotation: return upper ? "RZ" : "rz";
  }
  return upper ? "TX" : "tx";
}

}  // namespace motiondb::io
