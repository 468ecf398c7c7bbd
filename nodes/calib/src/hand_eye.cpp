#include "visatec/calib/hand_eye.hpp"

#include <fstream>
#include <iterator>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "visatec/engine/formats/opencv_yaml.hpp"

namespace visatec::calib {

HandEyeMethod hand_eye_method(const std::string& name) {
  if (name == "tsai") return HandEyeMethod::Tsai;
  if (name == "park") return HandEyeMethod::Park;
  if (name == "horaud") return HandEyeMethod::Horaud;
  if (name == "andreff") return HandEyeMethod::Andreff;
  if (name == "daniilidis") return HandEyeMethod::Daniilidis;
  throw CalibrationError("hand-eye method '" + name + "' is not tsai, park, horaud, andreff or daniilidis");
}

const char* to_string(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::Tsai: return "tsai";
    case HandEyeMethod::Park: return "park";
    case HandEyeMethod::Horaud: return "horaud";
    case HandEyeMethod::Andreff: return "andreff";
    case HandEyeMethod::Daniilidis: return "daniilidis";
  }
  return "?";
}

namespace {

cv::HandEyeCalibrationMethod opencv_method(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::Tsai: return cv::CALIB_HAND_EYE_TSAI;
    case HandEyeMethod::Park: return cv::CALIB_HAND_EYE_PARK;
    case HandEyeMethod::Horaud: return cv::CALIB_HAND_EYE_HORAUD;
    case HandEyeMethod::Andreff: return cv::CALIB_HAND_EYE_ANDREFF;
    case HandEyeMethod::Daniilidis: return cv::CALIB_HAND_EYE_DANIILIDIS;
  }
  return cv::CALIB_HAND_EYE_PARK;
}

void split(const Pose& pose, std::vector<cv::Mat>& rotations, std::vector<cv::Mat>& translations) {
  cv::Mat R, t;
  cv::eigen2cv(pose.rotation_matrix(), R);
  cv::eigen2cv(pose.translation, t);
  rotations.push_back(R);
  translations.push_back(t);
}

}  // namespace

Pose hand_eye(const std::vector<Pose>& wMt, const std::vector<Pose>& cMo, HandEyeMethod method) {
  if (wMt.size() != cMo.size())
    throw CalibrationError("hand_eye: " + std::to_string(wMt.size()) + " robot poses but " +
                           std::to_string(cMo.size()) + " board poses");
  if (wMt.size() < 3)
    throw CalibrationError("hand_eye: " + std::to_string(wMt.size()) + " pose pairs, at least 3 are needed");
  std::vector<cv::Mat> R_tool, t_tool, R_board, t_board;
  for (std::size_t i = 0; i < wMt.size(); ++i) {
    split(wMt[i], R_tool, t_tool);
    split(cMo[i], R_board, t_board);
  }
  cv::Mat R, t;
  cv::calibrateHandEye(R_tool, t_tool, R_board, t_board, R, t, opencv_method(method));
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(R, rotation);
  cv::cv2eigen(t, translation);
  if (!rotation.allFinite() || !translation.allFinite())
    throw CalibrationError("hand_eye: no solution (are the robot rotations too similar?)");
  Eigen::Isometry3d tMc = Eigen::Isometry3d::Identity();
  tMc.linear() = rotation;
  tMc.translation() = translation;
  return Pose::from_isometry(tMc);
}

void write_hand_eye(const std::filesystem::path& file, const Pose& tMc, HandEyeMethod method, std::size_t pose_pairs) {
  cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw CalibrationError(file.string() + ": cannot write hand-eye file");
  const auto values = tMc.to_array();
  fs << "tMc" << std::vector<double>(values.begin(), values.end());
  fs << "method" << to_string(method);
  fs << "pose_pairs" << int(pose_pairs);
}

Pose read_hand_eye(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw CalibrationError(file.string() + ": hand-eye file does not exist");
  std::vector<double> values;
  if (is_opencv_yaml_file(file)) {
    try {
      values = OpenCvYamlFile::read(file, "a hand-eye file").numbers("tMc");
    } catch (const std::runtime_error& e) {
      throw CalibrationError(e.what());
    }
  } else {
    try {
      cv::FileStorage fs(file.string(), cv::FileStorage::READ);
      if (!fs.isOpened()) throw CalibrationError(file.string() + ": cannot open hand-eye file");
      fs["tMc"] >> values;
    } catch (const CalibrationError&) {
      throw;
    } catch (const std::exception& e) {  // OpenCV's parser throws more than cv::Exception
      throw CalibrationError(file.string() + ": not a hand-eye file: " + e.what());
    }
  }
  if (values.size() != 6) throw CalibrationError(file.string() + ": tMc must be 6 numbers [x, y, z, rx, ry, rz]");
  return Pose::from_array({values[0], values[1], values[2], values[3], values[4], values[5]});
}

}  // namespace visatec::calib
