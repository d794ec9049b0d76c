#include "segment/procrustes.h"

#include <Eigen/Dense>

namespace motiondb::segment::testing {

double ProcrustesResidual(const Eigen::MatrixXf& af, const Eigen::MatrixXf& bf) {
  Eigen::MatrixXd a = af.cast<double>(), b = bf.cast<double>();
  a.rowwise() -= a.colwise().mean();
  b.rowwise() -= b.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a.transpose() * b, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd q = svd.matrixU() * svd.matrixV().transpose();
  return (a * q - b).norm() / b.norm();
}

}  // namespace motiondb::segment::testing
