#version 330 core
// Directional sun + hemispherical ambient, PCF shadow map, optional metre grid on the level,
// emissive term for glowing things, distance fog toward the sky colour. Albedo is glTF's base
// colour (texture * factor * vertex colour), then the tint on top.
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;
in vec2 v_uv;
in vec4 v_light_clip;

uniform vec4 u_color;             // linear RGBA base colour factor
uniform int u_use_vertex_color;
uniform sampler2D u_base_color_texture;  // sRGB texels, sampled as linear RGB
uniform vec3 u_tint;              // linear RGB; multiplies the base colour (player coats)
uniform float u_emissive;         // 0 lit normally, 1 fully self-lit
uniform float u_grid;             // strength of the 1 m grid lines (level only)
uniform vec3 u_sun_dir;           // unit, world space, from the surface toward the sun
uniform vec3 u_sun_color;
uniform vec3 u_sky_color;
uniform vec3 u_ground_color;
uniform vec3 u_camera_pos;        // world metres
uniform vec3 u_fog_color;
uniform float u_fog_density;      // per metre
uniform sampler2DShadow u_shadow_map;
uniform float u_shadow_texel;     // 1 / shadow map size
uniform float u_opacity;          // 1 solid; less drops that share of pixels (a near character)

out vec4 frag_color;

float Shadow(vec3 n) {
  vec3 p = v_light_clip.xyz / v_light_clip.w * 0.5 + 0.5;
  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;
  // Slope-scaled bias keeps lit faces free of acne.
  float bias = 0.0015 + 0.003 * (1.0 - clamp(dot(n, u_sun_dir), 0.0, 1.0));
  float sum = 0.0;
  for (int y = -1; y <= 1; ++y) {
    for (int x = -1; x <= 1; ++x) {
      sum += texture(u_shadow_map, vec3(p.xy + vec2(x, y) * u_shadow_texel, p.z - bias));
    }
  }
  return sum / 9.0;
}

void main() {
  if (u_opacity < 1.0) {
    // Screen-door fade on a 4x4 ordered dither: no sorting, and what is behind shows through.
    const float kBayer[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0, 3.0, 11.0, 1.0,
                                       9.0, 15.0, 7.0, 13.0, 5.0);
    ivec2 cell = ivec2(gl_FragCoord.xy) & 3;
    if ((kBayer[cell.y * 4 + cell.x] + 0.5) / 16.0 >= u_opacity) discard;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 albedo = texture(u_base_color_texture, v_uv).rgb * u_color.rgb;
  if (u_use_vertex_color == 1) albedo *= v_color;
  albedo *= u_tint;
  if (u_grid > 0.0) {
    // Thin lines on every metre, fading with distance so they do not alias.
    vec3 f = abs(fract(v_world + 0.5) - 0.5) / fwidth(v_world);
    float line = 1.0 - min(min(f.x, f.z), 1.0);
    if (abs(n.y) < 0.7) line = 1.0 - min(min(f.y, max(f.x, f.z)), 1.0);
    albedo *= 1.0 - u_grid * line;
  }
  float sun = max(dot(n, u_sun_dir), 0.0) * Shadow(n);
  vec3 ambient = mix(u_ground_color, u_sky_color, n.y * 0.5 + 0.5);
  vec3 lit = albedo * (ambient + u_sun_color * sun);
  // A faint rim keeps characters readable against dark walls.
  vec3 view = normalize(u_camera_pos - v_world);
  lit += albedo * 0.15 * pow(1.0 - max(dot(n, view), 0.0), 3.0);
  vec3 color = mix(lit, albedo * 1.6, u_emissive);
  float dist = length(u_camera_pos - v_world);
  float fog = 1.0 - exp(-u_fog_density * dist);
  color = mix(color, u_fog_color, fog * (1.0 - u_emissive * 0.7));
  // Linear -> display (approximate sRGB).
  frag_color = vec4(pow(color, vec3(1.0 / 2.2)), u_color.a);
}
