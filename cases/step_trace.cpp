#include "cases/step_trace.hpp"

#include <fstream>
#include <string>

#include "core/errors.hpp"

namespace dem::cases {

void write_step_trace(const std::filesystem::path& out, const core::StageTimers& timers, int rank) {
  const std::filesystem::path path = out / ("step_trace_rank" + std::to_string(rank) + ".csv");
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw core::RuntimeFault(core::str("cannot write ", tmp.string()));
    f << "step";
    for (int k = 0; k < static_cast<int>(core::Stage::kCount); ++k)
      f << ',' << core::stage_name(static_cast<core::Stage>(k)) << "_s";
    f << '\n';
    for (std::size_t i = 0; i < timers.trace_step.size(); ++i) {
      f << timers.trace_step[i];
      for (const float t : timers.trace_seconds[i]) f << ',' << t;
      f << '\n';
    }
    f.flush();
    if (!f) throw core::RuntimeFault(core::str("write failed: ", tmp.string()));
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace dem::cases
