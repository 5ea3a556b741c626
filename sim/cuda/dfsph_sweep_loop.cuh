#pragma once

// The sweeps of one DFSPH solve launched in batches: the stop test runs on the device
// (launchDfsphSweepDecide) and the sweeps after it do nothing, so the host reads the solve's
// state back once a batch instead of after every sweep, and keeps the stream full meanwhile.
// On an H100 (same sweeps, bit-identical results): 1 M particles 960 → 900 ms a frame, the
// default scene (24 000) 16.2 → 15.9 ms. A CUDA graph with a while node around the sweep (no
// host in the loop at all) gave 14.7 ms on the default scene but 1 093 ms at 1 M: its kernels ran
// slower, with the same sweep counts.
#include <cuda_runtime_api.h>

#include <functional>

#include "sim/cuda/dfsph_kernels.cuh"
#include "sim/cuda/sph_device_memory.cuh"
#include "sim/sph/dfsph_solve_result.h"

namespace fluid {

class DfsphSweepLoop {
  public:
    // The Chebyshev weight of every sweep a solve may take, as the CPU's loop computes them
    // (chebyshevWeight on the host: the device's contracted float operations would round them
    // differently, and the solves then stop a sweep earlier or later than the CPU's).
    DfsphSweepLoop(const DfsphModel& model, int maxIterations);

    // Where the kernels read the sweep's weight and whether to apply or skip it.
    DfsphSweepControl* control() { return m_control.data(); }
    // weights[k]: of the sweep after k applied ones, k = 0 … maxIterations.
    const float* weights() const { return m_weights.data(); }
    // The error scale, no sweep yet, weight 1, apply on (launchDfsphSweepReset).
    void reset(double errorScale, cudaStream_t stream);
    // Launches `sweep` (one residual pass, its sum, the stop test and the increments, on `stream`)
    // in batches until the solve has stopped: first minIterations + 1, the fewest any solve
    // computes, then sweepsPerBatch at a time. Returns how the solve ended.
    SolveResult run(cudaStream_t stream, int minIterations, const std::function<void()>& sweep);

  private:
    DeviceBuffer<DfsphSweepControl> m_control;
    DeviceBuffer<float> m_weights;
    PinnedHostValue<DfsphSweepControl> m_hostControl;
};

}  // namespace fluid
