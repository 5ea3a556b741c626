#include <cuda_runtime.h>

#include "sim/cuda/cuda_devices.h"

namespace fluid {

bool cudaCompiledIn() {
    return true;
}

std::vector<CudaDeviceInfo> listCudaDevices(std::string& whyNone) {
    std::vector<CudaDeviceInfo> devices;
    int count = 0;
    const cudaError_t status = cudaGetDeviceCount(&count);
    if (status != cudaSuccess) {
        whyNone = std::string("CUDA runtime: ") + cudaGetErrorString(status);
        (void)cudaGetLastError();  // handled here; not to be reported by the next launch check
        return devices;
    }
    if (count == 0) whyNone = "the CUDA runtime reports no device";
    for (int i = 0; i < count; ++i) {
        cudaDeviceProp prop{};
        const cudaError_t propStatus = cudaGetDeviceProperties(&prop, i);
        if (propStatus != cudaSuccess) {
            whyNone = std::string("cudaGetDeviceProperties: ") + cudaGetErrorString(propStatus);
            (void)cudaGetLastError();  // as above
            continue;
        }
        devices.push_back({i, prop.name, prop.major, prop.minor, prop.totalGlobalMem});
    }
    return devices;
}

}  // namespace fluid
