#include "visatec/classify/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace visatec::classify {

namespace {

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(std::string_view(line).substr(start, comma == std::string::npos ? std::string::npos
                                                                                          : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool parse_number(const std::string& s, double& value) {
  if (s.empty()) return false;
  const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
  const auto [end, error] = std::from_chars(begin, s.data() + s.size(), value);
  return error == std::errc() && end == s.data() + s.size();
}

bool parse_integer(const std::string& s, long long& value) {
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  return !s.empty() && error == std::errc() && end == s.data() + s.size();
}

}  // namespace

Dataset Dataset::subset(const std::vector<Eigen::Index>& indices) const {
  Dataset d;
  d.feature_names = feature_names;
  d.class_names = class_names;
  d.features.resize(Eigen::Index(indices.size()), features.cols());
  d.labels.resize(Eigen::Index(indices.size()));
  for (std::size_t i = 0; i < indices.size(); ++i) {
    d.features.row(Eigen::Index(i)) = features.row(indices[i]);
    d.labels(Eigen::Index(i)) = labels(indices[i]);
  }
  return d;
}

Dataset parse_csv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> label_text;
  std::vector<int> row_lines;
  std::size_t columns = 0;
  auto fail = [&](int at, const std::string& why) -> DataError {
    return DataError(source + ":" + std::to_string(at) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_number;
    const std::string stripped = trim(line);
    if (stripped.empty() || stripped[0] == '#') continue;
    std::vector<std::string> fields = split(stripped);
    if (columns == 0) {
      columns = fields.size();
      if (columns < 2) throw fail(line_number, "a row needs at least one feature and a label");
      bool numeric = true;
      for (std::size_t j = 0; j + 1 < fields.size(); ++j) {
        double v;
        numeric = numeric && parse_number(fields[j], v);
      }
      if (!numeric) {
        header = std::move(fields);
        continue;
      }
    }
    if (fields.size() != columns)
      throw fail(line_number, std::to_string(fields.size()) + " fields, expected " + std::to_string(columns));
    std::vector<double> row(columns - 1);
    for (std::size_t j = 0; j + 1 < columns; ++j)
      if (!parse_number(fields[j], row[j]) || !std::isfinite(row[j]))
        throw fail(line_number, "field " + std::to_string(j + 1) + " '" + fields[j] + "' is not a finite number");
    if (fields.back().empty()) throw fail(line_number, "the label (last field) is empty");
    rows.push_back(std::move(row));
    label_text.push_back(fields.back());
    row_lines.push_back(line_number);
  }
  if (rows.empty()) throw DataError(source + ": no samples");
  Dataset d;
  const std::size_t dims = columns - 1;
  if (header.empty()) {
    for (std::size_t j = 0; j < dims; ++j) d.feature_names.push_back(std::string("x").append(std::to_string(j + 1)));
  } else {
    d.feature_names.assign(header.begin(), header.end() - 1);
    for (std::size_t j = 0; j < dims; ++j)
      if (d.feature_names[j].empty()) throw fail(1, "column " + std::to_string(j + 1) + " has no name");
  }
  // Integer labels keep their order; names are numbered as they appear.
  bool integers = true;
  std::vector<long long> values(label_text.size());
  for (std::size_t i = 0; i < label_text.size(); ++i) integers = integers && parse_integer(label_text[i], values[i]);
  std::map<std::string, int> index;
  if (integers) {
    std::vector<long long> distinct = values;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    for (long long v : distinct) {
      index[std::to_string(v)] = int(d.class_names.size());
      d.class_names.push_back(std::to_string(v));
    }
    for (std::size_t i = 0; i < label_text.size(); ++i) label_text[i] = std::to_string(values[i]);
  } else {
    for (const std::string& l : label_text)
      if (index.emplace(l, int(d.class_names.size())).second) d.class_names.push_back(l);
  }
  d.features.resize(Eigen::Index(rows.size()), Eigen::Index(dims));
  d.labels.resize(Eigen::Index(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < dims; ++j) d.features(Eigen::Index(i), Eigen::Index(j)) = rows[i][j];
    d.labels(Eigen::Index(i)) = index.at(label_text[i]);
  }
  return d;
}

Dataset read_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError("cannot read '" + file.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), file.string());
}

void write_csv(const Dataset& data, const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw DataError("cannot write '" + file.string() + "'");
  for (const std::string& name : data.feature_names) out << name << ',';
  out << "class\n" << std::setprecision(17);
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    for (Eigen::Index j = 0; j < data.dimensions(); ++j) out << data.features(i, j) << ',';
    out << data.class_names[std::size_t(data.labels(i))] << '\n';
  }
  if (!out) throw DataError("cannot write '" + file.string() + "'");
}

}  // namespace visatec::classify
