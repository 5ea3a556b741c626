#include "sim/sph/failure_report.h"

#include <sstream>

#include "sim/sph/solver.h"

namespace fluid {

std::string describeRegion(const FailureRegion& region, const GridGeometry& grid) {
    std::ostringstream text;
    if (region.particleCount == 0) return "no particle identified";
    const GridCoord lo = grid.cellOf(region.box.lo);
    const GridCoord hi = grid.cellOf(region.box.hi);
    text << region.particleCount << (region.particleCount == 1 ? " particle" : " particles")
         << " in x [" << region.box.lo.x << ", " << region.box.hi.x << "] y [" << region.box.lo.y
         << ", " << region.box.hi.y << "] z [" << region.box.lo.z << ", " << region.box.hi.z
         << "] m (grid cells (" << lo.x << ", " << lo.y << ", " << lo.z << ") to (" << hi.x << ", "
         << hi.y << ", " << hi.z << "))";
    return text.str();
}

FailureRegion stepCulpritRegion(const std::vector<Vec3>& position,
                                const std::vector<Vec3>& velocity,
                                const std::vector<Vec3>& acceleration) {
    FailureRegion region;
    if (position.empty()) return region;
    std::size_t fastest = 0, mostAccelerated = 0;
    for (std::size_t i = 0; i < velocity.size(); ++i) {
        if (lengthSquared(velocity[i]) > lengthSquared(velocity[fastest])) fastest = i;
        if (lengthSquared(acceleration[i]) > lengthSquared(acceleration[mostAccelerated])) {
            mostAccelerated = i;
        }
    }
    region.add(position[fastest]);
    if (mostAccelerated != fastest) region.add(position[mostAccelerated]);
    return region;
}

void throwBrokenState(const std::string& solver, double time, const std::string& what,
                      const FailureRegion& broken, const GridGeometry& grid, double dt) {
    std::ostringstream message;
    message << solver << " failed at t = " << time << " s: " << what << " for "
            << describeRegion(broken, grid) << ", even with time step " << dt << " s";
    throw SimulationError(message.str());
}

void throwTimeStepRefused(const std::string& solver, double time, const std::string& what,
                          double dt, const TimeStepBounds& bounds, const FailureRegion& culprits,
                          const GridGeometry& grid) {
    std::ostringstream message;
    message << solver << " failed at t = " << time << " s: " << what << " (time step " << dt
            << " s, minTimeStep " << bounds.minTimeStep << " s, ";
    if (bounds.speedOfSound) message << "speed of sound c0 " << *bounds.speedOfSound << " m/s, ";
    message << "max speed " << bounds.maxSpeed << " m/s, max acceleration "
            << bounds.maxAcceleration << " m/s²); the fastest and the most accelerated particle: "
            << describeRegion(culprits, grid);
    throw SimulationError(message.str());
}

}  // namespace fluid
