#pragma once
// Feature vectors with class labels, read from CSV: one sample a row, the
// features in the first columns and the class (a name or an integer) in the
// last. A first row that is not all numbers names the columns. Classes are
// numbered in the order of their first appearance, or by value when every
// label is an integer.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace visatec::classify {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Dataset {
  Eigen::MatrixXd features;               // samples x dimensions
  Eigen::VectorXi labels;                 // 0 .. classes - 1
  std::vector<std::string> feature_names; // x1, x2, ... without a header
  std::vector<std::string> class_names;

  Eigen::Index size() const { return features.rows(); }
  Eigen::Index dimensions() const { return features.cols(); }
  int classes() const { return int(class_names.size()); }
  // The samples at `indices`, in that order, with the same names.
  Dataset subset(const std::vector<Eigen::Index>& indices) const;
};

// Throws DataError naming the file, the line and what is wrong.
Dataset read_csv(const std::filesystem::path& file);
Dataset parse_csv(const std::string& text, const std::string& source = "<text>");
void write_csv(const Dataset& data, const std::filesystem::path& file);

}  // namespace visatec::classify
