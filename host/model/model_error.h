// Errors of model files: unreadable files and malformed or mismatching contents.
#pragma once

#include "host/runtime/cl_error.h"

namespace banet {

// The model file cannot be opened or read.
class ModelFileError : public Error {
 public:
  using Error::Error;
};

// The file was read but is not a valid model: header, sizes, dtypes, keys, shapes, values.
class ModelFormatError : public Error {
 public:
  using Error::Error;
};

}  // namespace banet
