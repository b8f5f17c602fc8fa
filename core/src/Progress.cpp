#include "idv/core/Progress.h"

#include "idv/core/Errors.h"

namespace idv {

void ProgressScope::update(double fraction) {
  if (delegate_ != nullptr && !delegate_->update(fraction)) {
    throw Cancelled();
  }
}

}  // namespace idv
