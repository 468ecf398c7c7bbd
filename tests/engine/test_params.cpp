#include <catch2/catch.hpp>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"

using namespace visatec;

TEST_CASE("ParamSpec checks type, range and choices") {
  ParamSpec p;
  p.name = "sigma";
  p.type = ParamType::Float;
  p.minimum = 0.0;
  p.maximum = 10.0;
  CHECK(p.check(ParamValue(2.0)).empty());
  CHECK(p.check(ParamValue(std::int64_t(2))).empty());  // ints widen to float
  CHECK(p.check(ParamValue(11.0)).find("outside its range [0, 10]") != std::string::npos);
  CHECK(p.check(ParamValue(std::string("x"))).find("expects float, got string") != std::string::npos);
  ParamSpec mode;
  mode.name = "mode";
  mode.type = ParamType::String;
  mode.choices = {"grey", "float"};
  CHECK(mode.check(ParamValue(std::string("gray"))).find("not one of: grey, float") != std::string::npos);
}

TEST_CASE("Value shares its payload and checks its type by name") {
  cv::Mat image(4, 4, CV_8U, cv::Scalar(7));
  Value v = Value::make(image);
  Value copy = v;
  CHECK(copy.get<cv::Mat>().data == image.data);  // no pixel copy
  CHECK(v.type() == "image");
  CHECK_THROWS_AS(v.get<double>(), TypeError);
  CHECK(Value().empty());
}

TEST_CASE("nearest_name suggests a close candidate only") {
  std::vector<std::string> names{"image.GaussianBlur", "image.Sobel", "image.Read"};
  CHECK(nearest_name("image.GausianBlur", names) == "image.GaussianBlur");
  CHECK(nearest_name("image.sobel", names) == "image.Sobel");
  CHECK(nearest_name("robot.Robot", names).empty());
}

TEST_CASE("Pose round-trips through an isometry and composes") {
  Pose a = Pose::from_array({0.1, -0.2, 0.45, 0.1, 0.2, -0.3});
  Pose b = Pose::from_isometry(a.to_isometry());
  CHECK((a.translation - b.translation).norm() < 1e-12);
  CHECK((a.rotation - b.rotation).norm() < 1e-12);
  Pose identity = a * a.inverse();
  CHECK(identity.translation.norm() < 1e-12);
  CHECK(identity.rotation.norm() < 1e-12);
  CHECK(rotation_distance(a, a) < 1e-9);
}
