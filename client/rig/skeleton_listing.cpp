#include "client/rig/skeleton_listing.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include <glm/geometric.hpp>

namespace howl {

std::string FormatSkeleton(const Skeleton& sk, const glm::mat4& model_to_character) {
  const int n = sk.JointCount();
  std::vector<std::vector<int>> children(n);
  std::vector<int> roots;
  for (int j = 0; j < n; ++j) {
    if (sk.parents[j] >= 0 && sk.parents[j] < n)
      children[sk.parents[j]].push_back(j);
    else
      roots.push_back(j);
  }
  std::vector<glm::vec3> pos(n);
  for (int j = 0; j < n; ++j)
    pos[j] = glm::vec3(model_to_character * sk.rest_model[j][3]);

  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%5s  %-40s %9s %9s %9s %9s\n", "index", "joint", "x_m", "y_m",
                "z_m", "bone_m");
  out += line;
  // Depth-first with an explicit stack: (joint, depth), children pushed in reverse index order.
  std::vector<std::pair<int, int>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.emplace_back(*it, 0);
  while (!stack.empty()) {
    const auto [j, depth] = stack.back();
    stack.pop_back();
    const std::string name = std::string(2 * depth, ' ') + sk.joint_names[j];
    const int parent = sk.parents[j];
    const float bone = parent >= 0 && parent < n ? glm::length(pos[j] - pos[parent]) : 0.0f;
    std::snprintf(line, sizeof line, "%5d  %-40s %9.4f %9.4f %9.4f %9.4f\n", j, name.c_str(),
                  pos[j].x, pos[j].y, pos[j].z, bone);
    out += line;
    for (auto it = children[j].rbegin(); it != children[j].rend(); ++it)
      stack.emplace_back(*it, depth + 1);
  }
  float lowest = 0.0f;
  for (int j = 0; j < n; ++j)
    lowest = j == 0 ? pos[j].y : std::min(lowest, pos[j].y);
  std::snprintf(line, sizeof line, "%d joints; lowest joint at y = %.4f m\n", n, lowest);
  out += line;
  return out;
}

}  // namespace howl
