#pragma once
// How classes are coded on the output neurons (seed 3.1.4). One-hot (C1):
// one neuron a class. Binary (C2): two classes on one neuron (0, 1); more
// classes as k + 1 in binary, least significant bit first, so that no class
// is all zeros: three classes on two neurons are (1, 0), (0, 1), (1, 1).
#include <Eigen/Core>

namespace visatec::classify {

enum class CodeKind { OneHot, Binary };

class OutputCode {
 public:
  OutputCode() = default;
  OutputCode(CodeKind kind, int classes);

  CodeKind kind() const { return kind_; }
  int classes() const { return classes_; }
  int outputs() const { return outputs_; }

  // The target vector of class k.
  Eigen::VectorXd code(int k) const;
  // One target row per label.
  Eigen::MatrixXd targets(const Eigen::VectorXi& labels) const;

  struct Decision {
    int label = 0;             // the class whose code is nearest to the outputs
    double confidence = 0.0;   // 1 - 2 max_k |y_k - code_k|, clipped to [0, 1]
    // The outputs name the label by themselves: one-hot, it is the largest
    // output; binary, every output is on its code's side of 1/2.
    bool decided = false;
  };
  Decision decide(const Eigen::VectorXd& outputs) const;

  // What a misclassification is: one-hot, the largest output is not the
  // class's; binary, some output is on the wrong side of 1/2 (a code that is
  // no class's counts as wrong).
  bool correct(const Eigen::VectorXd& outputs, int label) const;

 private:
  CodeKind kind_ = CodeKind::OneHot;
  int classes_ = 0;
  int outputs_ = 0;
  Eigen::MatrixXd codes_;  // one class a row
};

}  // namespace visatec::classify
