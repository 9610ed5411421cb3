// `dem run --step-trace`: each rank writes OUT/step_trace_rank<R>.csv, one row per step with the
// seconds of every stage of advance() (core/advance.hpp StageTimers). A diagnostic of where the
// ranks of a run lose time to one another (bench/scaling/step_trace.py reads the files).
#pragma once
#include <filesystem>

#include "core/advance.hpp"

namespace dem::cases {

// Written to a temporary name, then renamed; throws core::RuntimeFault when it cannot write.
void write_step_trace(const std::filesystem::path& out, const core::StageTimers& timers, int rank);

}  // namespace dem::cases
