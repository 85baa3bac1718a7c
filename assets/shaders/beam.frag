#version 330 core
// Soft falloff across the ribbon gives a glowing beam under additive blending.
in vec4 v_color;
in float v_across;
uniform float u_soft;  // 1 for glow ribbons, 0 for solid lines
out vec4 frag_color;
void main() {
  float a = mix(1.0, pow(1.0 - abs(v_across), 2.0), u_soft);
  frag_color = vec4(pow(v_color.rgb, vec3(1.0 / 2.2)), v_color.a * a);
}
