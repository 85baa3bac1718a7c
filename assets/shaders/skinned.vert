#version 330 core
// GPU linear-blend skinning: each vertex blends up to four joint matrices (model space bind pose
// -> model space posed), then u_model places the character in the world.
layout(location = 0) in vec3 a_position;  // bind pose, model space, metres
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;     // linear RGB vertex colour
layout(location = 3) in uvec4 a_joints;   // indices into u_joints
layout(location = 4) in vec4 a_weights;   // sum to 1
layout(location = 5) in vec2 a_uv;        // base colour texture coordinates

const int kMaxJoints = 96;  // keep equal to Renderer's kMaxJoints
uniform mat4 u_joints[kMaxJoints];  // skinning matrices: posed joint * inverse bind
uniform mat4 u_model;
uniform mat4 u_view_proj;
uniform mat4 u_light_view_proj;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
out vec2 v_uv;
out vec4 v_light_clip;

void main() {
  mat4 skin = a_weights.x * u_joints[a_joints.x] + a_weights.y * u_joints[a_joints.y] +
              a_weights.z * u_joints[a_joints.z] + a_weights.w * u_joints[a_joints.w];
  vec4 world = u_model * skin * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(u_model) * mat3(skin) * a_normal;
  v_color = a_color;
  v_uv = a_uv;
  v_light_clip = u_light_view_proj * world;
  gl_Position = u_view_proj * world;
}
