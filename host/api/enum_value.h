#pragma once
// A C API enum read as the int it holds. A C caller may pass or store any int there, and
// loading a C++ enum outside its range is undefined (clang's -fsanitize=enum reports it),
// so the checks read the object's bytes, by reference: a copy would be such a load.

#include <cstring>

namespace banet::api {

template <typename Enum>
int enumValue(const Enum& e) {
  static_assert(sizeof(Enum) == sizeof(int), "C API enums are int-sized");
  int value = 0;
  std::memcpy(&value, &e, sizeof(value));
  return value;
}

}  // namespace banet::api
