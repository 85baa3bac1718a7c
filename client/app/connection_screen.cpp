#include "client/app/connection_screen.hpp"

#include <cctype>
#include <cstdio>

#include <imgui.h>

namespace howl {

namespace {

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

// Red for a failure, amber for an orderly end, light blue for the player's own leaving: the
// title's colour says which kind of end it is before it is read.
ImVec4 TitleColour(const std::string& tag) {
  if (tag == "shut-down" || tag == "match-over") return ImVec4(1.0f, 0.85f, 0.5f, 1.0f);
  if (tag == "left") return ImVec4(0.70f, 0.85f, 1.0f, 1.0f);
  return ImVec4(1.0f, 0.45f, 0.4f, 1.0f);
}

}  // namespace

std::string EndLine(const EndWords& words) {
  std::string title = words.title;
  if (!title.empty()) title[0] = static_cast<char>(std::tolower(title[0]));
  return title + ": " + words.message;
}

EndWords DescribeEnd(GameEnd end, const std::string& address, const std::string& refusal) {
  const std::string server = address.empty() ? std::string("the local match") : address;
  EndWords w;
  switch (end) {
    case GameEnd::kPlaying:
      break;
    case GameEnd::kLost:
      w = {
          "lost", "Connection lost",
          "Nothing heard from " + server + " for " + Seconds(NetworkGame::kSilenceTimeout_s) + "."};
      break;
    case GameEnd::kNoAnswer:
      w = {"no-answer", "Cannot connect",
           server + " did not answer within " + Seconds(NetworkGame::kConnectTimeout_s) + "."};
      break;
    case GameEnd::kShutDown:
      w = {"shut-down", "Server shut down", server + " ended the game."};
      break;
    case GameEnd::kMatchOver:
      w = {"match-over", "Match over", server + " played its last round."};
      break;
    case GameEnd::kRefused:
      w = {"refused", "Disconnected", server + ": " + refusal + "."};
      break;
    case GameEnd::kLeft:
      w = {"left", "Disconnected", "You left " + server + "."};
      break;
  }
  return w;
}

ConnectionChoice ConnectionScreen::Build(ShownScreen* shown) {
  ConnectionChoice choice = ConnectionChoice::kNone;
  const ImGuiIO& io = ImGui::GetIO();
  // The game behind has stopped; dimmed, it does not look like a match going on.
  ImGui::GetBackgroundDrawList()->AddRectFilled(ImVec2(0, 0), io.DisplaySize,
                                                IM_COL32(0, 0, 0, 150));
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowFocus();  // over every HUD window, whichever appeared last
  ImGui::Begin("howl##connection", nullptr,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
  ImGui::SetWindowFontScale(1.6f);
  ImGui::TextColored(TitleColour(end_), "%s", words_.title.c_str());
  ImGui::SetWindowFontScale(1.0f);
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 320.0f);
  ImGui::TextUnformatted(words_.message.c_str());
  if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
  ImGui::PopTextWrapPos();
  ImGui::Separator();
  if (ScreenButton("Reconnect", 240, shown)) choice = ConnectionChoice::kReconnect;
  if (ScreenButton("Find games", 240, shown)) choice = ConnectionChoice::kFindGames;
  if (ScreenButton("Quit", 240, shown)) choice = ConnectionChoice::kQuit;
  RecordScreen(Screen::kConnection, shown);
  shown->detail = end_;
  ImGui::End();
  return choice;
}

}  // namespace howl
