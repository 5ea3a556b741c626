#include <cstddef>
#include <vector>

#include "sim/cuda/cuda_check.h"
#include "sim/cuda/dfsph_sweep_loop.cuh"

namespace fluid {
namespace {

// Sweeps launched between two read-backs after the first batch. A sweep past the stop costs its
// launches only (its kernels return at once, the sum of 10⁶ residuals some µs).
constexpr int sweepsPerBatch = 4;

}  // namespace

DfsphSweepLoop::DfsphSweepLoop(const DfsphModel& model, int maxIterations)
    : m_control(1), m_weights(std::size_t(maxIterations) + 1) {
    std::vector<float> weights(std::size_t(maxIterations) + 1);
    float weight = 1.0f;  // dfsph_solver.cpp's solve loop
    for (int k = 0; k <= maxIterations; ++k) {
        weight = chebyshevWeight(model, k, weight);
        weights[std::size_t(k)] = weight;
    }
    FS_CUDA_CHECK(cudaMemcpy(m_weights.data(), weights.data(), weights.size() * sizeof(float),
                             cudaMemcpyHostToDevice));
}

void DfsphSweepLoop::reset(double errorScale, cudaStream_t stream) {
    launchDfsphSweepReset(m_control.data(), errorScale, stream);
}

SolveResult DfsphSweepLoop::run(cudaStream_t stream, int minIterations,
                                const std::function<void()>& sweep) {
    for (int batch = minIterations + 1;; batch = sweepsPerBatch) {
        for (int k = 0; k < batch; ++k) sweep();
        FS_CUDA_CHECK(cudaMemcpyAsync(m_hostControl.get(), m_control.data(),
                                      sizeof(DfsphSweepControl), cudaMemcpyDeviceToHost, stream));
        FS_CUDA_CHECK(cudaStreamSynchronize(stream));
        if (m_hostControl.get()->stopped != 0) break;
    }
    const DfsphSweepControl& done = *m_hostControl;
    SolveResult result;
    result.iterations = done.iterations;
    result.error = done.error;
    result.converged = done.converged != 0;
    return result;
}

}  // namespace fluid
