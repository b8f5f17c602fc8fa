// DCMTK can throw standard exceptions (std::out_of_range, std::length_error, std::bad_alloc)
// from inside its parser on malformed input -- found by fuzzing a DICOMDIR. Every entry point
// that parses a file runs through guardDcmtk, so such a file becomes an idv::InputError naming
// it, like any other bad input, instead of escaping past the per-file error handling.
#pragma once

#include <filesystem>
#include <string>

#include "idv/core/Errors.h"

namespace idv::dicom::detail {

template <typename F>
auto guardDcmtk(const std::filesystem::path& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const GeometryError&) {
    throw;
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file.string() + ": malformed DICOM, the parser failed (" + e.what() + ")");
  }
}

}  // namespace idv::dicom::detail
