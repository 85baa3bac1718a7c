#include "client/app/hud.hpp"

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <string>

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

// Four short diagonal ticks round the crosshair: a shot of ours hit. White on a dark outline,
// fading out over its last half.
void DrawHitMarker(ImDrawList* dl, glm::vec2 c, float strength) {
  const float alpha = std::clamp(strength * 2.0f, 0.0f, 1.0f);
  const ImU32 shadow = IM_COL32(0, 0, 0, static_cast<int>(180 * alpha));
  const ImU32 col = IM_COL32(255, 255, 255, static_cast<int>(255 * alpha));
  constexpr float kInner = 12.0f, kOuter = 21.0f;  // pixels from the centre, along the diagonal
  constexpr float kDiag = 0.70710678f;
  for (int pass = 0; pass < 2; ++pass) {
    const ImU32 colour = pass == 0 ? shadow : col;
    const float w = pass == 0 ? 5.0f : 2.5f;
    for (int i = 0; i < 4; ++i) {
      const float sx = (i & 1) ? 1.0f : -1.0f, sy = (i & 2) ? 1.0f : -1.0f;
      dl->AddLine(ImVec2(c.x + sx * kInner * kDiag, c.y + sy * kInner * kDiag),
                  ImVec2(c.x + sx * kOuter * kDiag, c.y + sy * kOuter * kDiag), colour, w);
    }
  }
}

// "+1" rising from the activated target's screen position and fading in its last 40%: light
// yellow on a dark outline, so it reads against the sky, the walls and the red targets alike.
void DrawScorePopup(ImDrawList* dl, const ScorePopupPx& p) {
  constexpr float kRise_px = 40.0f, kStart_px = 22.0f, kSize_px = 28.0f;
  const float t = std::clamp(p.age_s / MatchFeedback::kPopupLife_s, 0.0f, 1.0f);
  const float alpha = t < 0.6f ? 1.0f : (1.0f - t) / 0.4f;
  const char* text = "+1";
  ImFont* font = ImGui::GetFont();
  const ImVec2 size = font->CalcTextSizeA(kSize_px, FLT_MAX, 0.0f, text);
  const ImVec2 at(p.pixel.x - size.x * 0.5f, p.pixel.y - kStart_px - kRise_px * t - size.y);
  const ImU32 outline = IM_COL32(0, 0, 0, static_cast<int>(200 * alpha));
  for (int dy = -2; dy <= 2; dy += 2) {
    for (int dx = -2; dx <= 2; dx += 2) {
      if (dx != 0 || dy != 0)
        dl->AddText(font, kSize_px, ImVec2(at.x + dx, at.y + dy), outline, text);
    }
  }
  dl->AddText(font, kSize_px, at, IM_COL32(255, 240, 100, static_cast<int>(255 * alpha)), text);
}

// The HUD's own windows never come to the front: the screens (menu, Settings, Find games, the
// connection screen) stay over them whichever appeared last.
constexpr ImGuiWindowFlags kOverlay =
    ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoBringToFrontOnFocus;

// A screen window: centred, over the HUD, never larger than the display (what does not fit is
// reported as overflowing rather than drawn off screen).
void BeginScreen(const char* name) {
  const ImGuiIO& io = ImGui::GetIO();
  constexpr float kMargin_px = 8.0f;
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(
      ImVec2(0.0f, 0.0f),
      ImVec2(io.DisplaySize.x - 2.0f * kMargin_px, io.DisplaySize.y - 2.0f * kMargin_px));
  // Opaque: the scoreboard and the round banner, up during the intermission, would otherwise
  // read through the default background's 6% and clutter the screen's text.
  ImGui::SetNextWindowBgAlpha(1.0f);
  ImGui::SetNextWindowFocus();
  ImGui::Begin(name, nullptr,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
}

// Text centred in the current window's width.
void CentredText(const ImVec4& colour, const std::string& text) {
  const float width = ImGui::CalcTextSize(text.c_str()).x;
  ImGui::SetCursorPosX(std::max((ImGui::GetWindowSize().x - width) * 0.5f, 0.0f));
  ImGui::TextColored(colour, "%s", text.c_str());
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
  const bool in_match = g.net.in_match;
  for (const NameTag& tag : in.tags) {
    if (!in_match) break;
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
  // The connection screen says what became of the game; the panel has nothing to add.
  const bool status_shown = in.screen != Screen::kConnection;
  if (status_shown) {
    ImGui::SetNextWindowPos(ImVec2(12, 12));
    ImGui::SetNextWindowBgAlpha(0.45f);
    ImGui::Begin("##status", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings | kOverlay);
  }
  // Before the server's Welcome there is no match to show: only the connection's status.
  if (status_shown && in_match) {
    if (in.followed != nullptr) {
      ImGui::Text("Following  %s", in.followed->name.c_str());
      ImGui::Text("Score  %d", in.followed->score);
    } else {
      ImGui::Text("Score  %d", local ? local->score : 0);
    }
    ImGui::Text("Targets left  %d / %d", g.round.targets_left, static_cast<int>(g.targets.size()));
    ImGui::Text("Round %d: %s", g.round.number, PhaseName(g.round.phase));
    if (g.round.countdown_s > 0.0f) ImGui::Text("Next in %.0f s", g.round.countdown_s);
  }
  // Light blue-grey on the dark panel: readable, and still set apart from the score lines.
  if (status_shown) {
    if (!g.net.status.empty()) {
      ImGui::TextColored(ImVec4(0.70f, 0.85f, 1.0f, 1.0f), "%s", g.net.status.c_str());
    }
    if (in.debug_view) ImGui::TextColored(ImVec4(1, 0.5f, 0.5f, 1), "IK debug view (F1)");
    ImGui::End();
  }

  const bool intermission = in_match && g.round.phase == GameRound::Phase::kEnded;
  // The banner above the scoreboard, and the scoreboard below the banner where the window is
  // too short for the banner to fit above it.
  const float banner_bottom_px = intermission ? BuildRoundBanner(g, in.feedback) : 0.0f;
  if (in_match && (in.show_scoreboard || intermission)) {
    std::vector<const GamePlayer*> sorted;
    for (const GamePlayer& p : g.players)
      sorted.push_back(&p);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const GamePlayer* a, const GamePlayer* b) { return a->score > b->score; });
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f,
                                   std::max(io.DisplaySize.y * 0.3f, banner_bottom_px + 10.0f)),
                            ImGuiCond_Always, ImVec2(0.5f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("Scoreboard", nullptr,
                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings | kOverlay);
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
  if (fidelity_ && in.fidelity != nullptr) BuildFidelity(*in.fidelity);
  if (in.feedback && in_match) BuildFeed(*in.feedback);
  for (const ScorePopupPx& p : in.popups) {
    if (in_match) DrawScorePopup(bg, p);
  }
  if (in.screen == Screen::kMenu) BuildMenu(&actions);
  if (in.screen == Screen::kSettings) BuildSettings(&actions, settings);
  if (in.screen == Screen::kNone && in_match) {
    DrawCrosshair(fg, in.cursor_px, !in.shot_blocked);
    if (in.feedback && in.feedback->HitMarkerShown()) {
      DrawHitMarker(fg, in.cursor_px, in.feedback->HitMarkerStrength());
    }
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
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings | kOverlay);
  ImGui::Text("ping %.0f ms  loss %.1f%%  snapshots %.0f Hz", g.net.ping_ms, g.net.loss * 100.0f,
              g.net.snapshot_hz);
  ImGui::Text("prediction error %.3f m", g.net.prediction_error_m);
  ImGui::PlotLines("ping", ping_history_.data(), static_cast<int>(ping_history_.size()), 0, nullptr,
                   0.0f, 250.0f, ImVec2(220, 36));
  ImGui::Text("frame %.1f ms (net %.2f sim %.2f anim %.2f render %.2f)", in.times.frame_ms,
              in.times.net_ms, in.times.simulation_ms, in.times.animation_ms, in.times.render_ms);
  ImGui::PlotLines("frame", frame_ms_history_.data(), static_cast<int>(frame_ms_history_.size()), 0,
                   nullptr, 0.0f, 50.0f, ImVec2(220, 36));
  net_graph_height_px_ = ImGui::GetWindowHeight();
  ImGui::End();
}

void Hud::BuildFidelity(const std::vector<PlayerFidelity>& players) {
  const ImGuiIO& io = ImGui::GetIO();
  // Bottom left, clear of the crosshair and the feed: the other players' animation as measured
  // live, worst per player over the ticks since each was first animated.
  ImGui::SetNextWindowPos(ImVec2(12, io.DisplaySize.y - 12), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin("Fidelity", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings | kOverlay);
  ImGui::Text("animation fidelity (worst per player)");
  ImGui::Text("%-16s %6s %8s %8s %7s %7s %7s %4s", "player", "ticks", "slide", "penetr", "roll",
              "aim", "grip", "nan");
  ImGui::Text("%-16s %6s %8s %8s %7s %7s %7s %4s", "", "", "mm", "mm", "deg", "deg", "mm", "");
  for (const PlayerFidelity& p : players) {
    const RigMetrics& m = p.metrics;
    constexpr float kDeg = 57.2957795f;
    ImGui::Text("%-16s %6u %8.2f %8.1f %7.3f %7.3f %7.2f %4d", p.name.c_str(), p.ticks,
                m.overall.max_slide_m * 1000.0f, m.overall.max_penetration_m * 1000.0f,
                m.max_roll_rad * kDeg, m.max_aim_rad * kDeg, m.max_grip_reachable_m * 1000.0f,
                m.non_finite_frames);
  }
  if (players.empty()) ImGui::Text("no other player animated yet");
  ImGui::End();
}

void Hud::BuildFeed(const MatchFeedback& feedback) {
  if (feedback.feed().empty()) return;
  const ImGuiIO& io = ImGui::GetIO();
  // Top right, under the net graph while it shows; newest line last. Light text on the dark
  // panel; the panel fades with the last line.
  const float top = 12.0f + (net_graph_ ? net_graph_height_px_ + 8.0f : 0.0f);
  float panel_alpha = 0.0f;
  for (const FeedLine& line : feedback.feed())
    panel_alpha = std::max(panel_alpha, FeedLineAlpha(line));
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 12, top), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.6f * panel_alpha);
  ImGui::Begin("##feed", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings | kOverlay |
                   ImGuiWindowFlags_NoNav);
  for (const FeedLine& line : feedback.feed()) {
    const float a = FeedLineAlpha(line);
    ImVec4 colour(0.95f, 0.95f, 0.95f, a);
    if (line.kind == FeedLine::Kind::kLocalScore) colour = ImVec4(1.0f, 0.9f, 0.45f, a);
    if (line.kind == FeedLine::Kind::kRound) colour = ImVec4(0.70f, 0.85f, 1.0f, a);
    ImGui::TextColored(colour, "%s", line.text.c_str());
  }
  ImGui::End();
}

float Hud::BuildRoundBanner(const GameView& g, const MatchFeedback* feedback) {
  const ImGuiIO& io = ImGui::GetIO();
  const RoundBanner* banner = feedback ? feedback->banner() : nullptr;
  // Centred, its bottom just above the scoreboard that shows during the intermission, and never
  // above the window's top (its height as last drawn: at 640x360 it is taller than the room).
  constexpr float kWidth_px = 380.0f, kMargin_px = 8.0f;
  const float bottom = std::max(io.DisplaySize.y * 0.3f - 10.0f, banner_height_px_ + kMargin_px);
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, bottom), ImGuiCond_Always,
                          ImVec2(0.5f, 1.0f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(kWidth_px, 0.0f), ImVec2(kWidth_px, FLT_MAX));
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("##round_banner", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings | kOverlay |
                   ImGuiWindowFlags_NoNav);
  const ImVec4 white(1.0f, 1.0f, 1.0f, 1.0f), gold(1.0f, 0.9f, 0.45f, 1.0f);
  const ImVec4 grey(0.8f, 0.8f, 0.8f, 1.0f);
  ImGui::SetWindowFontScale(2.0f);
  CentredText(white, banner ? "Round " + std::to_string(banner->round) + " over" : "Round over");
  ImGui::SetWindowFontScale(1.0f);
  if (banner && !banner->headline.empty()) {
    const bool local_won =
        !banner->scores.empty() && banner->scores.front().local && banner->scores.front().score > 0;
    ImGui::SetWindowFontScale(1.4f);
    CentredText(local_won ? gold : white, banner->headline);
    ImGui::SetWindowFontScale(1.0f);
    ImGui::Separator();
    constexpr size_t kShown = 4;  // the scoreboard below lists everyone
    for (size_t i = 0; i < banner->scores.size() && i < kShown; ++i) {
      const GameEvent::RoundScore& s = banner->scores[i];
      char points[32];
      std::snprintf(points, sizeof points, "%d point%s", s.score, s.score == 1 ? "" : "s");
      CentredText(s.local ? gold : grey, s.name + "  " + points);
    }
  }
  if (g.round.countdown_s > 0.0f) {
    char next[48];
    std::snprintf(next, sizeof next, "Next round in %.0f s", g.round.countdown_s);
    CentredText(ImVec4(0.70f, 0.85f, 1.0f, 1.0f), next);
  }
  banner_height_px_ = ImGui::GetWindowSize().y;
  ImGui::End();
  return bottom;
}

void Hud::BuildMenu(HudActions* actions) {
  BeginScreen("howl");
  ShownScreen* shown = &actions->shown;
  if (ScreenButton("Resume", 240, shown)) actions->resume = true;
  if (ScreenButton("Find games", 240, shown)) actions->find_games = true;
  if (ScreenButton("Settings", 240, shown)) actions->open_settings = true;
  if (ScreenButton("Disconnect", 240, shown)) actions->disconnect = true;
  if (ScreenButton("Quit", 240, shown)) actions->quit = true;
  RecordScreen(Screen::kMenu, shown);
  ImGui::End();
}

void Hud::BuildSettings(HudActions* actions, Settings* s) {
  BeginScreen("Settings");
  bool changed = false;
  // Two columns, so the whole screen and its Back button fit a 640x360 window unscrolled:
  // the camera, display and sound on the left, the key bindings on the right.
  ImGui::BeginGroup();
  ImGui::PushItemWidth(150.0f);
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
  ImGui::PopItemWidth();
  ImGui::EndGroup();
  ImGui::SameLine(0.0f, 24.0f);
  ImGui::BeginGroup();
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
                              {"Swap shoulder", &s->keys.swap_shoulder},
                              {"Fidelity", &s->keys.fidelity}};
  for (const Binding& b : bindings) {
    ImGui::PushID(b.label);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(b.label);
    ImGui::SameLine(105.0f);  // from the group's left
    const std::string text =
        rebinding_ == b.key ? std::string("press a key...") : Platform::KeyName(*b.key);
    const std::string name = std::string("key ") + b.label;
    if (ScreenButton(text.c_str(), 120.0f, &actions->shown, name.c_str())) rebinding_ = b.key;
    ImGui::PopID();
  }
  ImGui::EndGroup();
  ImGui::Separator();
  if (ScreenButton("Back", 240, &actions->shown)) {
    actions->close_settings = true;
    rebinding_ = nullptr;
    changed = true;  // saves bindings changed in this visit
  }
  RecordScreen(Screen::kSettings, &actions->shown);
  ImGui::End();
  actions->settings_changed = changed;
}

void Hud::Render() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace howl
