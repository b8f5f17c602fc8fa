// Exception types shared by all modules. Messages name the file (where there is one) and the
// problem, so the CLI and the workstation can show them unchanged.
#pragma once

#include <stdexcept>
#include <string>

namespace idv {

/// An image grid that cannot be used (zero/NaN spacing, non-orthonormal direction, ...).
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input that cannot be read or understood; what() names the file and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A long job was cancelled through its progress delegate.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace idv
