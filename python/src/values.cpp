// Values crossing between C++ and Python. Images cross without copies both
// ways: a NumPy array made from a cv::Mat holds the Mat in its base capsule,
// and a cv::Mat made from a NumPy array holds the array through the Mat's own
// reference count (a UMatData of NumpyAllocator's, as OpenCV's cv2 does), so
// every shallow copy of the Mat keeps the array alive.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <opencv2/core.hpp>

#include "python_module.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/formats/pose.hpp"

namespace visatec::python {

namespace {

// Mats over NumPy buffers: `userdata` holds a reference to the array, given
// back (with the interpreter's lock) when the last Mat lets go.
class NumpyAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    return cv::Mat::getDefaultAllocator()->allocate(dims, sizes, type, data, step, flags, usage);
  }
  bool allocate(cv::UMatData*, cv::AccessFlag, cv::UMatUsageFlags) const override { return false; }
  void deallocate(cv::UMatData* u) const override {
    if (!u || u->refcount != 0) return;
    if (Py_IsInitialized() && !_Py_IsFinalizing()) {
      py::gil_scoped_acquire gil;
      Py_XDECREF(static_cast<PyObject*>(u->userdata));
    }  // else the interpreter is gone, and the array with it
    delete u;
  }
};

NumpyAllocator& numpy_allocator() {
  static NumpyAllocator* allocator = new NumpyAllocator;  // outlives every Mat
  return *allocator;
}

py::dtype dtype_of(int depth) {
  switch (depth) {
    case CV_8U: return py::dtype::of<std::uint8_t>();
    case CV_8S: return py::dtype::of<std::int8_t>();
    case CV_16U: return py::dtype::of<std::uint16_t>();
    case CV_16S: return py::dtype::of<std::int16_t>();
    case CV_32S: return py::dtype::of<std::int32_t>();
    case CV_32F: return py::dtype::of<float>();
    case CV_64F: return py::dtype::of<double>();
    default: throw std::invalid_argument("an image of OpenCV depth " + std::to_string(depth) + " has no NumPy dtype");
  }
}

int depth_of(const py::dtype& dtype) {
  const char kind = dtype.kind();
  const auto size = dtype.itemsize();
  if (kind == 'u' && size == 1) return CV_8U;
  if (kind == 'i' && size == 1) return CV_8S;
  if (kind == 'u' && size == 2) return CV_16U;
  if (kind == 'i' && size == 2) return CV_16S;
  if (kind == 'i' && size == 4) return CV_32S;
  if (kind == 'f' && size == 4) return CV_32F;
  if (kind == 'f' && size == 8) return CV_64F;
  if (kind == 'b') return CV_8U;
  throw std::invalid_argument("a NumPy array of dtype " + std::string(py::str(py::handle(dtype))) +
                              " is no image (uint8, int8, uint16, int16, int32, float32 or float64)");
}

// What a NumPy view of a value's image holds: a shallow copy of the Mat when
// it counts references (the buffer stays while the copy lives, even after the
// library that made the Mat is closed), else the value's shared pointer.
struct MatKeeper {
  cv::Mat mat;
  std::shared_ptr<const cv::Mat> value;
};

}  // namespace

py::array image_to_array(std::shared_ptr<const cv::Mat> image) {
  const cv::Mat& m = *image;
  if (m.dims > 2) throw std::invalid_argument("images with more than two dimensions have no NumPy form here");
  auto* keeper = new MatKeeper{m, m.u ? nullptr : std::move(image)};
  py::capsule base(keeper, [](void* p) { delete static_cast<MatKeeper*>(p); });
  const cv::Mat& k = keeper->mat;
  std::vector<py::ssize_t> shape{k.rows, k.cols}, strides{py::ssize_t(k.step[0]), py::ssize_t(k.elemSize())};
  if (k.channels() > 1) {
    shape.push_back(k.channels());
    strides.push_back(py::ssize_t(k.elemSize1()));
  }
  py::array array(dtype_of(k.depth()), shape, strides, k.data, base);
  // Values are shared by every consumer: a view of one must not write it.
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

cv::Mat array_to_image(py::handle object) {
  py::array array = py::array::ensure(object);
  if (!array) throw std::invalid_argument("an image must be a NumPy array, not " + std::string(py::str(object.get_type())));
  if (array.ndim() < 2 || array.ndim() > 3)
    throw std::invalid_argument("an image is a 2-D (rows, cols) or 3-D (rows, cols, channels) array, not " +
                                std::to_string(array.ndim()) + "-D");
  const int depth = depth_of(array.dtype());
  const int channels = array.ndim() == 3 ? int(array.shape(2)) : 1;
  if (channels < 1 || channels > CV_CN_MAX) throw std::invalid_argument("an image has 1 to 512 channels");
  const auto item = array.itemsize();
  // OpenCV needs the pixels of a row, and the channels of a pixel, packed.
  const bool packed = array.strides(1) == item * channels && (array.ndim() == 2 || array.strides(2) == item) &&
                      array.strides(0) >= array.strides(1) * array.shape(1);
  if (!packed) array = py::array::ensure(py::module_::import("numpy").attr("ascontiguousarray")(array));
  const int rows = int(array.shape(0)), cols = int(array.shape(1));
  void* data = const_cast<void*>(array.data());
  cv::Mat image(rows, cols, CV_MAKETYPE(depth, channels), data, std::size_t(array.strides(0)));
  auto* u = new cv::UMatData(&numpy_allocator());
  u->data = u->origdata = static_cast<uchar*>(data);
  u->size = std::size_t(array.strides(0)) * std::size_t(rows);
  u->userdata = array.release().ptr();  // the Mat's reference to the array
  image.u = u;
  image.addref();
  image.allocator = &numpy_allocator();
  return image;
}

namespace {

Pose pose_from_python(py::handle object) {
  const auto values = py::cast<std::vector<double>>(py::module_::import("numpy").attr("asarray")(object, "float64").attr("ravel")());
  if (values.size() != 6) throw std::invalid_argument("a pose is 6 numbers [x, y, z, rx, ry, rz], not " + std::to_string(values.size()));
  std::array<double, 6> a{};
  std::copy(values.begin(), values.end(), a.begin());
  return Pose::from_array(a);
}

py::array pose_to_python(const Pose& pose) {
  const auto a = pose.to_array();
  return py::array_t<double>(6, a.data());
}

template <class T>
Value make(T value) {
  return Value::make<T>(std::move(value));
}

}  // namespace

py::object to_python(const Value& value) {
  if (value.empty()) return py::none();
  if (value.holds<cv::Mat>()) return image_to_array(value.shared<cv::Mat>());
  if (value.holds<double>()) return py::float_(value.get<double>());
  if (value.holds<std::int64_t>()) return py::int_(value.get<std::int64_t>());
  if (value.holds<bool>()) return py::bool_(value.get<bool>());
  if (value.holds<std::string>()) return py::str(value.get<std::string>());
  if (value.holds<std::vector<double>>()) return py::cast(value.get<std::vector<double>>());
  if (value.holds<Pose>()) return pose_to_python(value.get<Pose>());
  if (value.holds<CameraModel>()) return py::cast(value.get<CameraModel>());
  if (value.holds<Keypoints>()) return py::cast(value.get<Keypoints>());
  if (value.holds<ObjectHypotheses>()) return py::cast(value.get<ObjectHypotheses>().ranked);
  return py::cast(value);  // opaque: it passes through Python unchanged
}

Value from_python(py::handle object, std::string_view type) {
  if (py::isinstance<Value>(object)) {
    Value v = py::cast<Value>(object);
    if (type != kAnyType && v.type() != type)
      throw std::invalid_argument("a value of type '" + std::string(v.type()) + "' where '" + std::string(type) +
                                  "' is expected");
    return v;
  }
  if (type == kAnyType) {
    if (py::isinstance<py::array>(object)) return make(array_to_image(object));
    if (py::isinstance<py::bool_>(object)) return make(object.cast<bool>());
    if (py::isinstance<py::int_>(object)) return make(object.cast<std::int64_t>());
    if (py::isinstance<py::float_>(object)) return make(object.cast<double>());
    if (py::isinstance<py::str>(object)) return make(object.cast<std::string>());
    if (py::isinstance<CameraModel>(object)) return make(object.cast<CameraModel>());
    throw std::invalid_argument("no value type for a Python " + std::string(py::str(object.get_type())) +
                                " (an 'any' output takes arrays, numbers, strings and visatec values)");
  }
  try {
    if (type == "image") return make(array_to_image(object));
    if (type == "float") return make(object.cast<double>());
    if (type == "int") {
      if (py::isinstance<py::float_>(object)) throw std::invalid_argument("a float where an int is expected");
      return make(object.cast<std::int64_t>());
    }
    if (type == "bool") return make(object.cast<bool>());
    if (type == "string") return make(object.cast<std::string>());
    if (type == "float_list") return make(object.cast<std::vector<double>>());
    if (type == "pose") return make(pose_from_python(object));
    if (type == "camera") return make(object.cast<CameraModel>());
    if (type == "keypoints") return make(object.cast<Keypoints>());
    if (type == "object_hypotheses") {
      ObjectHypotheses h;
      h.ranked = object.cast<std::vector<ObjectHypothesis>>();
      return make(std::move(h));
    }
  } catch (const py::cast_error&) {
    throw std::invalid_argument("a Python " + std::string(py::str(object.get_type())) + " is no '" +
                                std::string(type) + "'");
  }
  throw std::invalid_argument("values of type '" + std::string(type) +
                              "' have no Python form: pass on the visatec.Value a node received");
}

ParamValue param_from_python(py::handle object) {
  if (py::isinstance<py::bool_>(object)) return object.cast<bool>();
  if (py::isinstance<py::int_>(object)) return object.cast<std::int64_t>();
  if (py::isinstance<py::float_>(object)) return object.cast<double>();
  if (py::isinstance<py::str>(object)) return object.cast<std::string>();
  if (py::isinstance<py::sequence>(object) || py::isinstance<py::array>(object))
    return py::cast<std::vector<double>>(py::module_::import("numpy").attr("asarray")(object, "float64").attr("ravel")());
  throw std::invalid_argument("a parameter is a bool, int, float, str or a list of numbers, not " +
                              std::string(py::str(object.get_type())));
}

py::object param_to_python(const ParamValue& value) {
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, value);
}

void define_values(py::module_& m) {
  py::class_<Value>(m, "Value", "A value of a type without a Python form; Python nodes pass it on unchanged.")
      .def_property_readonly("type", [](const Value& v) { return std::string(v.type()); }, "its registered type name")
      .def("__repr__", [](const Value& v) { return "<visatec.Value of type '" + std::string(v.type()) + "'>"; });

  py::class_<CameraModel>(m, "CameraModel",
                          "Pin-hole intrinsics (value type 'camera'): camera frame x right, y down, z forward.")
      .def(py::init<>())
      .def_readwrite("width", &CameraModel::width, "pixels")
      .def_readwrite("height", &CameraModel::height, "pixels")
      .def_property(
          "camera_matrix",
          [](const CameraModel& c) {
            py::array_t<double> k({3, 3});
            for (int r = 0; r < 3; ++r)
              for (int col = 0; col < 3; ++col) k.mutable_at(r, col) = c.camera_matrix(r, col);
            return k;
          },
          [](CameraModel& c, py::array_t<double, py::array::c_style | py::array::forcecast> k) {
            if (k.ndim() != 2 || k.shape(0) != 3 || k.shape(1) != 3) throw std::invalid_argument("camera_matrix is 3x3");
            for (int r = 0; r < 3; ++r)
              for (int col = 0; col < 3; ++col) c.camera_matrix(r, col) = k.at(r, col);
          },
          "3x3 [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (a copy: assign it back to change it)")
      .def_readwrite("distortion", &CameraModel::distortion, "k1 k2 p1 p2 [k3 ...]; empty: none")
      .def_property(
          "wMc", [](const CameraModel& c) -> py::object { return c.wMc ? py::object(pose_to_python(*c.wMc)) : py::none(); },
          [](CameraModel& c, py::object pose) {
            if (pose.is_none())
              c.wMc.reset();
            else
              c.wMc = pose_from_python(pose);
          },
          "the camera in the world at capture, [x, y, z, rx, ry, rz], or None")
      .def_property_readonly("fx", &CameraModel::fx)
      .def_property_readonly("fy", &CameraModel::fy)
      .def_property_readonly("cx", &CameraModel::cx)
      .def_property_readonly("cy", &CameraModel::cy)
      .def_static("from_fov", &CameraModel::from_fov, py::arg("width"), py::arg("height"), py::arg("horizontal_fov"),
                  "a centred camera with this horizontal field of view (radians)")
      .def("__repr__", [](const CameraModel& c) {
        return "<visatec.CameraModel " + std::to_string(c.width) + "x" + std::to_string(c.height) +
               " fx=" + std::to_string(c.fx()) + ">";
      });

  py::class_<Keypoint>(m, "Keypoint", "An image feature (value type 'keypoints' is a list of them).")
      .def(py::init<>())
      .def_property(
          "position", [](const Keypoint& k) { return py::make_tuple(k.position.x, k.position.y); },
          [](Keypoint& k, std::pair<double, double> p) { k.position = {p.first, p.second}; },
          "(x, y) in pixels, integer = pixel centre")
      .def_readwrite("response", &Keypoint::response)
      .def_readwrite("attributes", &Keypoint::attributes, "[(name, value), ...]: orientation, scale, ...")
      .def("__repr__", [](const Keypoint& k) {
        return "<visatec.Keypoint (" + std::to_string(k.position.x) + ", " + std::to_string(k.position.y) + ")>";
      });

  py::class_<ObjectHypothesis>(m, "ObjectHypothesis",
                               "One ranked 6-DOF pose guess (value type 'object_hypotheses' is a list, best first).")
      .def(py::init<>())
      .def_readwrite("object", &ObjectHypothesis::object, "the object's name in the knowledge base")
      .def_readwrite("algorithm", &ObjectHypothesis::algorithm, "the estimator that produced it")
      .def_property(
          "cMo", [](const ObjectHypothesis& h) { return pose_to_python(h.cMo); },
          [](ObjectHypothesis& h, py::object pose) { h.cMo = pose_from_python(pose); },
          "object in camera, [x, y, z, rx, ry, rz] (metres, rotation vector)")
      .def_readwrite("theta", &ObjectHypothesis::theta, "radians: viewing direction from the object's z axis")
      .def_readwrite("phi", &ObjectHypothesis::phi, "radians: azimuth of the viewing direction")
      .def_readwrite("alpha", &ObjectHypothesis::alpha, "radians: in-plane rotation against the training view")
      .def_readwrite("scale", &ObjectHypothesis::scale, "size relative to the training view")
      .def_readwrite("u", &ObjectHypothesis::u, "pixels: image position of the reference point")
      .def_readwrite("v", &ObjectHypothesis::v)
      .def_readwrite("confidence", &ObjectHypothesis::confidence, "in [0, 1]")
      .def("__repr__", [](const ObjectHypothesis& h) {
        return "<visatec.ObjectHypothesis " + h.algorithm + " confidence=" + std::to_string(h.confidence) + ">";
      });
}

}  // namespace visatec::python
