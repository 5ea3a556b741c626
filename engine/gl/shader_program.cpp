#include "engine/gl/shader_program.h"

#include <fstream>
#include <sstream>
#include <utility>

#include "engine/gl/gl_check.h"
#include "engine/gl/graphics_error.h"

namespace fluid {

namespace {

std::string readFile(const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) throw GraphicsError("cannot read shader " + path.string());
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

std::string joinNames(const std::vector<std::string>& files) {
    std::string names;
    for (std::size_t i = 0; i < files.size(); ++i) {
        names += (i == 0 ? "" : " + ") + files[i];
    }
    return names;
}

// A driver's info log on one line, its lines joined by " | " (errors are one line each).
std::string oneLine(std::string log) {
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
    std::string joined;
    for (const char c : log) joined += c == '\n' ? std::string(" | ") : std::string(1, c);
    return joined;
}

std::string shaderLog(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    return log.c_str();
}

std::string programLog(GLuint program) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    return log.c_str();
}

GLuint compileStage(const std::filesystem::path& shaderDir, const ShaderStage& stage) {
    std::string source = "#version 450 core\n";
    std::string legend;
    for (std::size_t i = 0; i < stage.files.size(); ++i) {
        source += "#line 1 " + std::to_string(i) + "\n" + readFile(shaderDir / stage.files[i]);
        source += "\n";
        legend += (i == 0 ? "" : ", ") + std::to_string(i) + " = " + stage.files[i];
    }
    const GLuint shader = glCreateShader(stage.type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    try {
        FLUID_GL_CHECK("compile shader");
    } catch (...) {
        glDeleteShader(shader);
        throw;
    }
    if (ok != GL_TRUE) {
        const std::string log = shaderLog(shader);
        glDeleteShader(shader);
        throw GraphicsError((shaderDir / stage.files.back()).string() +
                            ": compile failed (source numbers: " + legend + "): " + oneLine(log));
    }
    return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const std::filesystem::path& shaderDir,
                             const std::vector<ShaderStage>& stages) {
    for (const ShaderStage& stage : stages) {
        m_name += (m_name.empty() ? "" : " | ") + joinNames(stage.files);
    }
    std::vector<GLuint> shaders;
    try {
        for (const ShaderStage& stage : stages) shaders.push_back(compileStage(shaderDir, stage));
    } catch (...) {
        for (GLuint shader : shaders) glDeleteShader(shader);
        throw;
    }
    m_program = glCreateProgram();
    for (GLuint shader : shaders) glAttachShader(m_program, shader);
    glLinkProgram(m_program);
    // Shaders are flagged for deletion now; GL frees them with the program.
    for (GLuint shader : shaders) glDeleteShader(shader);
    GLint ok = GL_FALSE;
    glGetProgramiv(m_program, GL_LINK_STATUS, &ok);
    try {
        FLUID_GL_CHECK("link shader program");
    } catch (...) {
        glDeleteProgram(m_program);  // a constructor that throws runs no destructor
        throw;
    }
    if (ok != GL_TRUE) {
        const std::string log = programLog(m_program);
        glDeleteProgram(m_program);
        m_program = 0;
        throw GraphicsError(shaderDir.string() + ": link failed for " + m_name + ": " +
                            oneLine(log));
    }
}

ShaderProgram::~ShaderProgram() {
    if (m_program != 0) glDeleteProgram(m_program);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : m_program(std::exchange(other.m_program, 0)), m_name(std::move(other.m_name)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
    if (this != &other) {
        if (m_program != 0) glDeleteProgram(m_program);
        m_program = std::exchange(other.m_program, 0);
        m_name = std::move(other.m_name);
    }
    return *this;
}

void ShaderProgram::use() const {
    glUseProgram(m_program);
}

GLint ShaderProgram::uniformLocation(const char* name) const {
    const GLint location = glGetUniformLocation(m_program, name);
    FLUID_GL_CHECK("glGetUniformLocation");
    if (location < 0) throw GraphicsError(m_name + ": no active uniform " + name);
    return location;
}

}  // namespace fluid
