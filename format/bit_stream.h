// Little-endian bit packing for the frame codec's residual bits: values of up
// to 64 bits are appended least significant bit first, bytes fill from bit 0.
//
// BitWriter appends to a caller-owned std::string (Finish() flushes the last
// partial byte, zero-padded). BitReader reads from a string_view it does not
// own and returns false instead of reading past the end, so a decoder turns a
// short stream into Status::Corruption. Header-only: both sit on hot paths.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

namespace motiondb::format {

class BitWriter {
 public:
  explicit BitWriter(std::string* out) : out_(out) {}

  // Appends the low `count` bits of `bits` (count <= 64; higher bits ignored).
  void Write(uint64_t bits, int count) {
    for (int done = 0; done < count;) {
      const int take = std::min(count - done, 64 - used_);
      const uint64_t chunk = take == 64 ? bits : (bits >> done) & ((uint64_t{1} << take) - 1);
      acc_ |= take == 64 ? chunk : chunk << used_;
      used_ += take;
      done += take;
      if (used_ == 64) Flush();
    }
  }

  void Finish() {
    while (used_ > 0) {
      out_->push_back(static_cast<char>(acc_));
      acc_ >>= 8;
      used_ = used_ > 8 ? used_ - 8 : 0;
    }
    acc_ = 0;
  }

 private:
  void Flush() {
    for (int i = 0; i < 8; ++i) out_->push_back(static_cast<char>(acc_ >> (8 * i)));
    acc_ = 0;
    used_ = 0;
  }

  std::string* out_;
  uint64_t acc_ = 0;
  int used_ = 0;  // bits of acc_ in use
};

class BitReader {
 public:
  explicit BitReader(std::string_view in) : in_(in) {}

  // Reads `count` bits (count <= 64) into *bits; false when the stream ends.
  bool Read(int count, uint64_t* bits) {
    uint64_t result = 0;
    for (int done = 0; done < count;) {
      if (available_ == 0 && !Refill()) return false;
      const int take = std::min(count - done, available_);
      const uint64_t chunk = take == 64 ? acc_ : acc_ & ((uint64_t{1} << take) - 1);
      result |= chunk << done;
      acc_ = take == 64 ? 0 : acc_ >> take;
      available_ -= take;
      done += take;
    }
    bits_read_ += static_cast<uint64_t>(count);
    *bits = result;
    return true;
  }

  // Bytes holding the bits read so far (the last one possibly in part).
  size_t consumed_bytes() const { return static_cast<size_t>((bits_read_ + 7) / 8); }

 private:
  bool Refill() {
    if (pos_ == in_.size()) return false;
    size_t n = 0;
    acc_ = 0;
    for (; n < 8 && pos_ < in_.size(); ++n, ++pos_) {
      acc_ |= uint64_t{static_cast<uint8_t>(in_[pos_])} << (8 * n);
    }
    available_ = static_cast<int>(8 * n);
    return true;
  }

  std::string_view in_;
  size_t pos_ = 0;
  uint64_t acc_ = 0;
  int available_ = 0;
  uint64_t bits_read_ = 0;
};

}  // namespace motiondb::format
