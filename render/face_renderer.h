// Draws a face::FaceModel with OpenGL 3.3 core under a portrait studio light: skin with a wrapped
// (subsurface-style) diffuse and a two-lobe specular under Fresnel, eyes with iris, pupil and a
// corneal highlight, teeth, tongue and the mouth's inside darkened behind the lips, a dark mouth
// cavity, and a soft shadow of the key light (a 512x512 shadow map of the rest pose, made once
// at construction, percentage-closer filtered once per vertex into a vertex attribute). Linear light,
// sRGB-encoded output. The GLSL is render/shaders/ (the browser's renderer, web/mien-renderer.js, runs the
// same files); skin is lit per vertex (Look::per_pixel_skin for per pixel), the other parts per pixel; the
// pupils follow FAPs 29/30 (setPupilDilation()).
//
// The GPU buffers are allocated once, at construction, with each sub-mesh's vertex count. Each
// frame the caller uploads deformed positions and normals (e.g. face::FaceDeformer's spans) with
// upload(); draw() then renders the face into the bound framebuffer. Neither
// allocates nor throws.
//
// Materials follow PartRole (face/face_model.h); SubMesh::colors (per vertex: albedo with any baked
// ambient occlusion multiplied in) or else SubMesh::base_color gives the albedo (linear RGB).
// Eyes without vertex colours: the iris and pupil are drawn procedurally on the eyeball, around the axis from
// the eyeball's centre through its pupil feature point (3.5 / 3.6; +z without one), so any sphere-like eye
// mesh works. Radii are fractions of the eyeball radius: iris 0.48, pupil 0.2 (a 24 mm eyeball with a 12 mm
// iris and a 5 mm pupil; Bekerman et al. 2014, "Variations in eyeball diameters"). Inner mouth: a dark bowl
// (an open-fronted half-ellipsoid sized from MW, two-sided) is placed behind the lips so that an open mouth
// never shows the background, the far side of the head or of a mask-like mesh. Back faces of the skin, the
// eyes and every closed, outward-wound part are culled (counter-clockwise is the front).
//
// The shadow is baked to the rest pose: each vertex looks itself up by its rest position and
// normal once, at construction, and keeps its key light's visibility (a 4x4 grid of bilinear
// comparisons two texels apart) as a vertex attribute, interpolated across its triangles. So a shadow moves
// with the skin it falls on (the nose's shadow stays on the same cheek as the face speaks) instead
// of following the light as the face deforms or the head turns, and a frame pays no shadow lookup.
// That trade keeps the frame at its budget on llvmpipe: a depth pass of the posed head every frame
// costs about as much CPU again as the whole frame, per-pixel lookups about a quarter (docs/rendering.md).
// The penumbra (about eight texels) is wider than the skin's vertex spacing on the neck, so its
// edge shows no staircase of triangles. The map covers the bounding sphere of every part at rest.
//
// draw() draws the skin first and flushes it to the rasteriser before the other parts (llvmpipe
// rasterises it on its threads while the calling thread processes the rest), the mouth's inside
// (teeth, gums, tongue) with simplified triangles (triangleCount()) and under a scissor box around
// the mouth's opening (Look::scissor_mouth_interior). Each part's vertices sit in the buffers in
// the order llvmpipe shades them once each (meshoptimizer's vertex cache and fetch order), which
// upload() follows.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "face/face_model.h"
#include "render/camera.h"
#include "render/gl.h"

namespace mien::render {

struct Look {
  glm::vec3 background{0.30f, 0.32f, 0.35f};  // linear RGB of the backdrop
  glm::vec3 iris{0.16f, 0.30f, 0.45f};        // linear RGB of the iris
  glm::vec3 cavity{0.045f, 0.008f, 0.010f};   // linear RGB of the inner mouth
  // Skin is lit per vertex (Gouraud; ~40 % less CPU per frame on llvmpipe). true lights it per
  // pixel: the reference the fast path is measured against (render_bench), or for coarse meshes.
  bool per_pixel_skin = false;
  // Teeth, tongue and the mouth bowl are drawn under a scissor box around the projection of the
  // mouth's rim (the skin along the inner lip contour, FDPs 2.2-2.9), through which alone they
  // show: the same pixels for less work. false draws them unclipped: the reference it is tested
  // against.
  bool scissor_mouth_interior = true;
};

// sRGB's encoding (IEC 61966-2-1) of a linear colour, clamped to 0..1: what the shaders' srgb() does.
glm::vec3 srgbEncode(glm::vec3 linear);

class FaceRenderer {
 public:
  // Needs a current GL 3.3 core context. Compiles the shaders and allocates every buffer.
  // Throws InputError when a sub-mesh is malformed (normals size, triangle indices out of range)
  // and RuntimeError when GL fails.
  explicit FaceRenderer(const face::FaceModel& model, const Look& look = {});
  ~FaceRenderer();
  FaceRenderer(FaceRenderer&&) noexcept;
  FaceRenderer& operator=(FaceRenderer&&) noexcept;

  std::size_t meshCount() const { return meshes_.size(); }
  // The vertex count upload() takes for sub-mesh `mesh`: the model's.
  std::size_t vertexCount(std::size_t mesh) const {
    return mesh < meshes_.size() ? meshes_[mesh].model_vertices : 0;
  }
  // The triangles draw() draws: the model's, but inside the mouth (teeth, gums, tongue), whose
  // triangles are simplified to within 0.05 % of the model's size (a quarter of a pixel at 512 x
  // 512 when the face fills the frame) over the same vertices.
  std::size_t triangleCount() const;
  const Camera& defaultCamera() const { return default_camera_; }

  // Replaces the pose of sub-mesh `mesh` (model units; unit normals). Returns false, changing
  // nothing, when `mesh` is out of range or a span's size differs from the mesh's vertex count.
  bool upload(std::size_t mesh, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
  // Puts every sub-mesh (and the mouth bowl) back in the model's neutral pose.
  void uploadNeutral(const face::FaceModel& model);
  // Pupil size from FAPs 29 (left) and 30 (right), dilate_l/r_pupil, in IRISD: the pupil diameter
  // grows by value * IRISD (MPEG-4; the deformer leaves these FAPs to the renderer). The neutral
  // pupil is the paint's on a painted eye (a third of IRISD0, docs/mpeg4.md §1; a model without
  // FAPU cannot dilate), 0.2 eyeball radii on a procedural one whose IRISD is its 0.96-radius
  // iris diameter / 1024. Clamped to 10..95 % of the iris radius. Non-finite values count as 0.
  void setPupilDilation(float left, float right);
  // Turns what the renderer adds to the face (the mouth bowl) with the head: p' = pivot + R (p -
  // pivot), as FaceDeformer::headRotation() and neckPivot() give them. The model's own sub-meshes
  // come posed already (upload). No allocation.
  void setHeadPose(const glm::mat3& rotation, glm::vec3 pivot);
  // The pupil radius of eye sub-mesh `mesh` in its eye frame (sine of the angle from the eye's
  // axis); 0 for other sub-meshes. For tests.
  float pupilRadius(std::size_t mesh) const;

  // Clears and draws the face into the bound framebuffer over `viewport` (pixels).
  void draw(const Camera& camera, glm::ivec2 viewport) const;

 private:
  struct GpuMesh {
    VertexArray vao;
    // rest: the rest pose, for the shadow bake; key_visibility: its result (RGBA8, red used).
    Buffer positions, normals, rest, eye_local, colours, key_visibility, indices;
    // vertices: in the buffers, in the shading order (face_renderer.cpp's shadingOrder()); gather[i]:
    // the model's vertex that buffer vertex i is (empty: the model's order); model_vertices: the
    // sub-mesh's own count, what upload() takes.
    std::size_t vertices = 0, model_vertices = 0;
    std::vector<std::uint32_t> gather;
    GLsizei index_count = 0;
    int material = 0;
    bool cull = false;  // draw front faces only
    glm::vec3 colour{0.8f};
    // Eyes: pupil radius now and at rest (eye-frame units), its change per IRISD, the iris colour.
    float pupil = 0.0f, pupil_rest = 0.0f, pupil_scale = 0.0f;
    glm::vec3 iris{0.0f};
    bool left_eye = false;
    // Skin: the vertices of the mouth's rim (Look::scissor_mouth_interior) and their posed positions.
    std::vector<std::uint32_t> mouth_rim;
    std::vector<glm::vec3> mouth_rim_positions;
  };
  GpuMesh makeMesh(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                   std::span<const glm::uvec3> triangles, std::span<const glm::vec3> eye_local,
                   std::span<const glm::vec3> colours, int material, glm::vec3 colour, bool dynamic);

  struct Uniforms {
    GLint view_projection, camera, iris, cavity, mouth, mouth_depth, pupil, pupil_rest, shadow_sphere,
        shadow_map, shadow_texel, shadow_offset, bake_rows;
  };
  struct MaterialProgram {
    Program program;
    Uniforms uniforms;
  };
  std::vector<MaterialProgram> programs_;  // by material (face_renderer.cpp's Material), then the shadow pass
  std::vector<GpuMesh> meshes_;            // one per model sub-mesh, same order
  std::vector<GpuMesh> extra_meshes_;      // the mouth cavity
  std::vector<glm::vec3> bowl_rest_positions_, bowl_rest_normals_;  // its unturned shape
  std::vector<glm::vec3> bowl_positions_, bowl_normals_;            // scratch for setHeadPose
  glm::mat3 bowl_rotation_{1.0f};
  Camera default_camera_;
  Look look_;
  // Model units: the lips' front midpoint, where the inner-mouth shadow starts, and its depth (0: no mouth).
  glm::vec3 mouth_{0.0f};
  float mouth_depth_ = 0.0f;
};

}  // namespace mien::render
