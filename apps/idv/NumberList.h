// Comma-separated numbers of a command-line option ("1,1.5,2.5" or "60,-72,-104" in mm).
#pragma once

#include <string>
#include <vector>

namespace idv::cli {

/// Throws InputError "<what>: '<item>' is not a number" for anything but finite numbers, and
/// "<what>: expected N comma-separated numbers" when `count` (> 0) is not met.
std::vector<double> parseNumberList(const std::string& list, const std::string& what,
                                    std::size_t count = 0);

}  // namespace idv::cli
