#pragma once
// Process-wide allocator set-up, called first thing in main.

namespace headway::apps {

// Backs the first 64 MB of the heap with transparent huge pages (madvise, the kernel's default
// THP mode) and keeps allocations below 32 MB on the heap. Every command allocates and frees
// large buffers (Ceres's Jacobians and factorisations, frames, grids); with 4 KB pages each new
// page costs a fault, and on a virtual machine faults took a quarter of a pose-graph solve's
// time: parking-garage 0.66 -> 0.50 s. It changes no result. HEADWAY_NO_HUGEPAGES=1 skips it.
void SetUpHeap();

}  // namespace headway::apps
