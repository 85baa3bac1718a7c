#version 330 core
// Depth-only pass into the sun's shadow map for skinned characters (same skinning as skinned.vert).
layout(location = 0) in vec3 a_position;
layout(location = 3) in uvec4 a_joints;
layout(location = 4) in vec4 a_weights;
const int kMaxJoints = 96;
uniform mat4 u_joints[kMaxJoints];
uniform mat4 u_model;
uniform mat4 u_light_view_proj;
void main() {
  mat4 skin = a_weights.x * u_joints[a_joints.x] + a_weights.y * u_joints[a_joints.y] +
              a_weights.z * u_joints[a_joints.z] + a_weights.w * u_joints[a_joints.w];
  gl_Position = u_light_view_proj * u_model * skin * vec4(a_position, 1.0);
}
