// Brute-force DTW k-NN for scale_bench: the exhaustive baseline motiondb's
// indexed queries are compared against. Add() keeps one feature matrix per
// sequence (the "index" of brute force: it costs memory and preparation but no
// clustering); Query() runs DTW from the query to every kept sequence, with
// early abandoning against the k-th best so far, and returns the k nearest.
//
// Errors: Add and Query return the body-mapping or feature-extraction error of
// a capture that does not map onto the human body. Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::bench {

struct Neighbour {
  uint64_t id = 0;
  float cost = 0;
};

class BruteForceKnn {
 public:
  Status Add(uint64_t id, const Motion& motion);
  // The k nearest kept sequences other than `exclude`, nearest first.
  Status Query(const Motion& motion, uint64_t exclude, size_t k, std::vector<Neighbour>* out) const;
  size_t size() const { return ids_.size(); }

 private:
  std::vector<uint64_t> ids_;
  std::vector<Eigen::MatrixXf> features_;
};

}  // namespace motiondb::bench
