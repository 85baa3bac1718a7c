#version 330 core
// Static geometry (level, target spheres): world-space lighting inputs for lit.frag.
layout(location = 0) in vec3 a_position;  // model space, metres
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;     // linear RGB, used when u_use_vertex_color is 1

uniform mat4 u_model;            // model -> world
uniform mat4 u_view_proj;        // world -> clip
uniform mat4 u_light_view_proj;  // world -> shadow map clip

out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
out vec2 v_uv;  // static geometry is untextured: the renderer binds a white texel
out vec4 v_light_clip;

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(u_model) * a_normal;
  v_color = a_color;
  v_uv = vec2(0.0);
  v_light_clip = u_light_view_proj * world;
  gl_Position = u_view_proj * world;
}
