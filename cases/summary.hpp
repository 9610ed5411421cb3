// summary.json: the resolved parameters, the result of every stage, the final measures and wall
// reactions, the state hash, the per-stage timer table (min/avg/max over ranks) and run figures
// (steps, ranks, wall_seconds, peak memory). Keys are stable: tests and benchmarks read them.
#pragma once
#include <nlohmann/json.hpp>

#include "cases/stage_loop.hpp"
#include "cases/template_builder.hpp"

namespace dem::cases {

// bodies: the global number of bodies (owned, summed over ranks).
nlohmann::json resolved_parameters(const io::CaseConfig& config, const core::State& state,
                                   std::int64_t bodies);
nlohmann::json make_summary(const io::CaseConfig& config, const core::State& state,
                            const std::vector<StageResult>& stages,
                            const core::StageTimers& timers, core::Collectives& collectives,
                            double wall_seconds, std::int64_t peak_rss_kb,
                            const core::HaloStats& halo);
void print_timer_table(const nlohmann::json& summary);
// Per-stage seconds of this job, min/avg/max over ranks (collective), and their printout.
nlohmann::json timer_table(const core::StageTimers& timers, core::Collectives& collectives);
void print_timers(const nlohmann::json& table);
// The [[templates]] of the case: pebbles, volumes (mass, union, mesh), fit, inertia (unit density).
nlohmann::json templates_json(const std::vector<TemplateReport>& templates);

}  // namespace dem::cases
