#include "client/app/screens.hpp"

#include <imgui.h>
#include <imgui_internal.h>

namespace howl {

bool ScreenButton(const char* label, float width_px, ShownScreen* shown, const char* name) {
  const bool pressed = ImGui::Button(label, ImVec2(width_px, 0.0f));
  const ImVec2 min = ImGui::GetItemRectMin(), max = ImGui::GetItemRectMax();
  shown->buttons.push_back(
      {name != nullptr ? name : label, {min.x, min.y}, {max.x - min.x, max.y - min.y}});
  return pressed;
}

void RecordScreen(Screen screen, ShownScreen* shown) {
  shown->screen = screen;
  shown->pos_px = {ImGui::GetWindowPos().x, ImGui::GetWindowPos().y};
  shown->size_px = {ImGui::GetWindowSize().x, ImGui::GetWindowSize().y};
  shown->overflows = ImGui::GetScrollMaxY() > 0.0f || ImGui::GetScrollMaxX() > 0.0f;
}

void RecordWindows(ShownScreen* shown) {
  shown->windows.clear();
  // After EndFrame the context's window list is in display order, back to front; child windows,
  // popups and tooltips sit inside or over their root and are left out.
  for (const ImGuiWindow* w : ImGui::GetCurrentContext()->Windows) {
    if (!w->Active || w->Hidden || w->ParentWindow != nullptr) continue;
    if (w->Flags &
        (ImGuiWindowFlags_ChildWindow | ImGuiWindowFlags_Popup | ImGuiWindowFlags_Tooltip))
      continue;
    shown->windows.push_back({w->Name, {w->Pos.x, w->Pos.y}, {w->Size.x, w->Size.y}});
  }
}

}  // namespace howl
