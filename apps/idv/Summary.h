// Human-readable summaries the CLI prints (phantom contents, timings).
#pragma once

#include <iosfwd>

#include "idv/phantoms/PhantomWriter.h"

namespace idv::cli {

void printThoraxSummary(std::ostream& os, const phantoms::ThoraxPhantom& p,
                        const phantoms::WrittenPhantom& w, double seconds);
void printBreastSummary(std::ostream& os, const phantoms::BreastPhantom& p,
                        const phantoms::WrittenPhantom& w, double seconds);

}  // namespace idv::cli
