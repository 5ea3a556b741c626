// importMesh reads each shipped format with the right triangles and bounds, makes normals when
// the file has none, and turns every bad file into one InputError line naming it.
#include "engine/mesh/mesh_import.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

#include "engine/io/output_error.h"
#include "engine/mesh/mesh_transform.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

namespace fs = std::filesystem;

fs::path asset(const std::string& name) {
    return test::sourceDir() / "scenes" / "assets" / name;
}

void writeFile(const fs::path& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary);
    out << content;
}

std::string importError(const fs::path& path) {
    try {
        importMesh(path);
    } catch (const InputError& error) {
        return error.what();
    }
    return "(no error)";
}

void expectBounds(const Aabb& box, const Vec3& lo, const Vec3& hi, float tolerance) {
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(box.lo[axis], lo[axis], tolerance) << "lo axis " << axis;
        EXPECT_NEAR(box.hi[axis], hi[axis], tolerance) << "hi axis " << axis;
    }
}

void expectUnitNormals(const MeshData& mesh) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const Vec3& n : mesh.normals) ASSERT_NEAR(length(n), 1.0f, 1e-4f);
}

// Normals point away from the centre of a convex mesh (the generated ones included).
void expectOutwardNormals(const MeshData& mesh) {
    const Vec3 centre = mesh.bounds.center();
    std::size_t inward = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (dot(mesh.normals[i], mesh.positions[i] - centre) <= 0.0f) ++inward;
    EXPECT_EQ(inward, 0u);
}

TEST(MeshImport, StepsObjHasThreeBoxesWithUvs) {
    const MeshData mesh = importMesh(asset("steps.obj"));
    EXPECT_EQ(mesh.triangleCount(), 3u * 6u * 2u);
    // 4 corners for each of the 18 quads, less the 8 corners two boxes share with the same
    // normal and UV (joined): flat faces keep their own normals.
    EXPECT_EQ(mesh.positions.size(), 3u * 6u * 4u - 8u);
    EXPECT_EQ(mesh.texCoords.size(), mesh.positions.size());
    expectBounds(mesh.bounds, {-0.15f, 0.0f, -0.15f}, {0.15f, 0.18f, 0.15f}, 1e-5f);
    expectUnitNormals(mesh);
    for (const Vec3& n : mesh.normals)
        EXPECT_NEAR(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f, 1e-5f) << "axis-aligned";
}

// No FBX asset ships (no free FBX writer here), so assimp's own exporter writes one from the
// OBJ, and importMesh must read back the same triangles in the same place. ASCII FBX: Debian's
// assimp 5.2 cannot read its own binary FBX export ("block offset is out of range").
TEST(MeshImport, FbxWrittenByAssimpReadsBackLikeItsSource) {
    test::TempDirectory dir("mesh_fbx");
    Assimp::Importer reader;
    const aiScene* source = reader.ReadFile(asset("steps.obj").string(), 0);
    ASSERT_NE(source, nullptr) << reader.GetErrorString();
    const fs::path fbx = dir.path() / "steps.fbx";
    Assimp::Exporter writer;
    ASSERT_EQ(writer.Export(source, "fbxa", fbx.string()), aiReturn_SUCCESS)
        << writer.GetErrorString();

    const MeshData fromObj = importMesh(asset("steps.obj"));
    const MeshData fromFbx = importMesh(fbx);
    EXPECT_EQ(fromFbx.triangleCount(), fromObj.triangleCount());
    expectBounds(fromFbx.bounds, fromObj.bounds.lo, fromObj.bounds.hi, 1e-4f);
    expectUnitNormals(fromFbx);
}

TEST(MeshImport, RockGlbGetsSmoothNormalsGenerated) {
    const MeshData mesh = importMesh(asset("rock.glb"));
    EXPECT_EQ(mesh.triangleCount(), 20u * 64u);  // icosphere subdivided three times
    EXPECT_TRUE(mesh.texCoords.empty());
    EXPECT_NEAR(mesh.bounds.lo.y, 0.0f, 1e-6f);
    EXPECT_GT(mesh.bounds.hi.y, 0.12f);
    EXPECT_LT(mesh.bounds.hi.y, 0.25f);
    EXPECT_GT(mesh.bounds.size().x, 0.2f);
    EXPECT_LT(mesh.bounds.size().x, 0.35f);
    expectUnitNormals(mesh);
    // The file has no normals; smooth ones mostly point out of the boulder's centre.
    const Vec3 centre = mesh.bounds.center();
    std::size_t outward = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (dot(mesh.normals[i], mesh.positions[i] - centre) > 0.0f) ++outward;
    EXPECT_GT(outward, mesh.positions.size() * 95 / 100);
}

TEST(MeshImport, ColumnPlyKeepsItsNormals) {
    const MeshData mesh = importMesh(asset("column.ply"));
    EXPECT_EQ(mesh.triangleCount(), 5u * 2u + 24u * 2u + 24u);
    expectBounds(mesh.bounds, {-0.075f, 0.0f, -0.075f}, {0.075f, 0.5f, 0.075f}, 1e-5f);
    expectUnitNormals(mesh);
    // The cap's normals stay straight up (a smoothing importer would tilt them at the rim).
    std::size_t up = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (mesh.positions[i].y > 0.499f && mesh.normals[i].y > 0.999f) ++up;
    EXPECT_GE(up, 25u);
}

TEST(MeshImport, ObjWithoutNormalsGetsOutwardNormals) {
    test::TempDirectory dir("mesh_no_normals");
    // A unit cube of 6 quads, no "vn": triangulated to 12 triangles, normals generated.
    writeFile(dir.path() / "cube.obj",
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
              "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n");
    const MeshData mesh = importMesh(dir.path() / "cube.obj");
    EXPECT_EQ(mesh.triangleCount(), 12u);
    EXPECT_EQ(mesh.positions.size(), 8u);  // shared corners joined
    expectBounds(mesh.bounds, {0, 0, 0}, {1, 1, 1}, 0.0f);
    expectUnitNormals(mesh);
    expectOutwardNormals(mesh);
}

TEST(MeshImport, AsciiStlAndPly) {
    test::TempDirectory dir("mesh_stl_ply");
    // A tetrahedron with counter-clockwise faces seen from outside.
    writeFile(dir.path() / "tetra.stl",
              "solid tetra\n"
              "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\n"
              "endloop\nendfacet\n"
              "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\n"
              "endloop\nendfacet\n"
              "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\n"
              "endloop\nendfacet\n"
              "facet normal 0.577 0.577 0.577\nouter loop\nvertex 1 0 0\nvertex 0 1 0\n"
              "vertex 0 0 1\nendloop\nendfacet\n"
              "endsolid tetra\n");
    const MeshData stl = importMesh(dir.path() / "tetra.stl");
    EXPECT_EQ(stl.triangleCount(), 4u);
    expectBounds(stl.bounds, {0, 0, 0}, {1, 1, 1}, 0.0f);
    expectUnitNormals(stl);

    writeFile(dir.path() / "quad.ply",
              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
              "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
              "end_header\n0 0 0\n2 0 0\n2 0 3\n0 0 3\n4 0 3 2 1\n");
    const MeshData ply = importMesh(dir.path() / "quad.ply");
    EXPECT_EQ(ply.triangleCount(), 2u);
    expectBounds(ply.bounds, {0, 0, 0}, {2, 0, 3}, 0.0f);
    expectUnitNormals(ply);
    for (const Vec3& n : ply.normals) EXPECT_NEAR(std::abs(n.y), 1.0f, 1e-5f);
}

TEST(MeshImport, ExtensionIsCaseInsensitive) {
    test::TempDirectory dir("mesh_upper_case");
    writeFile(dir.path() / "TRI.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(importMesh(dir.path() / "TRI.OBJ").triangleCount(), 1u);
}

TEST(MeshImport, MissingFile) {
    EXPECT_EQ(importError("/nonexistent/rock.glb"), "/nonexistent/rock.glb: no such mesh file");
}

TEST(MeshImport, UnsupportedExtension) {
    test::TempDirectory dir("mesh_unsupported");
    writeFile(dir.path() / "rock.blend", "BLENDER");
    EXPECT_EQ(importError(dir.path() / "rock.blend"),
              (dir.path() / "rock.blend").string() +
                  ": unsupported mesh format \".blend\" (use one of .obj, .ply, .stl, .gltf, "
                  ".glb, .fbx)");
    writeFile(dir.path() / "noextension", "v 0 0 0\n");
    EXPECT_NE(importError(dir.path() / "noextension").find("unsupported mesh format \"\""),
              std::string::npos);
}

TEST(MeshImport, GarbageContentIsAnErrorNotACrash) {
    test::TempDirectory dir("mesh_garbage");
    std::string garbage;
    for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919 + 13) % 251);
    for (const std::string name : {"junk.glb", "junk.ply", "junk.fbx", "junk.gltf"}) {
        writeFile(dir.path() / name, garbage);
        const std::string message = importError(dir.path() / name);
        EXPECT_EQ(message.rfind((dir.path() / name).string() + ": ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        EXPECT_NE(message, "(no error)") << name;
    }
    writeFile(dir.path() / "truncated.glb", "glTF\x02");
    EXPECT_NE(importError(dir.path() / "truncated.glb").find(": cannot read mesh ("),
              std::string::npos);
}

// importError(path) in a child process that is killed after `seconds`: "(timed out)" then, or
// "(crashed)" when the import ended the process, so that a hanging or crashing import fails the
// test instead of ending the suite.
std::string importErrorInChild(const fs::path& path, int seconds) {
    int pipeEnds[2];
    if (pipe(pipeEnds) != 0) return "(no pipe)";
    const pid_t child = fork();
    if (child == 0) {
        close(pipeEnds[0]);
        const std::string message = importError(path);
        const ssize_t written = write(pipeEnds[1], message.data(), message.size());
        _exit(written == static_cast<ssize_t>(message.size()) ? 0 : 1);
    }
    close(pipeEnds[1]);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    pid_t done = 0;
    while ((done = waitpid(child, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::string message;
    if (done == 0) {
        kill(child, SIGKILL);
        waitpid(child, &status, 0);
        message = "(timed out)";
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        message = "(crashed)";
    } else {
        char buffer[512];
        ssize_t n = 0;
        while ((n = read(pipeEnds[0], buffer, sizeof buffer)) > 0) message.append(buffer, n);
    }
    close(pipeEnds[0]);
    return message;
}

// assimp 5.2 loops forever on a PLY header cut short before end_header (the file is now read
// first), and reads out of bounds on a binary PLY whose faces are cut off (its data validation
// is now on): both must be one-line errors.
TEST(MeshImport, TruncatedPlyIsAnErrorNotAHangOrCrash) {
    test::TempDirectory dir("mesh_truncated_ply");
    std::ifstream in(asset("column.ply"), std::ios::binary);
    const std::string column{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const std::size_t headerEnd = column.find("end_header\n");
    ASSERT_NE(headerEnd, std::string::npos);

    const fs::path cutHeader = dir.path() / "cut_header.ply";
    writeFile(cutHeader, column.substr(0, headerEnd / 2));
    EXPECT_EQ(importErrorInChild(cutHeader, 20),
              cutHeader.string() + ": PLY header has no end_header line (truncated file?)");

    const fs::path cutFaces = dir.path() / "cut_faces.ply";
    writeFile(cutFaces, column.substr(0, headerEnd + 11 + 100));  // 100 bytes of vertices
    const std::string message = importErrorInChild(cutFaces, 20);
    EXPECT_EQ(message.rfind(cutFaces.string() + ": face ", 0), 0u) << message;
    EXPECT_NE(message.find("(truncated or corrupt file?)"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// assimp's glTF and FBX parsers recurse per level and ran out of stack on a 600 kB glTF nested
// 300 000 deep (exit 139); non-finite vertices were taken as they were.
TEST(MeshImport, DeepNestingAndNonFiniteVerticesAreErrors) {
    test::TempDirectory dir("mesh_nesting");
    const std::string deep = std::string(300000, '[') + std::string(300000, ']');
    writeFile(dir.path() / "deep.gltf", R"({"asset":{"version":"2.0"},"extras":)" + deep + "}");
    EXPECT_EQ(importErrorInChild(dir.path() / "deep.gltf", 20),
              (dir.path() / "deep.gltf").string() +
                  ": nested more than 1000 levels deep (corrupt file?)");
    writeFile(dir.path() / "nan.obj", "v 1 0 0\nv 0 1 0\nv nan 0.5 0\nf 1 2 3\n");
    EXPECT_EQ(importErrorInChild(dir.path() / "nan.obj", 20),
              (dir.path() / "nan.obj").string() +
                  ": a vertex is not finite, (nan, 0.5, 0): NaN, infinite or beyond a float's "
                  "range (±3.4e38)");
    writeFile(dir.path() / "huge.obj", "v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(importErrorInChild(dir.path() / "huge.obj", 20),
              (dir.path() / "huge.obj").string() +
                  ": a vertex is not finite, (inf, 0, 0): NaN, infinite or beyond a float's "
                  "range (±3.4e38)");
    // Lines and points beside triangles are still dropped, not refused.
    writeFile(dir.path() / "mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nl 1 4\n");
    EXPECT_EQ(importMesh(dir.path() / "mixed.obj").indices.size(), 3u);
}

// A pipe named inside a mesh (an OBJ's material library, a glTF's buffer) blocked the import until
// a second signal; now it reads as a missing file.
TEST(MeshImport, PipeNamedInsideAMeshIsNotOpened) {
    test::TempDirectory dir("mesh_named_pipe");
    ASSERT_EQ(mkfifo((dir.path() / "pipe.mtl").c_str(), 0600), 0);
    ASSERT_EQ(mkfifo((dir.path() / "pipe.bin").c_str(), 0600), 0);
    writeFile(dir.path() / "with_pipe.obj",
              "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(importErrorInChild(dir.path() / "with_pipe.obj", 20), "(no error)");
    writeFile(
        dir.path() / "with_pipe.gltf",
        R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "pipe.bin", "byteLength": 36}]})");
    const std::string message = importErrorInChild(dir.path() / "with_pipe.gltf", 20);
    EXPECT_EQ(message.rfind((dir.path() / "with_pipe.gltf").string() + ": cannot read mesh (", 0),
              0u)
        << message;
}

TEST(MeshImport, DirectoryIsNamedAsOne) {
    test::TempDirectory dir("mesh_directory");
    fs::create_directory(dir.path() / "rock.obj");
    EXPECT_EQ(importError(dir.path() / "rock.obj"),
              (dir.path() / "rock.obj").string() + ": is a directory, not a mesh file");
}

// A pipe, or a link to a device, exists: it is named as what it is, not as missing.
TEST(MeshImport, PipeIsNamedAsNotARegularFile) {
    test::TempDirectory dir("mesh_pipe");
    const fs::path pipe = dir.path() / "rock.obj";
    ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
    EXPECT_EQ(importError(pipe), pipe.string() + ": not a regular file (a device, pipe or socket)");
    fs::create_symlink("/dev/zero", dir.path() / "zero.ply");
    EXPECT_EQ(
        importError(dir.path() / "zero.ply"),
        (dir.path() / "zero.ply").string() + ": not a regular file (a device, pipe or socket)");
}

TEST(MeshImport, NoTriangles) {
    test::TempDirectory dir("mesh_no_triangles");
    writeFile(dir.path() / "lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\nl 2 3\n");
    const fs::path lines = dir.path() / "lines.obj";
    EXPECT_EQ(importError(lines), lines.string() + ": mesh has no triangles");
    writeFile(dir.path() / "empty.obj", "# nothing here\n");
    const std::string empty = importError(dir.path() / "empty.obj");
    EXPECT_EQ(empty.rfind((dir.path() / "empty.obj").string() + ": ", 0), 0u) << empty;
}

TEST(MeshTransform, ScaleThenRotateXYZThenTranslate) {
    MeshData mesh;
    mesh.positions = {{1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
    MeshPlacement placement;
    placement.position = {10.0f, 0.0f, 0.0f};
    placement.scale = {2.0f, 1.0f, 1.0f};
    // X first leaves (2, 0, 0); Y by 90° turns it to (0, 0, -2); Z then leaves it there.
    placement.rotationDegrees = {90.0f, 90.0f, 90.0f};
    const Aabb box = placedBounds(mesh, placement);
    expectBounds(box, {10.0f, 0.0f, -2.0f}, {10.0f, 0.0f, 0.0f}, 1e-5f);
    // Z alone turns +x into +y.
    placement.rotationDegrees = {0.0f, 0.0f, 90.0f};
    expectBounds(placedBounds(mesh, placement), {10.0f, 0.0f, 0.0f}, {10.0f, 2.0f, 0.0f}, 1e-5f);
}

}  // namespace
}  // namespace fluid
