#version 330 core
// Vertical gradient from the horizon haze to the zenith, with a soft sun disc.
in vec2 v_ndc;
uniform mat4 u_inv_view_proj;  // clip -> world
uniform vec3 u_camera_pos;
uniform vec3 u_sun_dir;
uniform vec3 u_zenith_color;
uniform vec3 u_horizon_color;
out vec4 frag_color;
void main() {
  vec4 far = u_inv_view_proj * vec4(v_ndc, 1.0, 1.0);
  vec3 dir = normalize(far.xyz / far.w - u_camera_pos);
  float up = clamp(dir.y, 0.0, 1.0);
  vec3 color = mix(u_horizon_color, u_zenith_color, pow(up, 0.6));
  float sun = max(dot(dir, u_sun_dir), 0.0);
  color += vec3(1.0, 0.9, 0.7) * (pow(sun, 800.0) * 4.0 + pow(sun, 12.0) * 0.25);
  frag_color = vec4(pow(color, vec3(1.0 / 2.2)), 1.0);
}
