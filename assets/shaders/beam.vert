#version 330 core
// Camera-facing ribbons (lasers, debug chain lines, sparks) built on the CPU in world space.
layout(location = 0) in vec3 a_position;  // world metres
layout(location = 1) in vec4 a_color;     // linear RGBA
layout(location = 2) in float a_across;   // -1 .. 1 across the ribbon; 0 for hard lines
uniform mat4 u_view_proj;
out vec4 v_color;
out float v_across;
void main() {
  v_color = a_color;
  v_across = a_across;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
