#include "client/app/hud.hpp"

#include <algorithm>
#include <cstdio>

#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "client/app/platform.hpp"

namespace howl {

namespace {

constexpr size_t kHistory = 120;  // samples in the net graph plots

void Push(std::vector<float>* history, float value) {
  if (history->size() >= kHistory) history->erase(history->begin());
  history->push_back(value);
}

const char* PhaseName(GameRound::Phase phase) {
  switch (phase) {
    case GameRound::Phase::kWaiting:
      return "Waiting for players";
    case GameRound::Phase::kPlaying:
      return "Round in progress";
    case GameRound::Phase::kEnded:
      return "Round over";
  }
  return "";
}

// White while the shot will land under it; dimmed red while the gun's line is blocked.
void DrawCrosshair(ImDrawList* dl, glm::vec2 c, bool clear) {
  const ImVec2 p(c.x, c.y);
  const ImU32 shadow = IM_COL32(0, 0, 0, 160);
  const ImU32 col = clear ? IM_COL32(255, 255, 255, 230) : IM_COL32(255, 120, 110, 170);
  for (int pass = 0; pass < 2; ++pass) {
    const ImU32 colour = pass == 0 ? shadow : col;
    const float w = pass == 0 ? 4.0f : 2.0f;
    dl->AddCircle(p, 9.0f, colour, 24, w * 0.75f);
    dl->AddLine(ImVec2(p.x - 18, p.y), ImVec2(p.x - 11, p.y), colour, w);
    dl->AddLine(ImVec2(p.x + 11, p.y), ImVec2(p.x + 18, p.y), colour, w);
    dl->AddLine(ImVec2(p.x, p.y - 18), ImVec2(p.x, p.y - 11), colour, w);
    dl->AddLine(ImVec2(p.x, p.y + 11), ImVec2(p.x, p.y + 18), colour, w);
  }
  dl->AddCircleFilled(p, 1.5f, col);
}

// Where a blocked shot will land instead: a red cross in a ring.
void DrawBlockedMarker(ImDrawList* dl, glm::vec2 c) {
  const ImVec2 p(c.x, c.y);
  const ImU32 shadow = IM_COL32(0, 0, 0, 170), col = IM_COL32(255, 60, 40, 255);
  for (int pass = 0; pass < 2; ++pass) {
    const ImU32 colour = pass == 0 ? shadow : col;
    const float w = pass == 0 ? 4.5f : 2.5f;
    dl->AddCircle(p, 8.0f, colour, 20, w * 0.6f);
    dl->AddLine(ImVec2(p.x - 6, p.y - 6), ImVec2(p.x + 6, p.y + 6), colour, w);
    dl->AddLine(ImVec2(p.x - 6, p.y + 6), ImVec2(p.x + 6, p.y - 6), colour, w);
  }
}

}  // namespace

Hud::~Hud() {
  Shutdown();
}

bool Hud::Init(Platform* platform, std::string* error) {
  platform_ = platform;
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // window layout is not a setting worth a file
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 6.0f;
  ImGui::GetStyle().FrameRounding = 4.0f;
  platform->ImGuiInit();
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    *error = "Dear ImGui OpenGL3 backend failed to initialise";
    return false;
  }
  initialised_ = true;
  return true;
}

void Hud::Shutdown() {
  if (!initialised_) return;
  ImGui_ImplOpenGL3_Shutdown();
  platform_->ImGuiShutdown();
  ImGui::DestroyContext();
  initialised_ = false;
}

bool Hud::WantsMouse() const {
  return initialised_ && ImGui::GetIO().WantCaptureMouse;
}

void Hud::OfferKey(int key) {
  if (!rebinding_ || key < 0) return;
  if (key != kKeyEscape) *rebinding_ = key;  // Esc cancels
  rebinding_ = nullptr;
}

HudActions Hud::Build(const HudInput& in, Settings* settings) {
  HudActions actions;
  ImGui_ImplOpenGL3_NewFrame();
  platform_->ImGuiNewFrame();
  ImGui::NewFrame();
  const ImGuiIO& io = ImGui::GetIO();
  const GameView& g = *in.game;
  Push(&frame_ms_history_, in.times.frame_ms);
  Push(&ping_history_, g.net.ping_ms);

  ImDrawList* fg = ImGui::GetForegroundDrawList();
  ImDrawList* bg = ImGui::GetBackgroundDrawList();
  for (const NameTag& tag : in.tags) {
    const ImVec2 size = ImGui::CalcTextSize(tag.text.c_str());
    const ImVec2 p(tag.pixel.x - size.x * 0.5f, tag.pixel.y - size.y);
    bg->AddRectFilled(ImVec2(p.x - 4, p.y - 1), ImVec2(p.x + size.x + 4, p.y + size.y + 1),
                      IM_COL32(0, 0, 0, 110), 3.0f);
    bg->AddText(p, tag.is_local ? IM_COL32(255, 230, 120, 255) : IM_COL32(255, 255, 255, 235),
                tag.text.c_str());
  }

  // Score, targets and round, top left.
  const GamePlayer* local = nullptr;
  for (const GamePlayer& p : g.players) {
    if (p.is_local) local = &p;
  }
  ImGui::SetNextWindowPos(ImVec2(12, 12));
  ImGui::SetNextWindowBgAlpha(0.45f);
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("Score  %d", local ? local->score : 0);
  ImGui::Text("Targets left  %d / %d", g.round.targets_left, static_cast<int>(g.targets.size()));
  ImGui::Text("Round %d: %s", g.round.number, PhaseName(g.round.phase));
  if (g.round.countdown_s > 0.0f) ImGui::Text("Next in %.0f s", g.round.countdown_s);
  // Light blue-grey on the dark panel: readable, and still set apart from the score lines.
  if (!g.net.status.empty()) {
    ImGui::TextColored(ImVec4(0.70f, 0.85f, 1.0f, 1.0f), "%s", g.net.status.c_str());
  }
  if (in.debug_view) ImGui::TextColored(ImVec4(1, 0.5f, 0.5f, 1), "IK debug view (F1)");
  ImGui::End();

  if (in.show_scoreboard || g.round.phase == GameRound::Phase::kEnded) {
    std::vector<const GamePlayer*> sorted;
    for (const GamePlayer& p : g.players)
      sorted.push_back(&p);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const GamePlayer* a, const GamePlayer* b) { return a->score > b->score; });
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.3f),
                            ImGuiCond_Always, ImVec2(0.5f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("Scoreboard", nullptr,
                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings);
    if (ImGui::BeginTable("scores", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
      ImGui::TableSetupColumn("Name", ImGuiTableColumnFlags_WidthFixed, 180.0f);
      ImGui::TableSetupColumn("Score", ImGuiTableColumnFlags_WidthFixed, 60.0f);
      ImGui::TableSetupColumn("Ping", ImGuiTableColumnFlags_WidthFixed, 60.0f);
      ImGui::TableHeadersRow();
      for (const GamePlayer* p : sorted) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        if (p->is_local) {
          ImGui::TextColored(ImVec4(1, 0.9f, 0.45f, 1), "%s", p->name.c_str());
        } else {
          ImGui::TextUnformatted(p->name.c_str());
        }
        ImGui::TableNextColumn();
        ImGui::Text("%d", p->score);
        ImGui::TableNextColumn();
        if (p->ping_ms >= 0) {
          ImGui::Text("%d", p->ping_ms);
        } else {
          ImGui::TextUnformatted("-");  // no ping table from the server yet
        }
      }
      ImGui::EndTable();
    }
    ImGui::End();
  }

  if (net_graph_) BuildNetGraph(in);
  if (menu_open_) BuildMenu(&actions, settings);
  if (!menu_open_ && !in.screen_open) {
    DrawCrosshair(fg, in.cursor_px, !in.shot_blocked);
    if (in.shot_blocked) DrawBlockedMarker(fg, in.blocked_px);
  }
  return actions;
}

void Hud::BuildNetGraph(const HudInput& in) {
  const GameView& g = *in.game;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 12, 12), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("Net", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("ping %.0f ms  loss %.1f%%  snapshots %.0f Hz", g.net.ping_ms, g.net.loss * 100.0f,
              g.net.snapshot_hz);
  ImGui::Text("prediction error %.3f m", g.net.prediction_error_m);
  ImGui::PlotLines("ping", ping_history_.data(), static_cast<int>(ping_history_.size()), 0, nullptr,
                   0.0f, 250.0f, ImVec2(220, 36));
  ImGui::Text("frame %.1f ms (net %.2f sim %.2f anim %.2f render %.2f)", in.times.frame_ms,
              in.times.net_ms, in.times.simulation_ms, in.times.animation_ms, in.times.render_ms);
  ImGui::PlotLines("frame", frame_ms_history_.data(), static_cast<int>(frame_ms_history_.size()), 0,
                   nullptr, 0.0f, 50.0f, ImVec2(220, 36));
  ImGui::End();
}

void Hud::BuildMenu(HudActions* actions, Settings* s) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("howl", nullptr,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
  const ImVec2 button(240, 0);
  if (!settings_open_) {
    if (ImGui::Button("Resume", button)) {
      menu_open_ = false;
      actions->resume = true;
    }
    if (ImGui::Button("Find games", button)) {
      menu_open_ = false;
      actions->find_games = true;
    }
    if (ImGui::Button("Settings", button)) settings_open_ = true;
    if (ImGui::Button("Disconnect", button)) actions->disconnect = true;
    if (ImGui::Button("Quit", button)) actions->quit = true;
    ImGui::End();
    return;
  }
  bool changed = false;
  changed |= ImGui::SliderFloat("Mouse sensitivity", &s->camera.sensitivity, 0.1f, 5.0f, "%.2f");
  changed |=
      ImGui::SliderFloat("Edge-pan speed", &s->camera.edge_pan_speed, 0.0f, 5.0f, "%.2f rad/s");
  changed |=
      ImGui::SliderFloat("Field of view", &s->camera.fov_deg, kMinFovDeg, kMaxFovDeg, "%.0f deg");
  changed |= ImGui::Checkbox("Invert vertical", &s->camera.invert_y);
  changed |= ImGui::Checkbox("Fullscreen", &s->fullscreen);
  changed |= ImGui::Checkbox("Vsync", &s->vsync);
  // Sound: the master volume and mute, applied by the audio system each frame.
  changed |= ImGui::SliderFloat("Volume", &s->volume, kMinVolume, kMaxVolume, "%.2f");
  changed |= ImGui::Checkbox("Mute", &s->mute);
  ImGui::Separator();
  ImGui::TextUnformatted("Keys");
  struct Binding {
    const char* label;
    int* key;
  };
  const Binding bindings[] = {{"Forward", &s->keys.forward},
                              {"Back", &s->keys.back},
                              {"Left", &s->keys.left},
                              {"Right", &s->keys.right},
                              {"Scoreboard", &s->keys.scoreboard},
                              {"Debug view", &s->keys.debug_view},
                              {"Net graph", &s->keys.net_graph},
                              {"Swap shoulder", &s->keys.swap_shoulder}};
  for (const Binding& b : bindings) {
    ImGui::PushID(b.label);
    ImGui::Text("%-12s", b.label);
    ImGui::SameLine(120);
    const std::string text =
        rebinding_ == b.key ? std::string("press a key...") : Platform::KeyName(*b.key);
    if (ImGui::Button(text.c_str(), ImVec2(140, 0))) rebinding_ = b.key;
    ImGui::PopID();
  }
  ImGui::Separator();
  if (ImGui::Button("Back", button)) {
    settings_open_ = false;
    rebinding_ = nullptr;
    changed = true;  // saves bindings changed in this visit
  }
  ImGui::End();
  actions->settings_changed = changed;
}

void Hud::Render() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace howl
