// howl-gen-arena: writes the test arena as glTF 2.0 (arena.gltf + arena.bin) into argv[1].
// Y up, metres. The output is byte-identical run to run: every number is a literal or comes from
// exact arithmetic on literals (no libm), and tinygltf writes JSON objects in key order.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace {

// Exact-enough constants so the generator never depends on libm's rounding.
constexpr double kTan20 = 0.36397023426620234;
constexpr double kTan55 = 1.4281480067421146;
constexpr double kSin22_5 = 0.38268343236508978;  // sin(pi/8), for 45 degree yaw quaternions
constexpr double kCos22_5 = 0.92387953251128674;
constexpr double kSqrtHalf = 0.70710678118654752;  // sin/cos of pi/4, for 90 degree yaws

struct Vec3 {
  float x, y, z;
};

// Quaternion [x, y, z, w] for a yaw that is a multiple of 45 degrees (steps of pi/4 about +Y).
std::vector<double> YawQuat(int eighths) {
  // q = (0, sin(yaw/2), 0, cos(yaw/2)); yaw/2 is a multiple of 22.5 degrees.
  static const double kSin[16] = {
      0.0, kSin22_5,  kSqrtHalf,  kCos22_5,  1.0,  kCos22_5,  kSqrtHalf,  kSin22_5,
      0.0, -kSin22_5, -kSqrtHalf, -kCos22_5, -1.0, -kCos22_5, -kSqrtHalf, -kSin22_5};
  int k = ((eighths % 16) + 16) % 16;
  double s = kSin[k];
  double c = kSin[(k + 4) % 16];
  return {0.0, s, 0.0, c};
}

// Local-space triangle soup for one mesh, flat-shaded.
struct MeshData {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<uint32_t> indices;

  void Quad(Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 n) {  // CCW seen from the side n points to
    uint32_t base = static_cast<uint32_t>(positions.size());
    for (const Vec3& p : {a, b, c, d}) {
      positions.push_back(p);
      normals.push_back(n);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
      indices.push_back(base + i);
  }
  void Tri(Vec3 a, Vec3 b, Vec3 c, Vec3 n) {
    uint32_t base = static_cast<uint32_t>(positions.size());
    for (const Vec3& p : {a, b, c}) {
      positions.push_back(p);
      normals.push_back(n);
    }
    for (uint32_t i : {0u, 1u, 2u})
      indices.push_back(base + i);
  }
  // Axis-aligned box from (x0,y0,z0) to (x1,y1,z1), outward normals.
  void Box(float x0, float y0, float z0, float x1, float y1, float z1) {
    Quad({x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {0, 1, 0});   // top
    Quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0});  // bottom
    Quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, {1, 0, 0});   // +x
    Quad({x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, {-1, 0, 0});  // -x
    Quad({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {0, 0, 1});   // +z
    Quad({x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {0, 0, -1});  // -z
  }
  // Wedge rising along +z from height 0 at z=0 to height h at z=len, width w centred on x=0.
  // The slope normal is (0, len, -h) normalised; `nl` and `nh` are its components, precomputed.
  void Wedge(float w, float len, float h, float nl, float nh) {
    float x0 = -0.5f * w, x1 = 0.5f * w;
    Quad({x0, 0, 0}, {x0, h, len}, {x1, h, len}, {x1, 0, 0}, {0, nl, -nh});   // slope
    Quad({x0, 0, 0}, {x1, 0, 0}, {x1, 0, len}, {x0, 0, len}, {0, -1, 0});     // bottom
    Quad({x0, 0, len}, {x1, 0, len}, {x1, h, len}, {x0, h, len}, {0, 0, 1});  // back
    Tri({x1, 0, 0}, {x1, h, len}, {x1, 0, len}, {1, 0, 0});
    Tri({x0, 0, 0}, {x0, 0, len}, {x0, h, len}, {-1, 0, 0});
  }
  // Octahedron of radius r centred on the origin (the target marker).
  void Octahedron(float r) {
    const Vec3 px{r, 0, 0}, nx{-r, 0, 0}, py{0, r, 0}, ny{0, -r, 0}, pz{0, 0, r}, nz{0, 0, -r};
    constexpr float k = 0.57735026918962576f;  // 1/sqrt(3)
    Tri(px, py, pz, {k, k, k});
    Tri(pz, py, nx, {-k, k, k});
    Tri(nx, py, nz, {-k, k, -k});
    Tri(nz, py, px, {k, k, -k});
    Tri(pz, ny, px, {k, -k, k});
    Tri(nx, ny, pz, {-k, -k, k});
    Tri(nz, ny, nx, {-k, -k, -k});
    Tri(px, ny, nz, {k, -k, -k});
  }
};

class Builder {
 public:
  Builder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "howl-gen-arena";
    model_.scenes.emplace_back();
    model_.scenes[0].name = "arena";
    model_.defaultScene = 0;
  }

  int Material(const std::string& name, double r, double g, double b) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {r, g, b, 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = 0.9;
    model_.materials.push_back(m);
    return static_cast<int>(model_.materials.size()) - 1;
  }

  int Mesh(const std::string& name, const MeshData& data, int material) {
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = material;
    prim.attributes["POSITION"] = Accessor(data.positions, true);
    prim.attributes["NORMAL"] = Accessor(data.normals, false);
    prim.indices = IndexAccessor(data.indices);
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(prim);
    model_.meshes.push_back(mesh);
    return static_cast<int>(model_.meshes.size()) - 1;
  }

  // A root node; returns its index.
  int Node(const std::string& name, int mesh, std::vector<double> translation,
           std::vector<double> rotation = {}) {
    tinygltf::Node n;
    n.name = name;
    n.mesh = mesh;
    n.translation = std::move(translation);
    n.rotation = std::move(rotation);
    model_.nodes.push_back(n);
    int index = static_cast<int>(model_.nodes.size()) - 1;
    model_.scenes[0].nodes.push_back(index);
    return index;
  }

  void SetExtras(int node, tinygltf::Value extras) { model_.nodes[node].extras = extras; }

  bool Write(const std::string& dir) {
    tinygltf::Buffer buffer;
    buffer.name = "arena";
    buffer.uri = "arena.bin";
    buffer.data = bytes_;
    model_.buffers.push_back(buffer);
    tinygltf::TinyGLTF gltf;
    return gltf.WriteGltfSceneToFile(&model_, dir + "/arena.gltf", false, false, true, false);
  }

 private:
  // Appends raw bytes as a new buffer view (4-byte aligned); returns the view index.
  int View(const void* data, size_t size, int target) {
    while (bytes_.size() % 4 != 0)
      bytes_.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bytes_.size();
    view.byteLength = size;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  int Accessor(const std::vector<Vec3>& v, bool with_bounds) {
    tinygltf::Accessor a;
    a.bufferView = View(v.data(), v.size() * sizeof(Vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = v.size();
    if (with_bounds) {
      Vec3 lo = v[0], hi = v[0];
      for (const Vec3& p : v) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      a.minValues = {lo.x, lo.y, lo.z};
      a.maxValues = {hi.x, hi.y, hi.z};
    }
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  int IndexAccessor(const std::vector<uint32_t>& idx) {
    // Every arena mesh has fewer than 65536 vertices: 16-bit indices.
    std::vector<uint16_t> narrow(idx.begin(), idx.end());
    tinygltf::Accessor a;
    a.bufferView =
        View(narrow.data(), narrow.size() * sizeof(uint16_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = narrow.size();
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  tinygltf::Model model_;
  std::vector<unsigned char> bytes_;
};

// A box centred on the node origin with half extents (hx, hy, hz).
MeshData CenteredBox(float hx, float hy, float hz) {
  MeshData m;
  m.Box(-hx, -hy, -hz, hx, hy, hz);
  return m;
}

tinygltf::Value Num(double v) {
  return tinygltf::Value(v);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: howl-gen-arena <output-dir>\n");
    return 2;
  }
  const std::string dir = argv[1];
  Builder b;
  const int ground_mat = b.Material("ground", 0.32, 0.34, 0.30);
  const int wall_mat = b.Material("wall", 0.45, 0.43, 0.40);
  const int stairs_mat = b.Material("stairs", 0.50, 0.42, 0.33);
  const int platform_mat = b.Material("platform", 0.38, 0.40, 0.46);
  const int ramp_mat = b.Material("ramp", 0.36, 0.44, 0.36);
  const int steep_mat = b.Material("ramp_steep", 0.52, 0.36, 0.32);
  const int pillar_mat = b.Material("pillar", 0.42, 0.40, 0.44);
  const int cover_mat = b.Material("cover", 0.40, 0.38, 0.34);
  const int target_mat = b.Material("target", 0.85, 0.08, 0.06);

  // Ground: 40 x 40 m, top face at y = 0, 0.5 m thick.
  b.Node("ground", b.Mesh("ground", CenteredBox(20.0f, 0.25f, 20.0f), ground_mat),
         {0.0, -0.25, 0.0});

  // Outer walls, 3 m high and 0.5 m thick, standing on the ground inside its edge.
  const int wall_ns = b.Mesh("wall.ns", CenteredBox(20.0f, 1.5f, 0.25f), wall_mat);
  const int wall_ew = b.Mesh("wall.ew", CenteredBox(0.25f, 1.5f, 19.5f), wall_mat);
  b.Node("wall.north", wall_ns, {0.0, 1.5, 19.75});
  b.Node("wall.south", wall_ns, {0.0, 1.5, -19.75});
  b.Node("wall.east", wall_ew, {19.75, 1.5, 0.0});
  b.Node("wall.west", wall_ew, {-19.75, 1.5, 0.0});

  // Platform A: x in [8, 16], z in [8, 16], top at 1.2 m. Its +x and +z sides are a sheer
  // 1.2 m drop (the ledge); stairs climb its -z side.
  b.Node("platform.stairs", b.Mesh("platform.stairs", CenteredBox(4.0f, 0.6f, 4.0f), platform_mat),
         {12.0, 0.6, 12.0});
  // Five steps of 0.20 m rise and 0.35 m run (the sixth rise is the platform), x in [10, 14],
  // rising toward +z and ending at the platform's edge z = 8.
  {
    MeshData steps;
    for (int i = 0; i < 5; ++i) {
      const float z0 = -0.35f * static_cast<float>(5 - i);
      const float z1 = -0.35f * static_cast<float>(4 - i);
      steps.Box(-2.0f, 0.0f, z0, 2.0f, 0.2f * static_cast<float>(i + 1), z1);
    }
    b.Node("stairs", b.Mesh("stairs", steps, stairs_mat), {12.0, 0.0, 8.0});
  }

  // Platform B: x in [-16, -8], z in [8, 16], top at 1.5 m, reached by a 20 degree ramp on its
  // -z side (x in [-14, -10]).
  b.Node("platform.ramp", b.Mesh("platform.ramp", CenteredBox(4.0f, 0.75f, 4.0f), platform_mat),
         {-12.0, 0.75, 12.0});
  {
    const double h = 1.5;
    const double len = h / kTan20;
    // Slope normal (0, len, -h) / sqrt(len^2 + h^2) = (0, cos20, -sin20).
    MeshData ramp;
    ramp.Wedge(4.0f, static_cast<float>(len), static_cast<float>(h), 0.93969262078590838f,
               0.34202014332566873f);
    b.Node("ramp.gentle", b.Mesh("ramp.gentle", ramp, ramp_mat), {-12.0, 0.0, 8.0 - len});
  }

  // A free-standing 55 degree ramp, 2 m high: too steep to walk, x in [-2, 2], rising toward +z
  // from z = -10.
  {
    const double h = 2.0;
    const double len = h / kTan55;
    MeshData ramp;
    ramp.Wedge(4.0f, static_cast<float>(len), static_cast<float>(h), 0.57357643635104609f,
               0.81915204428899178f);
    b.Node("ramp.steep", b.Mesh("ramp.steep", ramp, steep_mat), {0.0, 0.0, -10.0});
  }

  // Pillars, 0.8 x 3 x 0.8 m.
  {
    const int pillar = b.Mesh("pillar", CenteredBox(0.4f, 1.5f, 0.4f), pillar_mat);
    const double spots[][2] = {{-6.0, -5.0}, {6.0, -5.0},   {-6.0, 3.0},
                               {5.0, 3.0},   {-15.0, -4.0}, {15.0, -10.0}};
    int i = 0;
    for (const auto& s : spots) {
      char name[32];
      std::snprintf(name, sizeof name, "pillar.%02d", i++);
      b.Node(name, pillar, {s[0], 1.5, s[1]});
    }
  }

  // Inner cover walls, 4 m long, 2 m high, 0.3 m thick; some turned by 45 or 90 degrees.
  {
    const int cover = b.Mesh("cover", CenteredBox(2.0f, 1.0f, 0.15f), cover_mat);
    b.Node("cover.00", cover, {8.0, 1.0, -14.0});
    b.Node("cover.01", cover, {-10.0, 1.0, -12.0}, YawQuat(1));
    b.Node("cover.02", cover, {14.0, 1.0, -3.0}, YawQuat(2));
    b.Node("cover.03", cover, {-2.0, 1.0, 12.0}, YawQuat(-1));
  }

  // Ten targets, centres 1-2.5 m up; three on rails.
  {
    MeshData octa;
    octa.Octahedron(0.4f);
    const int target = b.Mesh("target", octa, target_mat);
    struct T {
      double x, y, z;
      bool rail;
      double ex, ey, ez, period;
    };
    const T targets[10] = {
        {0.0, 1.5, 0.0, false, 0, 0, 0, 0},
        {13.0, 2.4, 13.0, false, 0, 0, 0, 0},   // on platform A
        {-12.0, 2.5, 14.0, false, 0, 0, 0, 0},  // on platform B
        {-17.0, 1.5, -17.0, false, 0, 0, 0, 0},
        {17.0, 1.5, -17.0, false, 0, 0, 0, 0},
        {-4.0, 1.8, -17.0, true, 6.0, 1.8, -17.0, 6.0},
        {-17.0, 2.3, -2.0, true, -17.0, 2.3, 6.0, 6.0},
        {17.0, 1.2, 6.0, false, 0, 0, 0, 0},
        {5.0, 2.2, 17.0, true, -5.0, 2.2, 17.0, 8.0},
        {-6.0, 2.0, -14.0, false, 0, 0, 0, 0},
    };
    for (int i = 0; i < 10; ++i) {
      const T& t = targets[i];
      char name[32];
      std::snprintf(name, sizeof name, "target.%02d", i);
      const int node = b.Node(name, target, {t.x, t.y, t.z});
      tinygltf::Value::Object extras;
      extras["radius"] = Num(0.4);
      if (t.rail) {
        extras["rail_end"] =
            tinygltf::Value(tinygltf::Value::Array{Num(t.ex), Num(t.ey), Num(t.ez)});
        extras["rail_period_s"] = Num(t.period);
      }
      b.SetExtras(node, tinygltf::Value(extras));
    }
  }

  // Eight spawns on the ground, each facing roughly toward the centre (yaw in eighths of a turn;
  // yaw 0 faces +Z, +2 faces +X).
  {
    struct S {
      double x, z;
      int yaw_eighths;
    };
    const S spawns[8] = {{0.0, -16.0, 0},  {16.0, -16.0, -3}, {17.0, 0.0, -2},   {3.0, 17.0, 4},
                         {-17.0, 17.0, 3}, {-17.0, 3.0, 2},   {-16.0, -16.0, 1}, {8.0, -6.0, -1}};
    for (int i = 0; i < 8; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "spawn.%02d", i);
      b.Node(name, -1, {spawns[i].x, 0.0, spawns[i].z}, YawQuat(spawns[i].yaw_eighths));
    }
  }

  if (!b.Write(dir)) {
    std::fprintf(stderr, "howl-gen-arena: cannot write %s/arena.gltf\n", dir.c_str());
    return 1;
  }
  return 0;
}
