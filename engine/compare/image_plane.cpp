#include "engine/compare/image_plane.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "sim/core/parallel_for.h"

namespace fluid {

void forEachRowRange(ThreadPool* pool, const char* name, int rowCount,
                     const std::function<void(int firstRow, int endRow)>& body) {
    if (pool == nullptr) {
        body(0, rowCount);
        return;
    }
    pool->parallelFor(
        name, static_cast<std::size_t>(rowCount),
        [&](std::size_t begin, std::size_t end) {
            body(static_cast<int>(begin), static_cast<int>(end));
        },
        LoopGrain::Batch);
}

template <typename T>
void filterRows(const Plane<T>& source, const FilterKernel& kernel, Plane<T>& result,
                ThreadPool* pool) {
    assert(kernel.size() % 2 == 1 && &source != &result);
    const std::vector<T> taps(kernel.begin(), kernel.end());
    const int radius = static_cast<int>(taps.size() / 2);
    const int width = source.width;
    reshape(result, width, source.height);
    forEachRowRange(pool, "filter rows", source.height, [&](int firstRow, int endRow) {
        // The row with `radius` replicated edge pixels each side, so the inner loop has no
        // bounds checks.
        std::vector<T> padded(static_cast<std::size_t>(width + 2 * radius));
        for (int y = firstRow; y < endRow; ++y) {
            const T* in = source.row(y);
            std::fill(padded.begin(), padded.begin() + radius, in[0]);
            std::copy(in, in + width, padded.begin() + radius);
            std::fill(padded.begin() + radius + width, padded.end(), in[width - 1]);
            // Tap by tap over the whole row, so the compiler can vectorise along x.
            T* out = result.row(y);
            std::fill(out, out + width, T{0});
            for (std::size_t k = 0; k < taps.size(); ++k) {
                const T* shifted = padded.data() + k;
                const T weight = taps[k];
                for (int x = 0; x < width; ++x) out[x] += weight * shifted[x];
            }
        }
    });
}

template <typename T>
void filterColumns(const Plane<T>& source, const FilterKernel& kernel, Plane<T>& result,
                   ThreadPool* pool) {
    assert(kernel.size() % 2 == 1 && &source != &result);
    const int radius = static_cast<int>(kernel.size() / 2);
    const int width = source.width;
    const int height = source.height;
    reshape(result, width, height);
    // Whole rows are accumulated at a time so that memory is read in order.
    forEachRowRange(pool, "filter columns", height, [&](int firstRow, int endRow) {
        for (int y = firstRow; y < endRow; ++y) {
            T* out = result.row(y);
            std::fill(out, out + width, T{0});
            for (std::size_t k = 0; k < kernel.size(); ++k) {
                const int sourceY = std::clamp(y + static_cast<int>(k) - radius, 0, height - 1);
                const T* in = source.row(sourceY);
                const T weight = static_cast<T>(kernel[k]);
                for (int x = 0; x < width; ++x) out[x] += weight * in[x];
            }
        }
    });
}

template void filterRows(const FloatPlane&, const FilterKernel&, FloatPlane&, ThreadPool*);
template void filterRows(const DoublePlane&, const FilterKernel&, DoublePlane&, ThreadPool*);
template void filterColumns(const FloatPlane&, const FilterKernel&, FloatPlane&, ThreadPool*);
template void filterColumns(const DoublePlane&, const FilterKernel&, DoublePlane&, ThreadPool*);

FilterKernel gaussianKernel(double sigmaPixels, int radius) {
    FilterKernel kernel;
    double sum = 0.0;
    for (int i = -radius; i <= radius; ++i) {
        kernel.push_back(std::exp(-(i * i) / (2.0 * sigmaPixels * sigmaPixels)));
        sum += kernel.back();
    }
    for (double& weight : kernel) weight /= sum;
    return kernel;
}

}  // namespace fluid
