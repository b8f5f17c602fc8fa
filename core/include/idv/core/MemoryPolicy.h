// The programs' heap policy (idv, idv-workstation, idv-fit-nodule-model, the benches): memory a
// stage frees stays in the process for the next stage instead of going back to the kernel, so a
// stage's volumes cost no page faults and no kernel zero-filling. Measured on this project's
// 2-core machine, idv detect, best of three runs alternated with a build without it:
// LIDC-IDRI-0001 1.66 -> 1.50 s (peak RSS 366 -> 398 MB), LIDC-IDRI-0002 3.63 -> 3.31 s (721 ->
// 788 MB), the 512-slice phantom chest 4.72 -> 4.38 s (918 -> 948 MB).
#pragma once

namespace idv {

/// Call first in main(), before any thread or large allocation. glibc: no mmap for large blocks
/// and no trimming of the heap's top (mallopt); other C libraries and sanitizer builds (their
/// own allocators): the heap as it is. Volumes' own mappings (core/VoxelBuffer.h) are kept
/// for reuse when freed, up to 1 GiB. The resident size then stays at the process's peak.
void keepFreedMemoryForReuse();

}  // namespace idv
