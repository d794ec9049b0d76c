// Small pattern libraries for the scoring tests: 2-d representatives.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <utility>

#include "engine/pattern/pattern_library.h"

namespace motiondb::query::testing_util {

// A library of one pattern per point, in order (pattern i at points[i]).
inline pattern::PatternLibrary LibraryOf(std::initializer_list<std::pair<float, float>> points) {
  pattern::PatternLibrary lib(2);
  for (const auto& [x, y] : points) {
    pattern::Pattern p;
    p.representative = Eigen::Vector2f(x, y);
    EXPECT_TRUE(lib.Add(p).ok());
  }
  return lib;
}

}  // namespace motiondb::query::testing_util
