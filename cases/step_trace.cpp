#include "cases/step_trace.hpp"

#include <ostream>
#include <string>

#include "io/run_outputs.hpp"

namespace dem::cases {

void write_step_trace(const std::filesystem::path& out, const core::StageTimers& timers, int rank) {
  io::write_text_atomically(out / ("step_trace_rank" + std::to_string(rank) + ".csv"), [&](std::ostream& f) {
    f << "step";
    for (int k = 0; k < static_cast<int>(core::Stage::kCount); ++k)
      f << ',' << core::stage_name(static_cast<core::Stage>(k)) << "_s";
    f << '\n';
    for (std::size_t i = 0; i < timers.trace_step.size(); ++i) {
      f << timers.trace_step[i];
      for (const float t : timers.trace_seconds[i]) f << ',' << t;
      f << '\n';
    }
  });
}

}  // namespace dem::cases
