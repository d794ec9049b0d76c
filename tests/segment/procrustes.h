// Comparing two embeddings that may differ by a rotation, reflection and
// translation (eigenvectors carry no sign, equal eigenvalues no axes).
#pragma once

#include <Eigen/Core>

namespace motiondb::segment::testing {

// || A Q - B ||_F / || B ||_F after centring both, for the orthogonal Q that
// minimises it (orthogonal Procrustes via the SVD of A^T B). 0 = identical shape.
// REQUIRES: same size.
double ProcrustesResidual(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b);

}  // namespace motiondb::segment::testing
