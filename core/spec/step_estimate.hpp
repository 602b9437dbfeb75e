#pragma once
//! \file step_estimate.hpp  Which critical-step estimate a scene uses (scene key time.estimate; the
//! estimates themselves are in kernels/time_step.hpp, their derivations in docs/stability.md).

namespace stratadem {

enum class StepEstimate { global = 0, local = 1 };

//! "global" or "local" (the key's values, in this order).
inline const char* step_estimate_name(StepEstimate e)
{
    return e == StepEstimate::local ? "local" : "global";
}

}  // namespace stratadem
