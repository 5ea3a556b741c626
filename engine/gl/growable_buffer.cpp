#include "engine/gl/growable_buffer.h"

#include <algorithm>

#include "engine/gl/gl_check.h"

namespace fluid {

namespace {
constexpr std::size_t kMinimumCapacityBytes = 64 * 1024;
}

GrowableBuffer::GrowableBuffer() : m_buffer(GlObjectType::Buffer) {}

bool GrowableBuffer::reserve(std::size_t bytes) {
    if (bytes <= m_capacityBytes) return false;
    const std::size_t grown = m_capacityBytes + m_capacityBytes / 2;
    const std::size_t capacity = std::max({bytes, grown, kMinimumCapacityBytes});
    glNamedBufferData(m_buffer.id(), static_cast<GLsizeiptr>(capacity), nullptr, GL_DYNAMIC_DRAW);
    FLUID_GL_CHECK("grow buffer (glNamedBufferData)");
    // Counted only once GL has the store: after GL_OUT_OF_MEMORY it has none.
    m_capacityBytes = capacity;
    ++m_allocationCount;
    return true;
}

void GrowableBuffer::upload(const void* data, std::size_t bytes) {
    reserve(bytes);
    if (bytes == 0) return;
    glNamedBufferSubData(m_buffer.id(), 0, static_cast<GLsizeiptr>(bytes), data);
    FLUID_GL_CHECK("upload buffer (glNamedBufferSubData)");
}

}  // namespace fluid
