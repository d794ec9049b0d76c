// A file compiled into the binary (cmake/motiondb_embed.cmake): the font the
// pictures are lettered in, the web page and the three.js it runs.
#pragma once

#include <string_view>

namespace motiondb {

struct EmbeddedFile {
  std::string_view name;   // as given to motiondb_embed (a URL path for the web page)
  std::string_view bytes;
};

}  // namespace motiondb
