// Encoders for the raster pictures: PNG (libpng) and animated GIF (giflib),
// and a PNG decoder for tests and screenshot checks.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motiondb/status.h"
#include "tools/view/canvas.h"

namespace motiondb::view {

// A PNG of `image` (8-bit RGB) appended to nothing: *out is replaced.
Status EncodePng(const Image& image, std::string* out);

// Reads a PNG (any colour type) as 8-bit RGB.
Status DecodePng(std::string_view bytes, Image* out);

// An animated GIF that loops forever, `delay_cs` hundredths of a second per
// frame. Every frame must have the first one's size. One palette of at most
// 256 colours serves all frames: the most frequent colours (at 5 bits per
// channel) of all of them, each pixel then mapped to its nearest entry —
// right for flat-coloured figures, whose few colours and their anti-aliased
// edges fit in 256.
Status EncodeGif(const std::vector<Image>& frames, int delay_cs, std::string* out);

}  // namespace motiondb::view
