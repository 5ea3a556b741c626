#include "engine/scene/scene_loader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/output_error.h"
#include "engine/mesh/mesh_import.h"
#include "engine/mesh/mesh_transform.h"
#include "engine/mesh/texture_image.h"
#include "engine/scene/json_reader.h"
#include "engine/scene/scene_file.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/obstacles/obstacle_solid.h"
#include "sim/obstacles/triangle_collider.h"
#include "sim/sph/periodic_domain.h"
#include "sim/sph/sph_constants.h"

namespace fluid {

namespace {

using nlohmann::json;

// A scene of more particles than this is almost surely a unit mistake (mm for m).
constexpr double kMaxParticles = 64.0e6;
constexpr float kMaxGravity = 1e4f;        // m/s² per axis
constexpr int kMaxFrames = 1000000;        // of /output/frames, and what a duration gives
constexpr int kMaxTextureSide = 16384;     // px, OpenGL 4.5's GL_MAX_TEXTURE_SIZE minimum
constexpr float kMaxLightColour = 100.0f;  // linear RGB, as sun_intensity's range

std::string componentName(int axis) {
    return std::string(1, "xyz"[axis]);
}

Aabb readBox(JsonObjectReader& reader, const std::string& what) {
    if (!reader.has("min")) reader.fail(reader.pointerOf("min"), "is required for " + what);
    if (!reader.has("max")) reader.fail(reader.pointerOf("max"), "is required for " + what);
    const Aabb box{reader.vec3("min", {}), reader.vec3("max", {})};
    for (int axis = 0; axis < 3; ++axis)
        if (!(box.hi[axis] > box.lo[axis]))
            reader.fail(reader.pointerOf("max"), "must be greater than " + reader.pointerOf("min") +
                                                     " in " + componentName(axis));
    return box;
}

// domain/periodic: [x, y, z] booleans (SphParams::periodic), checked against the solver once it
// is read: each periodic axis at least 3 smoothing radii long (the grid's rule).
void readPeriodicAxes(JsonObjectReader& domain, SphParams& sph) {
    const json& value = domain.child("periodic");
    if (value.is_null()) return;
    if (!value.is_array() || value.size() != 3)
        domain.fail(domain.pointerOf("periodic"), "must be an array of 3 booleans (x, y, z)");
    for (int axis = 0; axis < 3; ++axis) {
        if (!value[static_cast<std::size_t>(axis)].is_boolean())
            domain.fail(domain.pointerOf("periodic") + "/" + std::to_string(axis),
                        "must be true or false");
        sph.periodic[static_cast<std::size_t>(axis)] = value[static_cast<std::size_t>(axis)];
    }
}

void checkPeriodicAxes(const std::string& file, const SphParams& sph) {
    for (int axis = 0; axis < 3; ++axis) {
        if (!sph.periodic[static_cast<std::size_t>(axis)]) continue;
        const std::string pointer = file + ": /domain/periodic/" + std::to_string(axis) + ": ";
        const float h = sph.smoothingRatio * sph.particleSpacing;  // m
        if (sph.domain.size()[axis] < 3.0f * h * 1.0002f)
            throw SceneError(pointer + "the domain's " + componentName(axis) +
                             " length must be at least 3 smoothing radii (" +
                             std::to_string(3.0f * h) + " m) to be periodic");
    }
}

std::size_t latticeCount(float extent, float spacing) {
    return static_cast<std::size_t>(std::floor(extent / spacing + 1e-4f));
}

void readFluid(const json& blocks, const std::string& file, SceneDesc& scene) {
    if (blocks.is_null()) return;
    if (!blocks.is_array()) throw SceneError(file + ": /fluid: must be an array of blocks");
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        JsonObjectReader block(blocks[i], file, "/fluid/" + std::to_string(i));
        FluidBlock fluidBlock;
        fluidBlock.box = readBox(block, "a fluid block");
        fluidBlock.velocity = block.vec3("velocity", {});
        // Below half a spacing, so that each particle keeps to its own lattice cell.
        fluidBlock.jitter = static_cast<float>(block.number("jitter", 0.0, 0.0, 0.45));
        for (int axis = 0; axis < 3; ++axis) {
            if (fluidBlock.box.lo[axis] < scene.sph.domain.lo[axis] - 1e-6f)
                block.fail(
                    block.pointerOf("min"),
                    "must lie inside /domain (" + componentName(axis) + " is below /domain/min)");
            if (fluidBlock.box.hi[axis] > scene.sph.domain.hi[axis] + 1e-6f)
                block.fail(
                    block.pointerOf("max"),
                    "must lie inside /domain (" + componentName(axis) + " is above /domain/max)");
        }
        block.finish();
        scene.sph.fluidBlocks.push_back(fluidBlock);
    }
}

void readMaterial(JsonObjectReader& material, SceneDesc& scene) {
    SphParams& sph = scene.sph;
    sph.restDensity = float(material.positiveNumber("rest_density", sph.restDensity, 1e5));
    sph.dynamicViscosity = float(material.number("viscosity", sph.dynamicViscosity, 0.0, 1e4));
    sph.speedOfSound = float(material.number("speed_of_sound", sph.speedOfSound, 0.0, 1e5));
    sph.taitExponent = float(material.number("tait_exponent", sph.taitExponent, 1.0, 10.0));
    FluidLook& look = scene.fluid;
    look.color = material.colour("color", look.color, 1.0f, "(linear RGB)");
    look.absorption = material.vec3("absorption", look.absorption);
    for (int i = 0; i < 3; ++i)
        if (look.absorption[i] < 0.0f)
            material.fail(material.pointerOf("absorption") + "/" + std::to_string(i),
                          "must be at least 0 (1/m)");
    look.ior = float(material.number("ior", look.ior, 1.0, 2.0));
    look.roughness = float(material.number("roughness", look.roughness, 0.0, 1.0));
    look.refraction = material.boolean("refraction", look.refraction);
}

void readSolver(JsonObjectReader& solver, SphParams& sph) {
    const std::string method = solver.choice("method", "wcsph", {"wcsph", "dfsph"});
    sph.method = method == "dfsph" ? PressureSolver::Dfsph : PressureSolver::Wcsph;
    sph.densityErrorTolerance =
        float(solver.positiveNumber("density_tolerance", sph.densityErrorTolerance, 0.1));
    sph.divergenceErrorTolerance =
        float(solver.positiveNumber("divergence_tolerance", sph.divergenceErrorTolerance, 1e3));
    sph.minPressureIterations =
        solver.integer("min_iterations", sph.minPressureIterations, 0, 10000);
    sph.maxPressureIterations =
        solver.integer("max_iterations", sph.maxPressureIterations, 1, 10000);
    if (sph.maxPressureIterations < sph.minPressureIterations)
        solver.fail(solver.pointerOf("max_iterations"),
                    "must be at least " + solver.pointerOf("min_iterations"));
    sph.particleSpacing = float(solver.positiveNumber("spacing", sph.particleSpacing, 10.0));
    sph.smoothingRatio = float(solver.number("smoothing_ratio", sph.smoothingRatio, 1.2, 4.0));
    sph.cflFactor = float(solver.positiveNumber("cfl", sph.cflFactor, 1.0));
    sph.maxTimeStep = float(solver.positiveNumber("max_time_step", sph.maxTimeStep, 1.0));
    sph.minTimeStep = float(solver.positiveNumber("min_time_step", sph.minTimeStep, 1.0));
    if (sph.minTimeStep >= sph.maxTimeStep)
        solver.fail(solver.pointerOf("min_time_step"),
                    "must be less than " + solver.pointerOf("max_time_step"));
    sph.maxSubstepsPerFrame =
        solver.integer("max_substeps_per_frame", sph.maxSubstepsPerFrame, 1, 1000000);
    sph.boundaryRestitution =
        float(solver.number("boundary_restitution", sph.boundaryRestitution, 0.0, 1.0));
    sph.artificialViscosity =
        float(solver.number("artificial_viscosity", sph.artificialViscosity, 0.0, 1.0));
    const std::string boundary = solver.choice("boundary", "walls", {"walls", "particles"});
    sph.boundaryModel =
        boundary == "particles" ? BoundaryModel::Particles : BoundaryModel::AnalyticWalls;
    const std::string viscosity =
        solver.choice("viscosity_operator", "muller", {"muller", "morris"});
    sph.viscosityModel = viscosity == "morris" ? ViscosityModel::Morris : ViscosityModel::Muller;
    sph.correctKernelGradient = solver.boolean("gradient_correction", sph.correctKernelGradient);
    sph.backgroundPressure =
        float(solver.number("background_pressure", sph.backgroundPressure, 0.0, 1e9));
    sph.transportVelocityPressure = float(
        solver.number("transport_velocity_pressure", sph.transportVelocityPressure, 0.0, 1e9));
    const std::string kernel = solver.choice("kernel", "muller", {"muller", "wendland"});
    sph.kernelShape = kernel == "wendland" ? KernelShape::Wendland : KernelShape::Muller;
    sph.negativePressure = solver.boolean("negative_pressure", sph.negativePressure);
    sph.planar = solver.boolean("planar", sph.planar);
    if (sph.method == PressureSolver::Dfsph) {
        // DFSPH has its own kernel, no equation of state and its own integrator.
        const char* wcsphOnly = sph.kernelShape != KernelShape::Muller ? "kernel"
                                : sph.negativePressure                 ? "negative_pressure"
                                : sph.planar                           ? "planar"
                                : sph.viscosityModel != ViscosityModel::Muller
                                    ? "viscosity_operator"
                                    : nullptr;
        if (wcsphOnly != nullptr)
            solver.fail(solver.pointerOf(wcsphOnly), "needs solver/method \"wcsph\"");
    }
}

void readSurface(JsonObjectReader& surface, SceneDesc& scene) {
    const std::string mode = surface.choice("mode", "mesh", {"mesh", "particles"});
    scene.surfaceMode = mode == "mesh" ? SurfaceMode::Mesh : SurfaceMode::Particles;
    SurfaceParams& params = scene.surface;
    params.cellSize = float(surface.number("cell_size", params.cellSize, 0.1, 4.0));
    params.kernelRadius = float(surface.number("radius", params.kernelRadius, 0.5, 6.0));
    params.isoLevel = float(surface.number("iso", params.isoLevel, 0.01, 0.99));
}

void readCamera(JsonObjectReader& camera, CameraDesc& desc) {
    desc.position = camera.vec3("position", desc.position);
    desc.target = camera.vec3("target", desc.target);
    desc.fovYDegrees = float(camera.number("fov", desc.fovYDegrees, 1.0, 170.0));
    if (desc.position == desc.target)
        camera.fail(camera.pointerOf("target"), "must differ from " + camera.pointerOf("position"));
    const json& keys = camera.child("keyframes");
    if (!keys.is_null()) {
        if (!keys.is_array())
            camera.fail(camera.pointerOf("keyframes"), "must be an array of keyframes");
        for (std::size_t i = 0; i < keys.size(); ++i) {
            JsonObjectReader key(keys[i], camera.file(),
                                 camera.pointerOf("keyframes") + "/" + std::to_string(i));
            CameraKeyframe frame;
            frame.time = key.number("time", 0.0, 0.0, 1e6);
            frame.position = key.vec3("position", desc.position);
            frame.target = key.vec3("target", desc.target);
            if (frame.position == frame.target)
                key.fail(key.pointerOf("target"), "must differ from " + key.pointerOf("position"));
            if (!desc.keyframes.empty() && frame.time <= desc.keyframes.back().time)
                key.fail(key.pointerOf("time"),
                         "must be greater than the previous keyframe's time");
            key.finish();
            desc.keyframes.push_back(frame);
        }
    }
}

Vec3 readDirection(JsonObjectReader& reader, const std::string& key, const Vec3& fallback) {
    const Vec3 direction = reader.vec3(key, fallback);
    if (length(direction) < 1e-6f)
        reader.fail(reader.pointerOf(key), "must not be the zero vector");
    return direction / length(direction);
}

void readSunKeyframes(JsonObjectReader& light, LightingDesc& desc) {
    const json& keys = light.child("sun_keyframes");
    if (keys.is_null()) return;
    if (!keys.is_array())
        light.fail(light.pointerOf("sun_keyframes"), "must be an array of keyframes");
    for (std::size_t i = 0; i < keys.size(); ++i) {
        JsonObjectReader key(keys[i], light.file(),
                             light.pointerOf("sun_keyframes") + "/" + std::to_string(i));
        SunKeyframe frame;
        frame.time = key.number("time", 0.0, 0.0, 1e6);
        if (!key.has("direction")) key.fail(key.pointerOf("direction"), "is required");
        frame.direction = readDirection(key, "direction", {});
        if (!desc.sunKeyframes.empty()) {
            const SunKeyframe& previous = desc.sunKeyframes.back();
            if (frame.time <= previous.time)
                key.fail(key.pointerOf("time"),
                         "must be greater than the previous keyframe's time");
            // Wider turns would let the interpolated direction pass near zero length.
            if (dot(frame.direction, previous.direction) <= -0.5f)
                key.fail(key.pointerOf("direction"),
                         "must be less than 120 degrees from the previous keyframe's direction "
                         "(add a keyframe in between)");
        }
        key.finish();
        desc.sunKeyframes.push_back(frame);
    }
}

void readLight(JsonObjectReader& light, LightingDesc& desc) {
    desc.sunDirection = readDirection(light, "sun_direction", desc.sunDirection);
    readSunKeyframes(light, desc);
    // Light colours are not albedos: over 1 is allowed, a negative light is not.
    desc.sunColor = light.colour("sun_color", desc.sunColor, kMaxLightColour, "(linear RGB)");
    desc.sunIntensity = float(light.number("sun_intensity", desc.sunIntensity, 0.0, 100.0));
    desc.skyZenith = light.colour("sky_zenith", desc.skyZenith, kMaxLightColour, "(linear RGB)");
    desc.skyHorizon = light.colour("sky_horizon", desc.skyHorizon, kMaxLightColour, "(linear RGB)");
}

// A path in the scene file is relative to the scene file's folder.
std::filesystem::path besideScene(const std::string& sceneFile, const std::string& path) {
    const std::filesystem::path relative(path);
    if (relative.is_absolute()) return relative;
    return std::filesystem::path(sceneFile).parent_path() / relative;
}

Vec3 readScale(JsonObjectReader& entry) {
    const json& value = entry.child("scale");
    Vec3 scale{1.0f, 1.0f, 1.0f};
    if (value.is_number()) {
        const float uniform = float(entry.positiveNumber("scale", 1.0, 1e4));
        scale = {uniform, uniform, uniform};
    } else if (!value.is_null()) {
        if (!value.is_array())
            entry.fail(entry.pointerOf("scale"), "must be a number or an array of 3 numbers");
        scale = entry.vec3("scale", scale);
    }
    for (int axis = 0; axis < 3; ++axis)
        if (!(scale[axis] > 0.0f) || scale[axis] > 1e4f)
            entry.fail(
                entry.pointerOf("scale") + (value.is_array() ? "/" + std::to_string(axis) : ""),
                "must be in (0, 10000] (mirroring is not supported)");
    return scale;
}

void readMeshMaterial(JsonObjectReader& material, const SceneMesh& mesh, MeshMaterial& desc) {
    desc.baseColor = material.colour("base_color", desc.baseColor, 1.0f, "(linear RGB albedo)");
    desc.roughness = float(material.number("roughness", desc.roughness, 0.0, 1.0));
    const std::string texture = material.string("texture", "");
    if (texture.empty()) return;
    if (mesh.geometry->texCoords.empty())
        material.fail(material.pointerOf("texture"),
                      "needs texture coordinates, and " + mesh.file + " has none");
    desc.texturePath = besideScene(material.file(), texture).string();
    try {
        desc.texture = std::make_shared<const ImageRgba8>(readTextureImage(desc.texturePath));
    } catch (const InputError& error) {
        material.fail(material.pointerOf("texture"), error.what());
    }
    // OpenGL 4.5 guarantees 16384 texels a side; a larger texture failed at the first frame with a
    // bare GL_INVALID_VALUE.
    if (desc.texture->width > kMaxTextureSide || desc.texture->height > kMaxTextureSide)
        material.fail(material.pointerOf("texture"),
                      desc.texturePath + ": is " + std::to_string(desc.texture->width) + "x" +
                          std::to_string(desc.texture->height) + ", more than " +
                          std::to_string(kMaxTextureSide) + " px a side");
}

// An obstacle mesh as the solver takes it: placed, finite, away from periodic faces, and facing
// out of its solid.
ObstacleMesh solverObstacle(const JsonObjectReader& entry, const SceneMesh& mesh,
                            const SphParams& sph) {
    ObstacleMesh placed = placedObstacle(*mesh.geometry, mesh.placement);
    for (const Triangle& t : placed.triangles) {
        if (isFinite(t.a) && isFinite(t.b) && isFinite(t.c)) continue;
        entry.fail(entry.pointerOf("scale"),
                   "places " + mesh.file + " beyond the float range (scale or position too large)");
    }
    // Neither the boundary particles' volumes nor the face collision look across a periodic
    // seam, so an obstacle keeps a smoothing radius away from one.
    const float h = sph.smoothingRatio * sph.particleSpacing;  // m
    const Aabb bounds = placedBounds(*mesh.geometry, mesh.placement);
    for (int axis = 0; axis < 3; ++axis) {
        if (!sph.periodic[axis]) continue;
        if (bounds.lo[axis] >= sph.domain.lo[axis] + h &&
            bounds.hi[axis] <= sph.domain.hi[axis] - h)
            continue;
        std::ostringstream message;
        message << "puts " << mesh.file << " within " << h
                << " m (a smoothing radius) of the faces "
                << "of the periodic "
                << "xyz"[axis] << " axis; an obstacle must stay that far inside them";
        entry.fail(entry.pointerOf("position"), message.str());
    }
    return facingOutward(placed, h, wallBox(PeriodicDomain::make(sph.domain, sph.periodic)));
}

void readMeshes(const json& entries, const std::string& file, SceneDesc& scene) {
    if (entries.is_null()) return;
    if (!entries.is_array()) throw SceneError(file + ": /meshes: must be an array of meshes");
    for (std::size_t i = 0; i < entries.size(); ++i) {
        JsonObjectReader entry(entries[i], file, "/meshes/" + std::to_string(i));
        SceneMesh mesh;
        if (!entry.has("file")) entry.fail(entry.pointerOf("file"), "is required");
        const std::string path = entry.string("file", "");
        if (path.empty()) entry.fail(entry.pointerOf("file"), "must not be empty");
        mesh.file = besideScene(file, path).string();
        try {
            mesh.geometry = std::make_shared<const MeshData>(importMesh(mesh.file));
        } catch (const InputError& error) {
            entry.fail(entry.pointerOf("file"), error.what());
        }
        mesh.placement.position = entry.vec3("position", mesh.placement.position);
        mesh.placement.rotationDegrees = entry.vec3("rotation", mesh.placement.rotationDegrees);
        mesh.placement.scale = readScale(entry);
        static const json kEmptySection = json::object();
        const json& material = entry.child("material");
        JsonObjectReader materialReader(material.is_null() ? kEmptySection : material, file,
                                        entry.pointerOf("material"));
        readMeshMaterial(materialReader, mesh, mesh.material);
        materialReader.finish();
        mesh.obstacle = entry.boolean("obstacle", mesh.obstacle);
        entry.finish();
        if (mesh.obstacle) scene.sph.obstacles.push_back(solverObstacle(entry, mesh, scene.sph));
        scene.meshes.push_back(std::move(mesh));
    }
}

void readOutput(JsonObjectReader& output, const std::string& file, OutputDesc& desc) {
    // From a frame every 1000 s (a time lapse) up; 1e-300 passed and failed in the encoder.
    desc.fps = output.number("fps", desc.fps, 1e-3, 1000.0);
    if (output.has("frames") && output.has("duration"))
        output.fail(output.pointerOf("frames"), "give either frames or duration, not both");
    desc.frameCount = output.integer("frames", desc.frameCount, 1, kMaxFrames);
    if (output.has("duration")) {
        const double duration = output.positiveNumber("duration", 0.0, 1e5);
        const double frames = std::max(1.0, std::round(duration * desc.fps));
        if (frames > kMaxFrames)  // the limit of /output/frames
            output.fail(output.pointerOf("duration"),
                        "gives " + std::to_string(static_cast<long long>(frames)) +
                            " frames at this fps, more than " + std::to_string(kMaxFrames));
        desc.frameCount = static_cast<int>(frames);
    }
    desc.width = output.integer("width", desc.width, 16, 8192);
    desc.height = output.integer("height", desc.height, 16, 8192);
    desc.msaaSamples = output.integer("msaa", desc.msaaSamples, 1, 16);
    const std::string stem = std::filesystem::path(file).stem().string();
    desc.mp4Path = output.string("mp4", "render_out/" + stem + ".mp4");
    desc.pngDirectory = output.string("png", "");
    desc.particleDirectory = output.string("particles", "");
    desc.crf = output.integer("crf", desc.crf, 0, 51);
    if (!desc.mp4Path.empty()) {
        // H.264 in yuv420p subsamples chroma 2x2, so libx264 needs even sizes.
        if (desc.width % 2 != 0)
            output.fail(output.pointerOf("width"),
                        "must be even for H.264 MP4 output, got " + std::to_string(desc.width));
        if (desc.height % 2 != 0)
            output.fail(output.pointerOf("height"),
                        "must be even for H.264 MP4 output, got " + std::to_string(desc.height));
    }
}

void checkParticleCount(const SceneDesc& scene, const std::string& file) {
    double total = 0.0;
    for (const auto& block : scene.sph.fluidBlocks) {
        double count = 1.0;
        for (int axis = 0; axis < 3; ++axis)
            count *= std::floor(block.box.size()[axis] / scene.sph.particleSpacing + 1e-4);
        total += count;
    }
    if (total > kMaxParticles) {
        char count[32];  // %g: a tiny spacing gives more particles than any integer holds
        std::snprintf(count, sizeof count, "%.4g", total);
        throw SceneError(file + ": /solver/spacing: gives " + count +
                         " particles, more than the limit of 64000000 (is the spacing in metres?)");
    }
}

// Why --set cannot assign `target`, or "" if it can. Missing keys are added (so is a missing
// section, as objects), and "-" appends to an array; but an array index must name an entry, or
// nlohmann would pad the array with nulls (/fluid/5 reported as "/fluid/1: must be an object"),
// and a number or string cannot become an object.
std::string whyNotAssignable(const json& root, const json::json_pointer& target) {
    if (target.empty()) return "the pointer must name a value below the root";
    const json* current = &root;
    std::string walked;
    // JSON-pointer tokens from the root down, as strings.
    std::vector<std::string> tokens;
    for (json::json_pointer rest = target; !rest.empty(); rest.pop_back())
        tokens.insert(tokens.begin(), rest.back());
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        const std::string& token = tokens[i];
        const bool last = i + 1 == tokens.size();
        if (current->is_array()) {
            const bool isIndex = !token.empty() && token.size() <= 9 &&
                                 token.find_first_not_of("0123456789") == std::string::npos;
            if (token == "-") return last ? "" : "\"-\" (append) must end the pointer";
            if (!isIndex || std::stoul(token) >= current->size())
                return (walked.empty() ? "/" : walked) + ": \"" + token +
                       "\" is not an index of its " + std::to_string(current->size()) +
                       (current->size() == 1 ? " entry" : " entries") + " (\"-\" appends)";
            current = &(*current)[std::stoul(token)];
        } else if (current->is_object()) {
            const auto it = current->find(token);
            if (it == current->end()) return "";  // nlohmann adds it, and objects below it
            current = &*it;
        } else if (!current->is_null()) {
            return walked + " is a " + std::string(current->type_name()) +
                   ", not an object or array";
        } else {
            return "";
        }
        walked += "/" + token;
    }
    return "";
}

// The neighbour grid must fit over the domain. Checked here, not first when the solver starts,
// so that --plan finds it too and it is reported as the scene's error.
void checkNeighbourGrid(const SceneDesc& scene, const std::string& file) {
    try {
        UniformGrid(scene.sph.domain, scene.sph.smoothingRatio * scene.sph.particleSpacing,
                    scene.sph.periodic);
    } catch (const GridSetupError& error) {
        throw SceneError(file + ": /domain: " + error.what());
    }
}

// The obstacles' faces must fit the collision's triangle grid (triangle_bins.h), which is as
// large as any grid the obstacles are sorted into; checked here for the same reasons.
void checkObstacleGrid(const SceneDesc& scene, const std::string& file) {
    try {
        checkTriangleColliderGrid(
            scene.sph.obstacles, scene.sph.smoothingRatio * scene.sph.particleSpacing,
            wallBox(PeriodicDomain::make(scene.sph.domain, scene.sph.periodic)));
    } catch (const GridSetupError& error) {
        throw SceneError(file + ": /meshes: " + error.what());
    }
}

}  // namespace

std::size_t countParticles(const SphParams& sph) {
    std::size_t total = 0;
    for (const auto& block : sph.fluidBlocks) {
        std::size_t count = 1;
        for (int axis = 0; axis < 3; ++axis)
            count *= latticeCount(block.box.size()[axis], sph.particleSpacing);
        total += count;
    }
    return total;
}

SceneDesc parseScene(const json& root, const std::string& file) {
    SceneDesc scene;
    scene.sourcePath = file;
    JsonObjectReader reader(root, file, "");
    reader.string("description", "");
    const auto readSection = [&](const std::string& key, auto&& readBody) {
        static const json kEmptySection = json::object();
        const json& value = reader.child(key);
        JsonObjectReader section(value.is_null() ? kEmptySection : value, file, "/" + key);
        readBody(section);
        section.finish();
    };
    const bool hasDomain = reader.has("domain");
    readSection("domain", [&](JsonObjectReader& r) {
        if (hasDomain) scene.sph.domain = readBox(r, "the domain");
        readPeriodicAxes(r, scene.sph);
    });
    scene.sph.gravity = reader.vec3("gravity", scene.sph.gravity);
    // 1000 g; far beyond, |g| overflows in float products (1e20 read as "no gravity").
    for (int axis = 0; axis < 3; ++axis) {
        if (std::fabs(scene.sph.gravity[axis]) <= kMaxGravity) continue;
        std::ostringstream message;
        message << "must be within ±" << kMaxGravity << " m/s², got " << scene.sph.gravity[axis];
        reader.fail("/gravity/" + std::to_string(axis), message.str());
    }
    // Solver settings come before the fluid blocks, whose particle count depends on the spacing.
    // "solver": "dfsph" is short for {"method": "dfsph"}, every other setting at its default.
    if (const json& solver = reader.child("solver"); solver.is_string()) {
        const std::string method = solver.get<std::string>();
        if (method != "wcsph" && method != "dfsph")
            throw SceneError(file +
                             ": /solver: must be \"wcsph\", \"dfsph\" or an object of "
                             "solver settings (got \"" +
                             method + "\")");
        const json settings{{"method", method}};  // outlives the reader, which keeps a reference
        JsonObjectReader section(settings, file, "/solver");
        readSolver(section, scene.sph);
        section.finish();
    } else {
        readSection("solver", [&](JsonObjectReader& r) { readSolver(r, scene.sph); });
    }
    checkPeriodicAxes(file, scene.sph);
    readFluid(reader.child("fluid"), file, scene);
    readSection("material", [&](JsonObjectReader& r) { readMaterial(r, scene); });
    readSection("surface", [&](JsonObjectReader& r) { readSurface(r, scene); });
    readSection("camera", [&](JsonObjectReader& r) { readCamera(r, scene.camera); });
    readSection("light", [&](JsonObjectReader& r) { readLight(r, scene.lighting); });
    readMeshes(reader.child("meshes"), file, scene);
    readSection("output", [&](JsonObjectReader& r) { readOutput(r, file, scene.output); });
    reader.finish();
    checkParticleCount(scene, file);
    checkNeighbourGrid(scene, file);
    checkObstacleGrid(scene, file);
    if (scene.sph.speedOfSound == 0.0f && !scene.sph.fluidBlocks.empty() &&
        !(automaticSpeedOfSound(scene.sph) > 0.0f))
        throw SceneError(file +
                         ": /material/speed_of_sound: must be set (> 0) when there is "
                         "no gravity and no moving fluid to derive it from");
    return scene;
}

void applyOverride(json& root, const std::string& assignment) {
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0)
        throw SceneError("--set " + assignment + ": expected POINTER=VALUE, e.g. /solver/cfl=0.3");
    const std::string pointer = assignment.substr(0, equals);
    const std::string text = assignment.substr(equals + 1);
    if (pointer[0] != '/')
        throw SceneError("--set " + assignment +
                         ": the key must be a JSON pointer starting with '/'");
    json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) value = text;  // bare words are strings: --set /output/mp4=a.mp4
    try {
        const json::json_pointer target(pointer);
        const std::string problem = whyNotAssignable(root, target);
        if (!problem.empty()) throw SceneError("--set " + assignment + ": " + problem);
        root[target] = value;
    } catch (const json::exception& error) {
        throw SceneError("--set " + assignment + ": " + withoutJsonErrorId(error));
    }
}

SceneDesc loadScene(const std::string& path, const std::vector<std::string>& overrides) {
    json root = readSceneJson(path);
    for (const auto& assignment : overrides) applyOverride(root, assignment);
    return parseScene(root, path);
}

}  // namespace fluid
