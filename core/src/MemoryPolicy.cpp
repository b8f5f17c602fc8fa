#include "idv/core/MemoryPolicy.h"

#include "idv/core/VoxelBuffer.h"

#include <cstdlib>  // any C library header defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace idv {

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  // Blocks above the mmap threshold (32 MB at most) were mapped on every allocation and unmapped
  // on every free: each new volume faulted in and zero-filled all its pages again (a fifth of the
  // CPU time of a detection). From the heap they are reused; -1 never trims it.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
  keepFreedVoxels(true);  // and the volumes' own mappings (core/VoxelBuffer.h)
}

}  // namespace idv
