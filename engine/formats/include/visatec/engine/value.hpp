#pragma once
// Value: the immutable, shared packet that flows along an edge. Copying a Value
// copies a pointer, never the payload, so an image reaches every consumer without
// a copy. Types are named by TypeName<T> (VISATEC_VALUE_TYPE); the names are what
// YAML, error messages and `visatec nodes` show.
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace visatec {

// Specialise with VISATEC_VALUE_TYPE(CppType, "name") at global scope.
template <class T>
struct TypeName;

// The pseudo type of a port that accepts any value (debug sinks, recorders).
inline constexpr const char* kAnyType = "any";

class TypeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Value {
 public:
  Value() = default;

  template <class T>
  static Value make(T value) {
    return Value(std::make_shared<const T>(std::move(value)), TypeName<T>::value);
  }
  template <class T>
  static Value share(std::shared_ptr<const T> pointer) {
    return Value(std::move(pointer), TypeName<T>::value);
  }

  bool empty() const { return data_ == nullptr; }
  explicit operator bool() const { return data_ != nullptr; }
  // The registered type name, or "" for an empty value.
  std::string_view type() const { return type_ ? std::string_view(type_) : std::string_view(); }

  template <class T>
  bool holds() const {
    // Compared by name, not typeid, so values cross plugin boundaries safely.
    // The same string literal is usually the same pointer: compare that first.
    return type_ && (type_ == TypeName<T>::value || std::strcmp(type_, TypeName<T>::value) == 0);
  }

  template <class T>
  const T& get() const {
    check<T>();
    return *static_cast<const T*>(data_.get());
  }
  template <class T>
  std::shared_ptr<const T> shared() const {
    check<T>();
    return std::static_pointer_cast<const T>(data_);
  }
  const void* raw() const { return data_.get(); }

 private:
  Value(std::shared_ptr<const void> data, const char* type) : data_(std::move(data)), type_(type) {}
  template <class T>
  void check() const {
    if (!data_) throw TypeError(std::string("empty value read as '") + TypeName<T>::value + "'");
    if (!holds<T>())
      throw TypeError(std::string("value of type '") + type_ + "' read as '" + TypeName<T>::value + "'");
  }

  std::shared_ptr<const void> data_;
  const char* type_ = nullptr;
};

}  // namespace visatec

#define VISATEC_VALUE_TYPE(CppType, Name)            \
  namespace visatec {                                \
  template <>                                        \
  struct TypeName<CppType> {                         \
    static constexpr const char* value = Name;       \
  };                                                 \
  }
