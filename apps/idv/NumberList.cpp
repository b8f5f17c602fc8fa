#include "NumberList.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "idv/core/Errors.h"

namespace idv::cli {

std::vector<double> parseNumberList(const std::string& list, const std::string& what,
                                    std::size_t count) {
  std::vector<double> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) {
        throw std::invalid_argument(item);
      }
      out.push_back(v);
    } catch (const std::logic_error&) {
      throw InputError(what + ": '" + item + "' is not a number");
    }
  }
  if (count > 0 && out.size() != count) {
    throw InputError(what + ": expected " + std::to_string(count) + " comma-separated numbers");
  }
  return out;
}

}  // namespace idv::cli
