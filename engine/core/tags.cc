// TagsMatch (motiondb/options.h).
#include "motiondb/options.h"

namespace motiondb {

bool TagsMatch(const Tags& tags, const Tags& where) {
  for (const auto& [key, value] : where) {
    bool found = false;
    for (const auto& [k, v] : tags) found = found || (k == key && v == value);
    if (!found) return false;
  }
  return true;
}

}  // namespace motiondb
