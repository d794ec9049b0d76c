#include "format/channel_codec.h"

#include <algorithm>
#include <bit>

#include "format/bit_stream.h"
#include "format/decimal_model.h"
#include "format/decimal_plan.h"
#include "format/varint.h"

namespace motiondb::format {
namespace {

// Raw mode's estimated bits per value, to compare with a decimal plan: of the
// 4 XOR-delta bytes, the sign/exponent byte of a smooth signal is nearly
// always 0 and zstd removes it, the three mantissa bytes are noise it cannot.
constexpr uint64_t kRawBitsPerValue = 24;

uint32_t Bits(float v) { return std::bit_cast<uint32_t>(v); }

bool IsConstant(std::span<const float> column) {
  return std::all_of(column.begin(), column.end(),
                     [&](float v) { return Bits(v) == Bits(column.front()); });
}

void AppendDecimal(const DecimalPlan& plan, ChannelStreams* s) {
  s->descriptors.push_back(static_cast<char>(ChannelMode::kDecimal));
  s->descriptors.push_back(static_cast<char>(plan.order));
  DecimalPredictor predictor(plan.order);
  BitWriter bits(&s->bits);
  int previous_d = 0;
  for (const DecimalValue& v : plan.values) {
    if (v.escaped) {
      s->exponents.push_back(0);
      s->lengths.push_back(static_cast<char>(kEscapeSymbol));
      continue;
    }
    s->exponents.push_back(static_cast<char>(static_cast<int8_t>(v.d - previous_d)));
    previous_d = v.d;
    // Wrapping subtraction: the decoder's wrapping addition inverts it exactly.
    const uint64_t residual =
        static_cast<uint64_t>(v.k) - static_cast<uint64_t>(predictor.Predict(v.d));
    const uint64_t z = ZigZagEncode(static_cast<int64_t>(residual));
    const int length = std::bit_width(z);
    s->lengths.push_back(static_cast<char>(length));
    if (length > 1) bits.Write(z, length - 1);  // the leading 1 is implied by the length
    predictor.Push(v.k, v.d);
  }
  bits.Finish();  // each channel's bits start on a byte boundary
}

void AppendEscapes(const DecimalPlan& plan, std::span<const float> column, ChannelStreams* s) {
  for (size_t f = 0; f < column.size(); ++f) {
    if (plan.values[f].escaped) PutFixed32(&s->escapes, Bits(column[f]));
  }
}

// Byte plane j holds byte j of bits[f] ^ bits[f-1] for every frame: the
// high planes of a slowly varying signal are runs of zeros.
void AppendRaw(std::span<const float> column, ChannelStreams* s) {
  s->descriptors.push_back(static_cast<char>(ChannelMode::kRaw));
  for (int plane = 0; plane < 4; ++plane) {
    uint32_t previous = 0;
    for (float v : column) {
      s->raw.push_back(static_cast<char>((Bits(v) ^ previous) >> (8 * plane)));
      previous = Bits(v);
    }
  }
}

}  // namespace

void EncodeChannel(std::span<const float> column, ChannelStreams* streams,
                   FrameChunkStats* stats) {
  if (!column.empty() && IsConstant(column)) {
    streams->descriptors.push_back(static_cast<char>(ChannelMode::kConstant));
    PutFixed32(&streams->descriptors, Bits(column.front()));
    ++stats->constant_channels;
    return;
  }
  std::optional<DecimalPlan> plan = PlanDecimalChannel(column);
  if (plan && plan->cost_bits <= kRawBitsPerValue * column.size()) {
    AppendDecimal(*plan, streams);
    AppendEscapes(*plan, column, streams);
    ++stats->decimal_channels;
    stats->escaped_values += plan->escapes;
    return;
  }
  AppendRaw(column, streams);
  ++stats->raw_channels;
}

Status SplitDescriptors(std::string_view payload, uint32_t channel_count,
                        std::string_view* descriptors, std::string_view* rest,
                        DescriptorCounts* counts) {
  *counts = DescriptorCounts{};
  size_t pos = 0;
  for (uint32_t c = 0; c < channel_count; ++c) {
    if (pos >= payload.size()) return Status::Corruption("frame chunk: descriptors truncated");
    switch (static_cast<ChannelMode>(payload[pos])) {
      case ChannelMode::kConstant: pos += 1 + 4; break;
      case ChannelMode::kDecimal: pos += 1 + 1, ++counts->decimal; break;
      case ChannelMode::kRaw: pos += 1, ++counts->raw; break;
      default:
        return Status::Corruption("frame chunk: channel " + std::to_string(c) +
                                  " has unknown mode " +
                                  std::to_string(static_cast<uint8_t>(payload[pos])));
    }
  }
  if (pos > payload.size()) return Status::Corruption("frame chunk: descriptors truncated");
  *descriptors = payload.substr(0, pos);
  *rest = payload.substr(pos);
  return Status::OK();
}

Status ChannelStreamReader::Open(const ChannelStreamViews& streams, uint32_t frame_count,
                                 uint32_t channel_count, ChannelStreamReader* reader) {
  std::string_view descriptors, rest;
  DescriptorCounts counts;
  MOTIONDB_RETURN_IF_ERROR(
      SplitDescriptors(streams.descriptors, channel_count, &descriptors, &rest, &counts));
  if (!rest.empty()) return Status::Corruption("frame chunk: trailing bytes after the descriptors");
  const uint64_t per_value_bytes = counts.decimal * frame_count;  // exponents, and lengths
  if (streams.exponents.size() != per_value_bytes || streams.lengths.size() != per_value_bytes ||
      streams.raw.size() != counts.raw * frame_count * 4) {
    return Status::Corruption("frame chunk: stream sizes do not match the descriptors");
  }
  reader->frame_count_ = frame_count;
  reader->descriptors_ = descriptors;
  reader->exponents_ = streams.exponents;
  reader->lengths_ = streams.lengths;
  reader->bits_ = streams.bits;
  reader->raw_ = streams.raw;
  reader->escapes_ = streams.escapes;
  return Status::OK();
}

Status ChannelStreamReader::DecodeChannel(std::span<float> frames, size_t channel, size_t stride) {
  const auto mode = static_cast<ChannelMode>(descriptors_[0]);
  descriptors_.remove_prefix(1);
  if (mode == ChannelMode::kConstant) {
    uint32_t bits = 0;
    GetFixed32(&descriptors_, &bits);  // length checked by SplitDescriptors
    const float v = std::bit_cast<float>(bits);
    for (uint32_t f = 0; f < frame_count_; ++f) frames[channel + f * stride] = v;
    return Status::OK();
  }
  if (mode == ChannelMode::kDecimal) {
    const int order = static_cast<uint8_t>(descriptors_[0]);
    descriptors_.remove_prefix(1);
    if (order > DecimalPredictor::kMaxOrder) {
      return Status::Corruption("frame chunk: predictor order " + std::to_string(order));
    }
    return DecodeDecimal(order, frames, channel, stride);
  }
  return DecodeRaw(frames, channel, stride);
}

Status ChannelStreamReader::DecodeDecimal(int order, std::span<float> frames, size_t channel,
                                          size_t stride) {
  DecimalPredictor predictor(order);
  BitReader bits(bits_);
  int d = 0;
  for (uint32_t f = 0; f < frame_count_; ++f) {
    const auto length = static_cast<uint8_t>(lengths_[f]);
    if (length == kEscapeSymbol) {
      uint32_t raw_bits = 0;
      if (!GetFixed32(&escapes_, &raw_bits)) {
        return Status::Corruption("frame chunk: escapes truncated");
      }
      frames[channel + f * stride] = std::bit_cast<float>(raw_bits);
      continue;
    }
    if (length > kMaxResidualBits) {
      return Status::Corruption("frame chunk: residual length " + std::to_string(length));
    }
    d += static_cast<int8_t>(exponents_[f]);
    if (d > kMaxDecimalExponent || d < -kMaxDecimalExponent) {
      return Status::Corruption("frame chunk: decimal exponent " + std::to_string(d));
    }
    uint64_t z = length > 0 ? 1 : 0;
    if (length > 1) {
      uint64_t low = 0;
      if (!bits.Read(length - 1, &low)) return Status::Corruption("frame chunk: bits truncated");
      z = (z << (length - 1)) | low;
    }
    const int64_t k = static_cast<int64_t>(static_cast<uint64_t>(predictor.Predict(d)) +
                                           static_cast<uint64_t>(ZigZagDecode(z)));
    if (!DecimalToFloat(k, d, &frames[channel + f * stride])) {
      return Status::Corruption("frame chunk: decimal value out of float range");
    }
    predictor.Push(k, d);
  }
  // The channel's bits end on a byte boundary; the next channel's follow.
  bits_.remove_prefix(bits.consumed_bytes());
  exponents_.remove_prefix(frame_count_);
  lengths_.remove_prefix(frame_count_);
  return Status::OK();
}

Status ChannelStreamReader::DecodeRaw(std::span<float> frames, size_t channel, size_t stride) {
  // Open() sized the raw stream to 4 planes per raw channel.
  const auto* planes = reinterpret_cast<const uint8_t*>(raw_.data());
  uint32_t previous = 0;
  for (uint32_t f = 0; f < frame_count_; ++f) {
    uint32_t delta = 0;
    for (int plane = 0; plane < 4; ++plane) {
      delta |= uint32_t{planes[plane * size_t{frame_count_} + f]} << (8 * plane);
    }
    previous ^= delta;
    frames[channel + f * stride] = std::bit_cast<float>(previous);
  }
  raw_.remove_prefix(size_t{frame_count_} * 4);
  return Status::OK();
}

Status ChannelStreamReader::Finish() const {
  if (!descriptors_.empty() || !exponents_.empty() || !lengths_.empty() || !bits_.empty() ||
      !raw_.empty() || !escapes_.empty()) {
    return Status::Corruption("frame chunk: trailing bytes in the payload");
  }
  return Status::OK();
}

}  // namespace motiondb::format
