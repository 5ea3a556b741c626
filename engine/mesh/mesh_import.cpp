#include "engine/mesh/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <fstream>
#include <limits>

#include "engine/io/output_error.h"

namespace fluid {

namespace {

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
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        throw InputError(name + ": is a directory, not a mesh file");
    if (!std::filesystem::is_regular_file(path, error))
        throw InputError(name + ": no such mesh file");
    if (extension == ".ply") requireWholePlyHeader(path);

    Assimp::Importer importer;
    // ValidateDataStructure turns out-of-range indices of a truncated file into an error; without
    // it the later steps read past the arrays (a binary PLY cut short crashed).
    const aiScene* scene =
        importer.ReadFile(name, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                    aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                                    aiProcess_PreTransformVertices | aiProcess_SortByPType);
    if (scene == nullptr) {
        std::string reason = importer.GetErrorString();
        std::replace(reason.begin(), reason.end(), '\n', ' ');
        throw InputError(name + ": cannot read mesh (" + reason + ")");
    }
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
