#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/sph/solver.h"
#include "sim/sph/sph_params.h"

namespace fluid {

// How the CPU solvers cut a frame into substeps: one rule for WCSPH and DFSPH, so both land on
// frame times the same way and retry a broken step the same way.

// Halvings of a broken substep's Δt before the run is given up.
constexpr int maxSubstepRetries = 6;

inline void requireValidDuration(double duration) {
    if (!(duration >= 0.0) || !std::isfinite(duration)) {
        std::ostringstream message;
        message << "SPH solver: advance() needs a finite duration >= 0 s (got " << duration << ")";
        throw std::runtime_error(message.str());
    }
}

// Why the frame cannot take another substep whose stable Δt is `stableDt` (s), with the Δt to
// report; an empty `what` means it can.
struct SubstepRefusal {
    std::string what;
    double dt = 0.0;  // s
};

inline SubstepRefusal refuseSubstep(const StepStats& stats, const SphParams& params,
                                    double stableDt) {
    if (stats.substeps >= params.maxSubstepsPerFrame) {
        return {"a frame needs more than maxSubstepsPerFrame = " +
                    std::to_string(params.maxSubstepsPerFrame) + " substeps",
                stats.smallestTimeStep};
    }
    if (stableDt < params.minTimeStep) {
        return {"the stable time step fell below minTimeStep", stableDt};
    }
    return {};
}

struct SubstepPlan {
    double dt = 0.0;     // s
    bool lands = false;  // this substep ends exactly on the frame's end time
};

// The next substep from `now` towards `endTime` taking at most `stableDt`: the rest of the frame
// split into the fewest equal steps that keep to the bound, the last landing exactly on the end
// time. Equal steps, not full steps and a split remainder: a frame of 5 ms at a 2 ms bound went
// 2, 1.5, 1.5 ms, so every frame ended after the same uneven pattern, and DFSPH's reported
// pressure, which depends on the recent step lengths, was sampled at one phase of it (the
// hydrostatic column's bottom pressure 918 / 980 / 974 Pa after the three steps at default).
// The slack keeps a rest that is the bound to rounding from becoming two half steps.
inline SubstepPlan planSubstep(double now, double endTime, double stableDt) {
    constexpr double slack = 1e-6;
    const double remaining = endTime - now;
    const double steps = std::ceil(remaining / stableDt * (1.0 - slack));
    if (steps <= 1.0) return {remaining, true};
    return {remaining / steps, false};
}

// Runs tryStep(const SubstepPlan& attempt) until it succeeds, halving Δt after each failure; a
// halved step no longer lands. The attempt says whether it ends the frame, so that work only
// the frame's end state needs (DFSPH's reported pressure) runs once a frame. After
// maxSubstepRetries halvings, or below minTimeStep, calls giveUp(lastDt), which must throw.
// Returns the step that was taken.
template <class TryStep, class GiveUp>
SubstepPlan takeSubstep(SubstepPlan plan, double minTimeStep, TryStep&& tryStep, GiveUp&& giveUp) {
    for (int retry = 0; !tryStep(static_cast<const SubstepPlan&>(plan)); ++retry) {
        plan.dt *= 0.5;
        plan.lands = false;
        if (retry == maxSubstepRetries || plan.dt < minTimeStep) giveUp(plan.dt * 2.0);
    }
    return plan;
}

// Counts one finished substep of Δt (s) into the frame's statistics.
inline void countSubstep(StepStats& stats, double dt) {
    stats.smallestTimeStep = stats.substeps == 0 ? dt : std::min(stats.smallestTimeStep, dt);
    stats.largestTimeStep = std::max(stats.largestTimeStep, dt);
    ++stats.substeps;
}

}  // namespace fluid
