#pragma once
// Process-wide allocator set-up, called first thing in main.

namespace headway::apps {

// Backs the first 64 MB of the heap, and the first 64 MB heap of each of 2 arenas a core (the
// worker threads'), with transparent huge pages (madvise, the kernel's default THP mode) and
// keeps allocations below 32 MB on the heap. Every command allocates and frees large buffers
// (Ceres's Jacobians and factorisations, frames, grids, depth maps); with 4 KB pages each new
// page costs a fault, and on a virtual machine faults took a quarter of a pose-graph solve's
// time (parking-garage 0.66 -> 0.50 s) and, in the worker threads, some 15 % of `run` on the
// TUM excerpt (0.29 -> 0.25 s; 1 ms more at every start). The program's operator new advises
// the blocks of 32 MB and more that malloc maps on its own, the same way (the 640 x 480
// roadway's `profile` stage 497 000 -> 24 000 page faults, 10.3 -> 7.3 s). It changes no result.
// HEADWAY_NO_HUGEPAGES=1 skips it.
void SetUpHeap();

}  // namespace headway::apps
