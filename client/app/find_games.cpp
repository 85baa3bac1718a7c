#include "client/app/find_games.hpp"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

#include "client/core/favourites.hpp"

namespace howl {
namespace {

constexpr BrowserSource kSections[] = {BrowserSource::kLan, BrowserSource::kFavourite,
                                       BrowserSource::kDirect};

const char* SectionTitle(BrowserSource source) {
  switch (source) {
    case BrowserSource::kLan:
      return "On this network";
    case BrowserSource::kFavourite:
      return "Favourites";
    case BrowserSource::kDirect:
      return "Address";
  }
  return "";
}

bool Joinable(const BrowserEntry& e) {
  return e.state == BrowserState::kAnswered && e.Compatible();
}

}  // namespace

void FindGamesScreen::Init(const BrowserOptions& options, const std::string& favourites_path) {
  favourites_path_ = favourites_path;
  std::string error;
  if (!LoadFavourites(favourites_path_, &favourites_, &error)) error_ = error;
  ready_ = browser_.Open(options, &error);
  if (!ready_) error_ = "cannot search for games: " + error;
}

void FindGamesScreen::Open(double now_s) {
  open_ = true;
  Refresh(now_s);
}

void FindGamesScreen::Refresh(double now_s) {
  if (!ready_) return;
  browser_.Refresh(favourites_, now_s);
  selected_.clear();
  reported_ = false;
}

void FindGamesScreen::Report() {
  int lan = 0, favourites = 0, answered = 0;
  for (const BrowserEntry& e : browser_.Entries()) {
    if (e.source == BrowserSource::kLan) ++lan;
    if (e.source != BrowserSource::kFavourite) continue;
    ++favourites;
    if (e.state == BrowserState::kAnswered) ++answered;
  }
  // One line per search on stdout, as the client's other notes: what the screen shows, for a
  // player's log and for the screenshot test.
  std::printf("howl: find games: %d on this network, %d of %d favourites answered\n", lan, answered,
              favourites);
  std::fflush(stdout);
  reported_ = true;
}

bool FindGamesScreen::IsFavourite(const std::string& address) const {
  for (const std::string& f : favourites_) {
    if (f == address) return true;
  }
  return false;
}

void FindGamesScreen::SaveFavourites() {
  std::string error;
  if (!howl::SaveFavourites(favourites_path_, favourites_, &error)) error_ = error;
}

std::string FindGamesScreen::Build(double now_s, ShownScreen* shown) {
  if (!open_) return {};
  if (ready_) browser_.Poll(now_s);
  if (ready_ && !reported_ && !browser_.Busy()) Report();
  std::string join;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  // 720x440, or what a smaller window leaves: the server table gives up rows (it scrolls), the
  // buttons stay in view.
  constexpr float kMargin_px = 8.0f;
  ImGui::SetNextWindowSize(ImVec2(std::min(720.0f, io.DisplaySize.x - 2.0f * kMargin_px),
                                  std::min(440.0f, io.DisplaySize.y - 2.0f * kMargin_px)),
                           ImGuiCond_Always);
  ImGui::SetNextWindowFocus();  // over every HUD window, whichever appeared last
  bool keep_open = true;
  ImGui::Begin("Find games", &keep_open,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  if (ImGui::Button("Refresh")) Refresh(now_s);
  ImGui::SameLine();
  if (browser_.Busy()) {
    ImGui::TextDisabled("searching...");
  } else {
    int answered = 0;
    for (const BrowserEntry& e : browser_.Entries())
      answered += e.state == BrowserState::kAnswered ? 1 : 0;
    ImGui::TextDisabled("%d answered", answered);
  }
  if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());

  std::string add_favourite, remove_favourite;
  const ImGuiTableFlags table_flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                      ImGuiTableFlags_BordersInnerH |
                                      ImGuiTableFlags_SizingStretchProp;
  // The table takes the height the address row below leaves.
  const float below = ImGui::GetFrameHeightWithSpacing() + ImGui::GetStyle().WindowPadding.y;
  if (ImGui::BeginTable("servers", 5, table_flags, ImVec2(0, -below))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("Name", ImGuiTableColumnFlags_WidthStretch, 3.0f);
    ImGui::TableSetupColumn("Level", ImGuiTableColumnFlags_WidthStretch, 2.0f);
    ImGui::TableSetupColumn("Players", ImGuiTableColumnFlags_WidthStretch, 1.6f);
    ImGui::TableSetupColumn("Ping", ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 80.0f);
    ImGui::TableHeadersRow();
    for (BrowserSource section : kSections) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.5f, 1.0f), "%s", SectionTitle(section));
      int rows = 0;
      for (const BrowserEntry& e : browser_.Entries()) {
        if (e.source != section) continue;
        ++rows;
        ImGui::PushID(static_cast<int>(section) * 1000 + rows);
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const bool answered = e.state == BrowserState::kAnswered;
        const std::string label = answered && !e.info.name.empty() ? e.info.name : e.address;
        if (!Joinable(e)) ImGui::BeginDisabled();
        if (ImGui::Selectable(label.c_str(), selected_ == e.address,
                              ImGuiSelectableFlags_SpanAllColumns |
                                  ImGuiSelectableFlags_AllowItemOverlap |
                                  ImGuiSelectableFlags_AllowDoubleClick)) {
          selected_ = e.address;
          if (ImGui::IsMouseDoubleClicked(0)) join = e.address;
        }
        if (!Joinable(e)) ImGui::EndDisabled();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", e.address.c_str());
        ImGui::TableNextColumn();
        if (answered) ImGui::TextUnformatted(e.info.map.c_str());
        ImGui::TableNextColumn();
        if (answered) {
          if (e.info.bots > 0) {
            ImGui::Text("%d/%d (%d bot%s)", e.info.players, e.info.max_players, e.info.bots,
                        e.info.bots == 1 ? "" : "s");
          } else {
            ImGui::Text("%d/%d", e.info.players, e.info.max_players);
          }
        }
        ImGui::TableNextColumn();
        if (answered && e.Compatible()) {
          ImGui::Text("%.0f ms", e.ping_ms);
        } else if (answered) {
          ImGui::TextDisabled("version %s", e.info.version.c_str());
        } else {
          ImGui::TextDisabled("%s", StateName(e.state));
          if (!e.error.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", e.error.c_str());
        }
        ImGui::TableNextColumn();
        if (IsFavourite(e.address)) {
          if (ImGui::SmallButton("Forget")) remove_favourite = e.address;
        } else if (e.state != BrowserState::kBadAddress) {
          if (ImGui::SmallButton("Favourite")) add_favourite = e.address;
        }
        ImGui::PopID();
      }
      if (rows == 0) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextDisabled(section == BrowserSource::kLan && browser_.Busy() ? "  searching..."
                                                                              : "  none");
      }
    }
    ImGui::EndTable();
  }

  ImGui::SetNextItemWidth(300);
  const bool entered = ImGui::InputTextWithHint("##address", "host:port", direct_, sizeof(direct_),
                                                ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Query") || entered) && direct_[0] != '\0' && ready_) {
    if (PlausibleAddress(direct_)) {
      browser_.QueryDirect(direct_, now_s);
      error_.clear();
    } else {
      error_ = std::string("not a HOST:PORT address: ") + direct_;
    }
  }
  ImGui::SameLine();
  const BrowserEntry* chosen = nullptr;
  for (const BrowserEntry& e : browser_.Entries()) {
    if (e.address == selected_ && Joinable(e)) chosen = &e;
  }
  if (chosen == nullptr) ImGui::BeginDisabled();
  if (ImGui::Button("Join") && chosen != nullptr) join = chosen->address;
  if (chosen == nullptr) ImGui::EndDisabled();
  ImGui::SameLine();
  if (ScreenButton("Close", 0.0f, shown)) keep_open = false;
  RecordScreen(Screen::kFindGames, shown);
  ImGui::End();

  // The Favourites section follows at once, without waiting for a Refresh.
  if (!add_favourite.empty() && AddFavourite(&favourites_, add_favourite)) {
    SaveFavourites();
    browser_.QueryFavourite(add_favourite, now_s);
  }
  if (!remove_favourite.empty() && RemoveFavourite(&favourites_, remove_favourite)) {
    SaveFavourites();
    browser_.ForgetFavourite(remove_favourite);
  }
  if (!keep_open) open_ = false;
  return join;
}

}  // namespace howl
