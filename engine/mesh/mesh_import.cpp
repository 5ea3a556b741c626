#include "engine/mesh/mesh_import.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/stat.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>

#include "engine/io/input_file.h"
#include "engine/io/output_error.h"

namespace fluid {

namespace {

// assimp's file access, refusing anything but regular files: a mesh names other files (an OBJ's
// mtllib, a glTF's buffer uri), and one that was a pipe with no writer blocked the import, deaf to
// the first Ctrl-C. Refused, the file reads as missing: an OBJ goes on without its materials, a
// glTF fails with assimp's message.
class RegularFilesOnly final : public Assimp::DefaultIOSystem {
  public:
    bool Exists(const char* file) const override { return isRegularFile(file); }

    Assimp::IOStream* Open(const char* file, const char* mode) override {
        if (!isRegularFile(file)) return nullptr;
        return DefaultIOSystem::Open(file, mode);
    }

  private:
    static bool isRegularFile(const char* file) {
        struct stat info {};
        return file != nullptr && stat(file, &info) == 0 && S_ISREG(info.st_mode);
    }
};

std::string lowerExtension(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

std::string extensionList() {
    std::string text;
    for (const auto& extension : supportedMeshExtensions())
        text += (text.empty() ? "" : ", ") + extension;
    return text;
}

// Appends one assimp mesh's vertices and triangles to out.
void appendTriangles(const aiMesh& mesh, MeshData& out, bool& anyTexCoords) {
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    const bool hasTexCoords = mesh.HasTextureCoords(0);
    anyTexCoords = anyTexCoords || hasTexCoords;
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
        const aiVector3D& p = mesh.mVertices[i];
        const aiVector3D& n = mesh.mNormals[i];
        out.positions.push_back({p.x, p.y, p.z});
        const float length = n.Length();
        // Degenerate triangles can leave zero normals; any unit vector is then as good.
        out.normals.push_back(length > 0.0f ? Vec3{n.x / length, n.y / length, n.z / length}
                                            : Vec3{0.0f, 1.0f, 0.0f});
        if (hasTexCoords)
            out.texCoords.push_back({mesh.mTextureCoords[0][i].x, mesh.mTextureCoords[0][i].y});
        else
            out.texCoords.push_back({});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines
        for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
}

Aabb boundsOf(const std::vector<Vec3>& positions) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    Aabb box{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
    for (const Vec3& p : positions) {
        box.lo = minVec(box.lo, p);
        box.hi = maxVec(box.hi, p);
    }
    return box;
}

// assimp 5.2's PLY reader loops forever on a header cut short before "end_header", so the header
// is read here first. It is text, one keyword per line, and short: a megabyte without its end is
// no PLY header either.
void requireWholePlyHeader(const std::filesystem::path& path) {
    constexpr std::size_t kMaxHeaderBytes = 1 << 20;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
    std::string line;
    std::size_t read = 0;
    bool first = true;
    while (read < kMaxHeaderBytes && std::getline(in, line)) {
        read += line.size() + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (first && line != "ply")
            throw InputError(path.string() + ": not a PLY file (it does not start with \"ply\")");
        first = false;
        if (line == "end_header") return;
    }
    throw InputError(path.string() + ": PLY header has no end_header line (truncated file?)");
}

// assimp's glTF (rapidjson) and FBX parsers recurse once per nesting level and run out of stack
// on a file nested some 10⁵ deep (a 600 kB glTF crashed). Real files nest a few dozen levels, so
// the brackets ({[ for JSON, { for ASCII FBX; in strings they do not count) are counted here
// first. A GLB's JSON is its first chunk; binary FBX is left to assimp.
void requireShallowNesting(const std::filesystem::path& path, const std::string& extension) {
    constexpr int kMaxDepth = 1000;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
    std::size_t limit = std::numeric_limits<std::size_t>::max();
    if (extension == ".glb") {
        unsigned char header[20] = {};  // magic, version, length; JSON chunk length and type
        if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return;  // assimp says why
        limit = header[12] | header[13] << 8 | header[14] << 16 | std::size_t{header[15]} << 24;
    } else if (extension == ".fbx") {
        char magic[18] = {};
        in.read(magic, sizeof magic);
        if (std::string(magic, sizeof magic) == "Kaydara FBX Binary") return;
        in.clear();
        in.seekg(0);
    }
    const bool json = extension != ".fbx";
    int depth = 0;
    bool inString = false, escaped = false, inComment = false;
    for (std::size_t i = 0; i < limit; ++i) {
        const int c = in.get();
        if (c == EOF) break;
        if (inComment) {
            inComment = c != '\n';
        } else if (inString) {
            inString = escaped || c != '"';
            escaped = !escaped && json && c == '\\';
        } else if (c == '"') {
            inString = true;
        } else if (!json && c == ';') {
            inComment = true;
        } else if (c == '{' || (json && c == '[')) {
            if (++depth > kMaxDepth)
                throw InputError(path.string() + ": nested more than " + std::to_string(kMaxDepth) +
                                 " levels deep (corrupt file?)");
        } else if (c == '}' || (json && c == ']')) {
            --depth;
        }
    }
}

// A coordinate as a user wrote it, near enough to find it in the file: "0.25", "nan", "inf".
std::string coordinateText(float value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", static_cast<double>(value));
    return text;
}

// What assimp's reader left before any post-processing, which trusts it: a face index past the
// vertices (a truncated binary PLY; the steps after then read out of bounds), or a vertex that is
// not finite (OBJ "v nan", STL and PLY with NaN or 1e999). "" when the data is sound. A vertex
// is named by its coordinates: assimp's OBJ reader numbers face corners, not the file's vertices.
std::string whyMeshDataIsBroken(const aiScene& scene) {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh& mesh = *scene.mMeshes[m];
        for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
            const aiVector3D& v = mesh.mVertices[i];
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                return "a vertex is not finite, (" + coordinateText(v.x) + ", " +
                       coordinateText(v.y) + ", " + coordinateText(v.z) +
                       "): NaN, infinite or beyond a float's range (±3.4e38)";
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            for (unsigned k = 0; k < face.mNumIndices; ++k)
                if (face.mIndices[k] >= mesh.mNumVertices)
                    return "face " + std::to_string(f) + " names vertex " +
                           std::to_string(face.mIndices[k]) + " of " +
                           std::to_string(mesh.mNumVertices) + " (truncated or corrupt file?)";
        }
    }
    return "";
}

}  // namespace

const std::vector<std::string>& supportedMeshExtensions() {
    static const std::vector<std::string> kExtensions = {".obj",  ".ply", ".stl",
                                                         ".gltf", ".glb", ".fbx"};
    return kExtensions;
}

MeshData importMesh(const std::filesystem::path& path) {
    const std::string name = path.string();
    const std::string extension = lowerExtension(path);
    const auto& supported = supportedMeshExtensions();
    if (std::find(supported.begin(), supported.end(), extension) == supported.end())
        throw InputError(name + ": unsupported mesh format \"" + extension + "\" (use one of " +
                         extensionList() + ")");
    requireInputFile(path, "mesh file");
    if (extension == ".ply") requireWholePlyHeader(path);

    if (extension == ".gltf" || extension == ".glb" || extension == ".fbx")
        requireShallowNesting(path, extension);

    Assimp::Importer importer;
    importer.SetIOHandler(new RegularFilesOnly);  // the importer owns and deletes it
    const auto failure = [&] {
        std::string reason = importer.GetErrorString();
        std::replace(reason.begin(), reason.end(), '\n', ' ');
        return InputError(name + ": cannot read mesh (" + reason + ")");
    };
    // Read first, checked, then post-processed (which trusts the indices).
    if (importer.ReadFile(name, 0) == nullptr) throw failure();
    const std::string broken = whyMeshDataIsBroken(*importer.GetScene());
    if (!broken.empty()) throw InputError(name + ": " + broken);
    const aiScene* scene = importer.ApplyPostProcessing(
        aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
        aiProcess_PreTransformVertices | aiProcess_SortByPType);
    if (scene == nullptr) throw failure();
    MeshData mesh;
    bool anyTexCoords = false;
    // SortByPType left each part one primitive type: points and lines are skipped here.
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
        const aiMesh& part = *scene->mMeshes[i];
        if (part.HasNormals() && (part.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0)
            appendTriangles(part, mesh, anyTexCoords);
    }
    if (mesh.indices.empty()) throw InputError(name + ": mesh has no triangles");
    if (!anyTexCoords) mesh.texCoords.clear();
    mesh.bounds = boundsOf(mesh.positions);
    return mesh;
}

}  // namespace fluid
