#include "visatec/classify/output_code.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace visatec::classify {

OutputCode::OutputCode(CodeKind kind, int classes) : kind_(kind), classes_(classes) {
  if (classes < 2) throw std::invalid_argument("classify::OutputCode: " + std::to_string(classes) + " classes");
  if (kind == CodeKind::OneHot) {
    outputs_ = classes;
    codes_ = Eigen::MatrixXd::Identity(classes, classes);
    return;
  }
  // Two classes: 0 and 1 on one neuron. More: k + 1 in binary.
  const int offset = classes == 2 ? 0 : 1;
  outputs_ = 1;
  while ((1 << outputs_) < classes + offset) ++outputs_;
  codes_.setZero(classes, outputs_);
  for (int k = 0; k < classes; ++k)
    for (int b = 0; b < outputs_; ++b) codes_(k, b) = ((k + offset) >> b) & 1;
}

Eigen::VectorXd OutputCode::code(int k) const { return codes_.row(k).transpose(); }

Eigen::MatrixXd OutputCode::targets(const Eigen::VectorXi& labels) const {
  Eigen::MatrixXd t(labels.size(), outputs_);
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    if (labels(i) < 0 || labels(i) >= classes_)
      throw std::invalid_argument("classify::OutputCode: label " + std::to_string(labels(i)) + " of " +
                                  std::to_string(classes_) + " classes");
    t.row(i) = codes_.row(labels(i));
  }
  return t;
}

OutputCode::Decision OutputCode::decide(const Eigen::VectorXd& y) const {
  Decision d;
  Eigen::Index best = 0;
  if (kind_ == CodeKind::OneHot) {
    y.maxCoeff(&best);
    // Ties (equal outputs) do not name a class.
    int tops = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) tops += y(k) == y(best);
    d.decided = tops == 1;
  } else {
    (codes_.rowwise() - y.transpose()).rowwise().squaredNorm().minCoeff(&best);
    d.decided = true;
    for (Eigen::Index b = 0; b < y.size(); ++b) d.decided = d.decided && ((y(b) > 0.5) == (codes_(best, b) > 0.5));
  }
  d.label = int(best);
  const double deviation = (y - codes_.row(best).transpose()).cwiseAbs().maxCoeff();
  d.confidence = std::clamp(1.0 - 2.0 * deviation, 0.0, 1.0);
  return d;
}

bool OutputCode::correct(const Eigen::VectorXd& y, int label) const {
  const Decision d = decide(y);
  return d.decided && d.label == label;
}

}  // namespace visatec::classify
