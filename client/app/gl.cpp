#include "client/app/gl.hpp"

#include <epoxy/gl.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <glm/gtc/type_ptr.hpp>

namespace howl::gl {

namespace {

bool ReadFile(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open shader file";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

GLuint Compile(GLenum stage, const std::string& path, const std::string& source,
               std::string* error) {
  GLuint shader = glCreateShader(stage);
  const char* src = source.c_str();
  glShaderSource(shader, 1, &src, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    *error = path + ": compile failed:\n" + log;
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

static_assert(kWrapRepeat == GL_REPEAT && kWrapClampToEdge == GL_CLAMP_TO_EDGE &&
              kWrapMirroredRepeat == GL_MIRRORED_REPEAT);

GLint ToGlWrap(int mode) {
  return mode == kWrapClampToEdge || mode == kWrapMirroredRepeat ? mode : GL_REPEAT;
}

GLenum ToGl(AttribType type) {
  switch (type) {
    case AttribType::kUInt8:
      return GL_UNSIGNED_BYTE;
    case AttribType::kUInt16:
      return GL_UNSIGNED_SHORT;
    case AttribType::kFloat:
      break;
  }
  return GL_FLOAT;
}

}  // namespace

bool CheckContext(std::string* version, std::string* renderer, std::string* error) {
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  *version = v ? v : "?";
  *renderer = r ? r : "?";
  if (epoxy_gl_version() < 33) {
    *error = "OpenGL 3.3 core is required, the context offers " + *version;
    return false;
  }
  return true;
}

Shader::~Shader() {
  if (program_) glDeleteProgram(program_);
}

bool Shader::Load(const std::string& vertex_path, const std::string& fragment_path,
                  std::string* error) {
  std::string vs_text, fs_text;
  if (!ReadFile(vertex_path, &vs_text, error) || !ReadFile(fragment_path, &fs_text, error)) {
    return false;
  }
  GLuint vs = Compile(GL_VERTEX_SHADER, vertex_path, vs_text, error);
  if (!vs) return false;
  GLuint fs = Compile(GL_FRAGMENT_SHADER, fragment_path, fs_text, error);
  if (!fs) {
    glDeleteShader(vs);
    return false;
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    *error = vertex_path + " + " + fragment_path + ": link failed:\n" + log;
    glDeleteProgram(program);
    return false;
  }
  if (program_) glDeleteProgram(program_);
  program_ = program;
  locations_.clear();
  return true;
}

void Shader::Use() const {
  glUseProgram(program_);
}

int Shader::Location(const char* name) {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  int loc = glGetUniformLocation(program_, name);
  locations_.emplace(name, loc);
  return loc;
}

void Shader::Set(const char* name, int value) {
  glUniform1i(Location(name), value);
}
void Shader::Set(const char* name, float value) {
  glUniform1f(Location(name), value);
}
void Shader::Set(const char* name, const glm::vec2& v) {
  glUniform2f(Location(name), v.x, v.y);
}
void Shader::Set(const char* name, const glm::vec3& v) {
  glUniform3f(Location(name), v.x, v.y, v.z);
}
void Shader::Set(const char* name, const glm::vec4& v) {
  glUniform4f(Location(name), v.x, v.y, v.z, v.w);
}
void Shader::Set(const char* name, const glm::mat4& m) {
  glUniformMatrix4fv(Location(name), 1, GL_FALSE, glm::value_ptr(m));
}
void Shader::SetArray(const char* name, const glm::mat4* values, int count) {
  if (count <= 0) return;
  glUniformMatrix4fv(Location(name), count, GL_FALSE, glm::value_ptr(values[0]));
}

Mesh::~Mesh() {
  if (ibo_) glDeleteBuffers(1, &ibo_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void Mesh::Create(size_t stride, const std::vector<VertexAttrib>& attribs, bool dynamic) {
  stride_ = stride;
  dynamic_ = dynamic;
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glGenBuffers(1, &ibo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  for (const VertexAttrib& a : attribs) {
    glEnableVertexAttribArray(a.location);
    const void* offset = reinterpret_cast<const void*>(a.offset);
    if (a.integer) {
      glVertexAttribIPointer(a.location, a.components, ToGl(a.type), static_cast<GLsizei>(stride),
                             offset);
    } else {
      glVertexAttribPointer(a.location, a.components, ToGl(a.type),
                            a.normalized ? GL_TRUE : GL_FALSE, static_cast<GLsizei>(stride),
                            offset);
    }
  }
  glBindVertexArray(0);
}

void Mesh::Update(const void* vertices, size_t vertex_count, const uint32_t* indices,
                  size_t index_count) {
  const GLenum usage = dynamic_ ? GL_STREAM_DRAW : GL_STATIC_DRAW;
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_count * stride_), vertices, usage);
  if (indices) {
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(index_count * sizeof(uint32_t)),
                 indices, usage);
  }
  glBindVertexArray(0);
  vertex_count_ = vertex_count;
  index_count_ = indices ? index_count : 0;
}

void Mesh::Draw(Primitive primitive, uint32_t first, uint32_t count) const {
  const GLenum mode = primitive == Primitive::kLines ? GL_LINES : GL_TRIANGLES;
  glBindVertexArray(vao_);
  if (index_count_ > 0) {
    if (count == 0) count = static_cast<uint32_t>(index_count_) - first;
    if (count > 0) {
      glDrawElements(mode, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<size_t>(first) * sizeof(uint32_t)));
    }
  } else {
    if (count == 0) count = static_cast<uint32_t>(vertex_count_) - first;
    if (count > 0) glDrawArrays(mode, static_cast<GLint>(first), static_cast<GLsizei>(count));
  }
  glBindVertexArray(0);
}

DepthTarget::~DepthTarget() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (texture_) glDeleteTextures(1, &texture_);
}

bool DepthTarget::Create(int size, std::string* error) {
  size_ = size;
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, texture_, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    *error = "shadow map framebuffer incomplete (status " + std::to_string(status) + ")";
    return false;
  }
  return true;
}

void DepthTarget::BeginWrite() {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, size_, size_);
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
}

void DepthTarget::EndWrite() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void DepthTarget::BindTexture(int unit) const {
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  glBindTexture(GL_TEXTURE_2D, texture_);
}

Texture::~Texture() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void Texture::Create(int width, int height, const uint8_t* rgba, int wrap_s, int wrap_t) {
  if (!texture_) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               rgba);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, ToGlWrap(wrap_s));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, ToGlWrap(wrap_t));
  glBindTexture(GL_TEXTURE_2D, 0);
}

void Texture::Bind(int unit) const {
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  glBindTexture(GL_TEXTURE_2D, texture_);
}

void DrawFullscreenTriangle() {
  static GLuint vao = 0;  // core profile needs a bound VAO even without attributes
  if (!vao) glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
}

void Viewport(int width, int height) {
  glViewport(0, 0, width, height);
}

void Clear(const glm::vec4& c) {
  glClearColor(c.x, c.y, c.z, c.w);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void ClearDepth() {
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
}

void SetDepthTest(bool on) {
  if (on) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
}

void SetDepthWrite(bool on) {
  glDepthMask(on ? GL_TRUE : GL_FALSE);
}

void SetCullBackFaces(bool on) {
  if (on) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
}

void SetBlend(Blend blend) {
  switch (blend) {
    case Blend::kNone:
      glDisable(GL_BLEND);
      break;
    case Blend::kAlpha:
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      break;
    case Blend::kAdditive:
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE);
      break;
  }
}

void ReadPixels(int width, int height, std::vector<uint8_t>* rgba) {
  const size_t row = static_cast<size_t>(width) * 4;
  std::vector<uint8_t> flipped(row * static_cast<size_t>(height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, flipped.data());
  rgba->resize(flipped.size());
  // GL's rows run bottom to top.
  for (int y = 0; y < height; ++y) {
    std::memcpy(rgba->data() + static_cast<size_t>(y) * row,
                flipped.data() + static_cast<size_t>(height - 1 - y) * row, row);
  }
}

}  // namespace howl::gl
