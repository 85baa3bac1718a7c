// The live fidelity figures as JSON, the same fields in every report (howl-bot --animate,
// howl-demo, howl --stats): millimetres and degrees, worst over the player's synced ticks.
#pragma once

#include <cstdio>
#include <span>

#include <nlohmann/json.hpp>

#include "client/anim/tick_animator.hpp"

namespace howl {

// One player: ticks, stances, slide_max_mm, penetration_max_mm, roll_max_deg, aim_max_deg,
// grip_max_mm, non_finite_ticks.
nlohmann::json FidelityJson(const PlayerFidelity& player);
// Every player's, and "worst": the worst of each figure over all of them.
nlohmann::json FidelityReport(std::span<const PlayerFidelity> players);

// One line of the worst figures of a FidelityReport: "N players, T ticks: slide ... mm, ...".
std::string FidelitySummary(const nlohmann::json& worst);

// Appends each footfall to `out` as one JSON line: player, leg, tick, x, y, z (world metres).
// Does nothing when `out` is null.
void WriteFootfallLines(std::FILE* out, std::span<const Footfall> footfalls);

}  // namespace howl
