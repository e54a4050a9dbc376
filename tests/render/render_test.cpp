// The renderer on the headless EGL context: GL objects, the offscreen target, images, camera
// framing, the face's materials, and golden images compared with a tolerance.
//
// Golden images live in tests/data/render/. To regenerate them after a deliberate change to the
// renderer or the head, run the test with MIEN_UPDATE_GOLDEN=1 and look at the new PNGs:
//   MIEN_UPDATE_GOLDEN=1 build/release/tests/render/render_test --gtest_filter='Golden*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <type_traits>

#include "config/error.h"
#include "face/deformer.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_head.h"
#include "render/camera.h"
#include "render/face_renderer.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/offscreen.h"
#include "render/video.h"
#include "tests/render/test_head.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien::render;
namespace face = mien::face;

std::filesystem::path outputDir() {
  const auto dir = std::filesystem::path(MIEN_BINARY_DIR) / "tests/render/out";
  std::filesystem::create_directories(dir);
  return dir;
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { context_ = new HeadlessContext(); }
  static void TearDownTestSuite() {
    delete context_;
    context_ = nullptr;
  }
  static HeadlessContext* context_;
};
HeadlessContext* RenderTest::context_ = nullptr;

RgbaImage renderPose(const face::FaceModel& model, const mien::test::TestPose& pose, int size = 256,
                     int samples = 4) {
  FaceRenderer renderer(model);
  std::vector<std::vector<glm::vec3>> positions, normals;
  mien::test::poseTestHead(model, pose, positions, normals);
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    EXPECT_TRUE(renderer.upload(m, positions[m], normals[m]));
  OffscreenTarget target(size, size, samples);
  target.bind();
  renderer.draw(renderer.defaultCamera(), {size, size});
  return target.readImage();
}

// Pixel (x, y from the top) where model point `p` lands for `camera` on a size x size image.
glm::ivec2 project(const Camera& camera, glm::vec3 p, int size) {
  const glm::vec4 clip = camera.projection(1.0f) * camera.view() * glm::vec4(p, 1.0f);
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {static_cast<int>((ndc.x * 0.5f + 0.5f) * size), static_cast<int>((0.5f - ndc.y * 0.5f) * size)};
}

glm::vec3 pixelAt(const RgbaImage& image, glm::ivec2 at) {
  const std::uint8_t* p = image.pixel(at.x, at.y);
  return {p[0], p[1], p[2]};
}

}  // namespace

namespace {

TEST_F(RenderTest, ContextIsCoreProfile) {
  const std::string text = context_->description();
  EXPECT_NE(text.find("Core Profile"), std::string::npos) << text;
  EXPECT_EQ(context_->framebufferSize(), glm::ivec2(0, 0));
}

TEST_F(RenderTest, GlObjectsAreMoveOnlyOwners) {
  static_assert(!std::is_copy_constructible_v<Buffer> && std::is_nothrow_move_constructible_v<Buffer>);
  static_assert(!std::is_copy_assignable_v<Program> && std::is_nothrow_move_assignable_v<Program>);
  GLuint id = 0;
  {
    Buffer a;
    glBindBuffer(GL_ARRAY_BUFFER, a.id());  // a name becomes a buffer object once bound
    id = a.id();
    EXPECT_NE(id, 0u);
    Buffer b(std::move(a));
    EXPECT_EQ(a.id(), 0u);
    EXPECT_EQ(b.id(), id);
    EXPECT_TRUE(glIsBuffer(id));
    Buffer c;
    c = std::move(b);
    EXPECT_EQ(c.id(), id);
  }
  EXPECT_FALSE(glIsBuffer(id));  // deleted once, by the last owner
  VertexArray vao;
  Framebuffer fbo;
  EXPECT_NE(vao.id(), fbo.id() + 1000000u);
  EXPECT_NO_THROW(checkGl("test"));
}

TEST_F(RenderTest, ShaderErrorsNameTheProgramAndCarryTheDriverLog) {
  try {
    Program bad("broken", "#version 330 core\nvoid main() { gl_Position = vec4(0); }\n",
                "#version 330 core\nout vec4 c;\nvoid main() { c = undefined_thing; }\n");
    FAIL() << "a broken shader compiled";
  } catch (const mien::RuntimeError& error) {
    const std::string text = error.what();
    EXPECT_EQ(text.rfind("render::Program(): fragment shader of broken does not compile, expected valid GLSL "
                         "3.30 but got ",
                         0),
              0u)
        << text;
    EXPECT_NE(text.find("undefined_thing"), std::string::npos) << text;
  }
  Program good("good",
               "#version 330 core\nuniform float u_used;\nvoid main() { gl_Position = vec4(u_used); }\n",
               "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1); }\n");
  EXPECT_GE(good.uniform("u_used"), 0);
  try {
    good.uniform("u_typo");
    FAIL();
  } catch (const mien::RuntimeError& error) {
    EXPECT_STREQ(error.what(),
                 "render::Program::uniform(): no active uniform \"u_typo\", expected a uniform the shader "
                 "uses but got none");
  }
}

TEST_F(RenderTest, OffscreenTargetRejectsBadSizesAndSampleCounts) {
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  try {
    OffscreenTarget target(64, 64, 64);
    FAIL();
  } catch (const mien::InputError& error) {
    EXPECT_EQ(std::string(error.what()), "render::OffscreenTarget(): MSAA samples, expected 0.." +
                                             std::to_string(max_samples) + " but got 64");
  }
  EXPECT_THROW(OffscreenTarget(0, 64, 0), mien::InputError);
  EXPECT_THROW(OffscreenTarget(64, -1, 0), mien::InputError);
  OffscreenTarget target(8, 4, 0);
  std::vector<std::uint8_t> small(8 * 4 * 4 - 1);
  EXPECT_FALSE(target.readRgba(small));
}

TEST_F(RenderTest, ReadbackIsBottomUpAndImagesTopDown) {
  for (const int samples : {0, 4}) {
    OffscreenTarget target(4, 2, samples);
    target.bind();
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 0, 4, 1);  // GL's row 0 is the bottom row
    glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    std::vector<std::uint8_t> raw(target.byteSize());
    ASSERT_TRUE(target.readRgba(raw));
    EXPECT_EQ(raw[0], 255);  // first bytes: the bottom row, red
    EXPECT_EQ(raw[2], 0);
    EXPECT_EQ(raw[4 * 4 + 2], 255);  // second row: blue
    const RgbaImage image = target.readImage();
    EXPECT_EQ(pixelAt(image, {0, 0}), glm::vec3(0, 0, 255)) << "samples " << samples;
    EXPECT_EQ(pixelAt(image, {3, 1}), glm::vec3(255, 0, 0)) << "samples " << samples;
  }
}

TEST(Image, PngRoundTripAndErrors) {
  RgbaImage image{3, 2, {}};
  for (int i = 0; i < 24; ++i) image.pixels.push_back(static_cast<std::uint8_t>(i * 10));
  const auto file = outputDir() / "roundtrip.png";
  writePng(file, image);
  const RgbaImage back = readPng(file);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, image.pixels);
  const ImageDiff same = compareImages(image, back, 0);
  EXPECT_EQ(same.max_abs, 0);
  EXPECT_EQ(same.fraction_over, 0.0);

  RgbaImage other = image;
  other.pixel(2, 1)[1] = static_cast<std::uint8_t>(other.pixel(2, 1)[1] + 30);  // one channel of one pixel
  const ImageDiff diff = compareImages(image, other, 10);
  EXPECT_EQ(diff.max_abs, 30);
  EXPECT_DOUBLE_EQ(diff.mean_abs, 30.0 / 18.0);
  EXPECT_DOUBLE_EQ(diff.fraction_over, 1.0 / 6.0);

  try {
    compareImages(image, RgbaImage{2, 2, std::vector<std::uint8_t>(16)}, 0);
    FAIL();
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(), "render::compareImages(): image sizes differ, expected 3x2 but got 2x2");
  }
  try {
    readPng(outputDir() / "no-such.png");
    FAIL();
  } catch (const mien::InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("render::readPng(): cannot read image ", 0), 0u)
        << error.what();
  }
  EXPECT_THROW(writePng(outputDir() / "bad.png", RgbaImage{4, 4, {}}), mien::RuntimeError);
}

TEST(Camera, FramesTheFaceFromItsFeaturePoints) {
  const face::FaceModel model = mien::test::makeTestHead();
  const Camera camera = frameFace(model, 1.0f);
  const int size = 512;
  const glm::ivec2 chin = project(camera, *model.fdpPosition({2, 1}), size);
  const glm::ivec2 top = project(camera, *model.fdpPosition({11, 4}), size);
  const glm::ivec2 left = project(camera, *model.fdpPosition({3, 5}), size);
  const glm::ivec2 right = project(camera, *model.fdpPosition({3, 6}), size);
  // The whole head is in the picture with a margin, the pupils are level and centred.
  EXPECT_GT(top.y, size * 0.02);
  EXPECT_LT(top.y, size * 0.2);
  EXPECT_LT(chin.y, size * 0.98);
  EXPECT_GT(chin.y, size * 0.8);
  EXPECT_NEAR(0.5 * (left.x + right.x), size / 2, 2);
  EXPECT_NEAR(left.y, right.y, 1);
  EXPECT_GT(left.x, right.x);  // the face's own left is on the image's right (we look at it)
  // Orbiting keeps the distance and the target.
  const Camera turned = camera.orbited(0.5f, 0.2f);
  EXPECT_NEAR(glm::distance(turned.eye, turned.target), glm::distance(camera.eye, camera.target), 1e-4);
  EXPECT_GT(turned.eye.x, camera.eye.x);
  EXPECT_NEAR(glm::distance(camera.zoomed(0.5f).eye, camera.target),
              0.5f * glm::distance(camera.eye, camera.target), 1e-4);
  // A model without feature points is framed by its bounding box.
  face::FaceModel bare = model;
  bare.feature_points.clear();
  const Camera box = frameFace(bare, 1.0f);
  EXPECT_NEAR(box.target.x, 0.0f, 1e-3);
  EXPECT_GT(box.eye.z, 1.0f);
}

TEST_F(RenderTest, RendererRejectsMalformedMeshesAndMismatchedUploads) {
  face::FaceModel model = mien::test::makeTestHead();
  {
    face::FaceModel broken = model;
    broken.meshes[3].triangles[5].y = 100000;
    try {
      FaceRenderer renderer(broken);
      FAIL();
    } catch (const mien::InputError& error) {
      EXPECT_STREQ(error.what(),
                   "render::FaceRenderer(): vertex index in triangle 5 of sub-mesh \"upper_teeth\" of model "
                   "\"test-head\", expected less than 164 but got 100000");
    }
  }
  {
    face::FaceModel broken = model;
    broken.meshes[1].normals.pop_back();
    EXPECT_THROW(FaceRenderer{broken}, mien::InputError);
  }
  FaceRenderer renderer(model);
  EXPECT_EQ(renderer.meshCount(), model.meshes.size());
  const auto& skin = model.meshes[0];
  EXPECT_TRUE(renderer.upload(0, skin.positions, skin.normals));
  EXPECT_FALSE(renderer.upload(0, std::span(skin.positions).first(10), skin.normals));
  EXPECT_FALSE(renderer.upload(0, skin.positions, model.meshes[1].normals));
  EXPECT_FALSE(renderer.upload(model.meshes.size(), skin.positions, skin.normals));
  // Every triangle is drawn but inside the mouth (teeth, gums, tongue), which is simplified.
  std::size_t outside = 0, inside = 0;
  for (const auto& mesh : model.meshes)
    (mesh.role == face::PartRole::kUpperTeeth || mesh.role == face::PartRole::kLowerTeeth ||
             mesh.role == face::PartRole::kTongue
         ? inside
         : outside) += mesh.triangles.size();
  ASSERT_GT(inside, 0u);
  EXPECT_LT(renderer.triangleCount(), outside + inside);
  EXPECT_GE(renderer.triangleCount(), outside + inside / 10);
}

TEST_F(RenderTest, MaterialsShowInThePixels) {
  const face::FaceModel model = mien::test::makeTestHead();
  const int size = 256;
  const RgbaImage neutral = renderPose(model, {}, size);
  const RgbaImage open = renderPose(model, {.jaw = 1}, size);
  const Camera camera = frameFace(model, 1.0f);
  // The backdrop is the Look's background, sRGB-encoded.
  const Look look;
  const glm::vec3 backdrop = glm::round(srgbEncode(look.background) * 255.0f);
  EXPECT_EQ(pixelAt(neutral, {2, 2}), backdrop);
  // Pupils are near black; the iris beside them is blue; skin is warm (red > green > blue).
  for (const face::FdpId pupil : {face::FdpId{3, 5}, face::FdpId{3, 6}}) {
    const glm::ivec2 at = project(camera, *model.fdpPosition(pupil), size);
    const glm::vec3 dark = pixelAt(neutral, at);
    const glm::vec3 iris = pixelAt(neutral, at + glm::ivec2(0, 4));
    EXPECT_LT(dark.r + dark.g + dark.b, 200) << pupil.text();
    EXPECT_LT(dark.r + dark.g + dark.b, 0.7f * (iris.r + iris.g + iris.b)) << pupil.text();
    EXPECT_GT(iris.b, iris.r + 20) << pupil.text();
  }
  const glm::vec3 forehead =
      pixelAt(neutral, project(camera, *model.fdpPosition({11, 1}), size) + glm::ivec2(0, 10));
  EXPECT_GT(forehead.r, forehead.g);
  EXPECT_GT(forehead.g, forehead.b);
  // An open jaw shows the dark inner mouth between the lips, where the closed mouth shows skin or teeth.
  const glm::vec3 lip_top = *model.fdpPosition({2, 2});
  const glm::ivec2 inside = project(camera, lip_top - glm::vec3(0.0f, 0.12f, 0.0f), size);
  const glm::vec3 dark = pixelAt(open, inside);
  EXPECT_LT(dark.r + dark.g + dark.b, 120) << dark.r << " " << dark.g << " " << dark.b;
  const glm::vec3 closed = pixelAt(neutral, inside);
  EXPECT_GT(closed.r + closed.g + closed.b, 300);
}

// Dark pixels (channel sum under 120) in the square of half-size `half` around `centre`.
int darkPixels(const RgbaImage& image, glm::ivec2 centre, int half) {
  int count = 0;
  for (int y = centre.y - half; y <= centre.y + half; ++y)
    for (int x = centre.x - half; x <= centre.x + half; ++x) {
      const glm::vec3 c = pixelAt(image, {x, y});
      if (c.r + c.g + c.b < 120) ++count;
    }
  return count;
}

std::size_t meshWithRole(const face::FaceModel& model, face::PartRole role) {
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    if (model.meshes[m].role == role) return m;
  ADD_FAILURE() << "no sub-mesh with that role";
  return 0;
}

RgbaImage drawWithPupils(const face::FaceModel& model, FaceRenderer& renderer, float left, float right,
                         int size) {
  renderer.setPupilDilation(left, right);
  OffscreenTarget target(size, size, 0);
  target.bind();
  renderer.draw(frameFace(model, 1.0f), {size, size});
  return target.readImage();
}

// FAPs 29/30 (dilate_l/r_pupil, IRISD): the pupil diameter grows by value * IRISD.
// Closed, outward-wound parts are drawn with their back faces culled (llvmpipe then skips half of
// their triangles), other parts two-sided: culling must change no pixel. An octahedron, once closed
// and once with a stray triangle (inside it, hidden, and inside the bounds the shadow map covers)
// that keeps it from being closed, looks the same
// from every side, the right way out and inside out (which must not be culled: its far faces would
// show); a lone triangle seen from behind still shows.
TEST_F(RenderTest, CullingClosedPartsChangesNoPixel) {
  const auto part = [](std::vector<glm::vec3> positions, std::vector<glm::uvec3> triangles) {
    face::FaceModel model;
    model.name = "part";
    face::SubMesh& mesh = model.meshes.emplace_back();
    mesh.name = "tongue";
    mesh.role = face::PartRole::kTongue;
    mesh.positions = std::move(positions);
    mesh.triangles = std::move(triangles);
    for (const glm::vec3& p : mesh.positions) mesh.normals.push_back(glm::normalize(p));
    return model;
  };
  const auto octahedron = [&](bool inside_out, bool stray) {
    std::vector<glm::vec3> positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    std::vector<glm::uvec3> triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                         {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    if (inside_out)
      for (glm::uvec3& t : triangles) std::swap(t.y, t.z);
    if (stray) {
      positions.insert(positions.end(), {{0.0f, 0.0f, 0.0f}, {0.1f, 0.0f, 0.0f}, {0.0f, 0.1f, 0.0f}});
      triangles.push_back({6, 7, 8});
    }
    return part(positions, triangles);
  };
  const auto render = [](const face::FaceModel& model, const Camera& camera) {
    FaceRenderer renderer(model);
    OffscreenTarget target(96, 96, 0);
    target.bind();
    renderer.draw(camera, {96, 96});
    return target.readImage();
  };
  const auto covered = [](const RgbaImage& image) {
    int count = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        count += std::memcmp(image.pixel(x, y), image.pixel(0, 0), 3) != 0;
    return count;
  };
  const Camera front{.eye = {0.0f, 0.0f, 6.0f}};
  for (const Camera& camera : {front, front.orbited(2.0f, 0.5f), front.orbited(-2.5f, -0.9f)}) {
    for (const bool inside_out : {false, true}) {
      const RgbaImage closed = render(octahedron(inside_out, false), camera);
      EXPECT_GT(covered(closed), 500) << inside_out;
      EXPECT_EQ(compareImages(closed, render(octahedron(inside_out, true), camera), 0).max_abs, 0)
          << inside_out;
    }
  }
  // Clockwise seen from the camera: a back face, drawn because the part is open.
  EXPECT_GT(covered(render(part({{-1, -1, 0}, {0, 1, 0}, {1, -1, 0}}, {{0, 1, 2}}), front)), 300);
}

TEST_F(RenderTest, PupilsFollowFaps29And30OnAProceduralEye) {
  const face::FaceModel model = mien::test::makeTestHead();
  FaceRenderer renderer(model);
  const std::size_t left = meshWithRole(model, face::PartRole::kLeftEye);
  const std::size_t right = meshWithRole(model, face::PartRole::kRightEye);
  // By hand: a procedural iris is 0.96 eyeball radii across, so IRISD = 0.96 / 1024 and the radius
  // grows by value * 0.48 / 1024 from 0.2.
  EXPECT_FLOAT_EQ(renderer.pupilRadius(left), 0.2f);
  renderer.setPupilDilation(400.0f, -200.0f);
  EXPECT_FLOAT_EQ(renderer.pupilRadius(left), 0.2f + 400.0f * 0.48f / 1024.0f);
  EXPECT_FLOAT_EQ(renderer.pupilRadius(right), 0.2f - 200.0f * 0.48f / 1024.0f);
  // Out of range: clamped to 10..95 % of the iris radius; not a number: neutral.
  renderer.setPupilDilation(1e6f, -1e6f);
  EXPECT_FLOAT_EQ(renderer.pupilRadius(left), 0.95f * 0.48f);
  EXPECT_FLOAT_EQ(renderer.pupilRadius(right), 0.1f * 0.48f);
  renderer.setPupilDilation(std::nanf(""), INFINITY);
  EXPECT_FLOAT_EQ(renderer.pupilRadius(left), 0.2f);
  EXPECT_FLOAT_EQ(renderer.pupilRadius(right), 0.2f);
  EXPECT_EQ(renderer.pupilRadius(0), 0.0f);  // the skin has no pupil

  const int size = 256;
  const Camera camera = frameFace(model, 1.0f);
  const glm::ivec2 left_at = project(camera, *model.fdpPosition({3, 5}), size);
  const glm::ivec2 right_at = project(camera, *model.fdpPosition({3, 6}), size);
  const RgbaImage neutral = drawWithPupils(model, renderer, 0, 0, size);
  const RgbaImage changed = drawWithPupils(model, renderer, 400, -200, size);
  const int left_rest = darkPixels(neutral, left_at, 8), right_rest = darkPixels(neutral, right_at, 8);
  ASSERT_GT(left_rest, 4);
  EXPECT_GT(darkPixels(changed, left_at, 8), 2 * left_rest);        // (0.39 / 0.2)^2 = 3.8 times the area
  EXPECT_LT(darkPixels(changed, right_at, 8), right_rest * 2 / 3);  // (0.11 / 0.2)^2 = 0.3 times
  EXPECT_EQ(compareImages(drawWithPupils(model, renderer, 0, 0, size), neutral, 0).max_abs, 0);
}

// The default head paints its pupils; dilation darkens (constriction re-paints in the iris colour)
// the ring between the painted and the new pupil, and a third of IRISD0 is the neutral diameter.
TEST_F(RenderTest, PaintedPupilsOfTheDefaultHeadDilate) {
  const face::FaceModel model = face::offline::makeProceduralHead();
  FaceRenderer renderer(model);
  const std::size_t left = meshWithRole(model, face::PartRole::kLeftEye);
  const float rest = renderer.pupilRadius(left);
  ASSERT_GT(rest, 0.0f);
  // 1024 / 3 IRISD widens the pupil by a third of the iris: twice the neutral diameter.
  renderer.setPupilDilation(1024.0f / 3.0f, 0.0f);
  EXPECT_NEAR(renderer.pupilRadius(left), 2.0f * rest, 1e-5f);

  const int size = 512;
  const Camera camera = frameFace(model, 1.0f);
  const glm::ivec2 left_at = project(camera, *model.fdpPosition({3, 5}), size);
  const glm::ivec2 right_at = project(camera, *model.fdpPosition({3, 6}), size);
  const RgbaImage neutral = drawWithPupils(model, renderer, 0, 0, size);
  const RgbaImage dilated = drawWithPupils(model, renderer, 300, -150, size);
  const int left_rest = darkPixels(neutral, left_at, 12), right_rest = darkPixels(neutral, right_at, 12);
  ASSERT_GT(left_rest, 4);
  EXPECT_GT(darkPixels(dilated, left_at, 12), left_rest * 3 / 2);
  EXPECT_LT(darkPixels(dilated, right_at, 12), right_rest * 3 / 4);
}

// The mouth bowl the renderer adds turns with the head: on a head turned by 0.5 rad with its mouth
// closed, no dark cavity shows through the cheeks (before, the unturned bowl drew a dark arc
// beside the jaw beyond about 25 degrees of yaw).
TEST_F(RenderTest, TheMouthBowlTurnsWithTheHead) {
  const face::FaceModel model = face::offline::makeProceduralHead();
  FaceRenderer renderer(model);
  face::FaceDeformer deformer(model, face::offline::buildInfluence(model));
  const int size = 512;
  const Camera camera = renderer.defaultCamera();
  const auto darkBesideTheMouth = [&](float yaw) {
    face::FapValues faps{};
    faps[49 - 1] = yaw;
    deformer.apply(faps);
    EXPECT_TRUE(uploadPose(renderer, deformer, faps));
    OffscreenTarget target(size, size, 0);
    target.bind();
    renderer.draw(camera, {size, size});
    const RgbaImage image = target.readImage();
    // Below the nose tip and above the chin, outside the lips' box (posed FDPs, a margin of 6 px).
    const glm::ivec2 nose = project(camera, deformer.featurePoint({9, 3}), size);
    const glm::ivec2 chin = project(camera, deformer.featurePoint({2, 1}), size);
    glm::ivec2 low(size), high(0);
    for (const face::FdpId id :
         {face::FdpId{8, 1}, face::FdpId{8, 2}, face::FdpId{8, 3}, face::FdpId{8, 4}}) {
      const glm::ivec2 at = project(camera, deformer.featurePoint(id), size);
      low = glm::min(low, at - 6);
      high = glm::max(high, at + 6);
    }
    int dark = 0;
    for (int y = nose.y; y < chin.y; ++y)
      for (int x = 0; x < size; ++x) {
        const bool lips = x >= low.x && x <= high.x && y >= low.y && y <= high.y;
        const glm::vec3 c = pixelAt(image, {x, y});
        dark += !lips && c.r + c.g + c.b < 120;
      }
    return dark;
  };
  EXPECT_EQ(darkBesideTheMouth(0), 0);
  EXPECT_EQ(darkBesideTheMouth(50000), 0);
  EXPECT_EQ(darkBesideTheMouth(-50000), 0);
}

TEST_F(RenderTest, FrameLoopAllocatesNothing) {
  const face::FaceModel model = mien::test::makeTestHead();
  FaceRenderer renderer(model);
  OffscreenTarget target(128, 128, 4);
  std::vector<std::uint8_t> pixels(target.byteSize());
  const auto frame = [&] {
    for (std::size_t m = 0; m < model.meshes.size(); ++m)
      renderer.upload(m, model.meshes[m].positions, model.meshes[m].normals);
    target.bind();
    renderer.draw(renderer.defaultCamera(), {128, 128});
    target.readRgba(pixels);
  };
  frame();  // the first frame compiles the shaders for llvmpipe
  frame();
  const std::size_t before = mien::test::allocationCount();
  for (int i = 0; i < 100; ++i) frame();
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
  const auto probe = std::make_unique<int>(1);  // the counter does count
  EXPECT_GT(mien::test::allocationCount(), before);
}

// Golden images of the stand-in head: neutral, jaw open, joy, a blink. Tolerances allow for another
// CPU or Mesa build (llvmpipe is bit-exact on one machine): mean |difference| under 1 level and
// fewer than 0.1% of the pixels (65 of 256 x 256) off by more than 32 levels. A blink changes about
// 1% of the pixels and the smile 0.4%, so the tolerance cannot hide a pose (GoldenSet checks it).
constexpr double kGoldenMeanTolerance = 1.0;
constexpr int kGoldenPixelThreshold = 32;
constexpr double kGoldenPixelFraction = 0.001;

struct GoldenCase {
  const char* name;
  mien::test::TestPose pose;
};

class Golden : public RenderTest, public ::testing::WithParamInterface<GoldenCase> {};

TEST_P(Golden, MatchesWithinTolerance) {
  const face::FaceModel model = mien::test::makeTestHead();
  const RgbaImage image = renderPose(model, GetParam().pose, 256);
  const auto golden = mien::test::testData(std::string("render/test_head_") + GetParam().name + ".png");
  writePng(outputDir() / (std::string("test_head_") + GetParam().name + ".png"), image);
  if (const char* update = std::getenv("MIEN_UPDATE_GOLDEN"); update && std::string(update) == "1") {
    std::filesystem::create_directories(golden.parent_path());
    writePng(golden, image);
    GTEST_SKIP() << "wrote " << golden;
  }
  const RgbaImage expected = readPng(golden);
  const ImageDiff diff = compareImages(image, expected, kGoldenPixelThreshold);
  if (diff.mean_abs >= kGoldenMeanTolerance || diff.fraction_over >= kGoldenPixelFraction)
    writePng(outputDir() / (std::string("diff_") + GetParam().name + ".png"),
             differenceImage(image, expected));
  EXPECT_LT(diff.mean_abs, kGoldenMeanTolerance) << GetParam().name;
  EXPECT_LT(diff.fraction_over, kGoldenPixelFraction) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(TestHead, Golden,
                         ::testing::Values(GoldenCase{"neutral", {}}, GoldenCase{"jaw_open", {.jaw = 1}},
                                           GoldenCase{"joy", {.smile = 1}},
                                           GoldenCase{"blink", {.blink = 1}}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

// The goldens differ from each other by far more than the tolerance, so a pose that stops
// moving the face fails the comparison.
TEST(GoldenSet, PosesAreDistinguishable) {
  const auto load = [](const char* name) {
    return readPng(mien::test::testData(std::string("render/test_head_") + name + ".png"));
  };
  const RgbaImage neutral = load("neutral");
  for (const char* name : {"jaw_open", "joy", "blink"}) {
    const ImageDiff diff = compareImages(neutral, load(name), kGoldenPixelThreshold);
    EXPECT_GT(diff.fraction_over, 3 * kGoldenPixelFraction) << name;
  }
}

// Golden frames of the default head: neutral, joy, surprise, speech with the jaw open
// and a blink, 512x512 with 4x MSAA, posed by the deformer, in tests/render/golden/. The same
// tolerances as the stand-in's. Regenerate them (after a change of the look or of the default
// head) with one command, docs/rendering.md:
//   MIEN_UPDATE_GOLDEN=1 ctest --test-dir build/ci -R '^render_test$'
struct DefaultHeadCase {
  const char* name;
  std::vector<std::pair<int, float>> faps;  // FAP number, value (FAPU)
};

class DefaultHeadGolden : public RenderTest, public ::testing::WithParamInterface<DefaultHeadCase> {
 protected:
  static void SetUpTestSuite() {
    RenderTest::SetUpTestSuite();
    model_ = new face::FaceModel(face::offline::loadFaceModel("default"));
    table_ = new face::InfluenceTable(face::offline::buildInfluence(*model_));
  }
  static void TearDownTestSuite() {
    delete table_;
    delete model_;
    RenderTest::TearDownTestSuite();
  }
  static face::FaceModel* model_;
  static face::InfluenceTable* table_;
};
face::FaceModel* DefaultHeadGolden::model_ = nullptr;
face::InfluenceTable* DefaultHeadGolden::table_ = nullptr;

constexpr int kGoldenFrameSize = 512;

std::filesystem::path goldenFrame(const std::string& name) {
  return std::filesystem::path(MIEN_GOLDEN_DIR) / ("default_head_" + name + ".png");
}

TEST_P(DefaultHeadGolden, MatchesWithinTolerance) {
  face::FaceDeformer deformer(*model_, *table_);
  face::FapValues values{};
  for (const auto& [number, value] : GetParam().faps) values[static_cast<std::size_t>(number - 1)] = value;
  deformer.apply(values);
  FaceRenderer renderer(*model_);
  ASSERT_TRUE(uploadPose(renderer, deformer, values));
  OffscreenTarget target(kGoldenFrameSize, kGoldenFrameSize, 4);
  target.bind();
  renderer.draw(renderer.defaultCamera(), {kGoldenFrameSize, kGoldenFrameSize});
  const RgbaImage image = target.readImage();
  const std::string file = std::string("default_head_") + GetParam().name + ".png";
  writePng(outputDir() / file, image);
  const auto golden = goldenFrame(GetParam().name);
  if (const char* update = std::getenv("MIEN_UPDATE_GOLDEN"); update && std::string(update) == "1") {
    std::filesystem::create_directories(golden.parent_path());
    writePng(golden, image);
    GTEST_SKIP() << "wrote " << golden;
  }
  const ImageDiff diff = compareImages(image, readPng(golden), kGoldenPixelThreshold);
  if (diff.mean_abs >= kGoldenMeanTolerance || diff.fraction_over >= kGoldenPixelFraction)
    writePng(outputDir() / ("diff_" + file), differenceImage(image, readPng(golden)));
  EXPECT_LT(diff.mean_abs, kGoldenMeanTolerance) << GetParam().name;
  EXPECT_LT(diff.fraction_over, kGoldenPixelFraction) << GetParam().name;
}

// The scissor around the mouth's opening (Look::scissor_mouth_interior) changes no pixel of any
// golden pose, from the default camera and from cameras turned up, down and to the sides, and it
// saves work: fewer fragments shaded (llvmpipe's pipeline statistics).
TEST_P(DefaultHeadGolden, MouthInteriorScissorChangesNoPixel) {
  face::FaceDeformer deformer(*model_, *table_);
  face::FapValues values{};
  for (const auto& [number, value] : GetParam().faps) values[static_cast<std::size_t>(number - 1)] = value;
  deformer.apply(values);
  FaceRenderer scissored(*model_);
  FaceRenderer unclipped(*model_, Look{.scissor_mouth_interior = false});
  ASSERT_TRUE(uploadPose(scissored, deformer, values));
  ASSERT_TRUE(uploadPose(unclipped, deformer, values));
  OffscreenTarget target(kGoldenFrameSize, kGoldenFrameSize, 4);
  GLuint query = 0;
  glGenQueries(1, &query);
  const auto render = [&](const FaceRenderer& renderer, const Camera& camera, GLuint64& fragments) {
    target.bind();
    glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, query);
    renderer.draw(camera, {kGoldenFrameSize, kGoldenFrameSize});
    glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &fragments);
    return target.readImage();
  };
  const Camera home = scissored.defaultCamera();
  for (const Camera& camera : {home, home.orbited(0.7f, 0.0f), home.orbited(-0.4f, 0.35f),
                               home.orbited(0.2f, -0.4f), home.zoomed(0.75f)}) {
    GLuint64 with = 0, without = 0;
    const RgbaImage clipped_image = render(scissored, camera, with);
    const RgbaImage unclipped_image = render(unclipped, camera, without);
    const ImageDiff diff = compareImages(clipped_image, unclipped_image, 0);
    EXPECT_EQ(diff.max_abs, 0) << GetParam().name << " from " << camera.eye.x << " " << camera.eye.y << " "
                               << camera.eye.z;
    EXPECT_LT(with, without) << GetParam().name;
  }
  glDeleteQueries(1, &query);
}

// Seen from behind, through a mask (the default head with the back half of its skin cut away), the
// mouth's inside shows outside the mouth's opening: the scissor is not used, and again no pixel
// changes.
TEST_F(DefaultHeadGolden, MouthInteriorScissorKeepsAMaskSeenFromBehind) {
  face::FaceModel mask = *model_;
  for (face::SubMesh& mesh : mask.meshes) {
    if (mesh.role != face::PartRole::kSkin) continue;
    float low = std::numeric_limits<float>::max(), high = std::numeric_limits<float>::lowest();
    for (const glm::vec3& p : mesh.positions) {
      low = std::min(low, p.z);
      high = std::max(high, p.z);
    }
    std::erase_if(mesh.triangles, [&](const glm::uvec3& t) {
      return mesh.positions[t.x].z + mesh.positions[t.y].z + mesh.positions[t.z].z < 1.5f * (low + high);
    });
  }
  FaceRenderer scissored(mask);
  FaceRenderer unclipped(mask, Look{.scissor_mouth_interior = false});
  OffscreenTarget target(kGoldenFrameSize, kGoldenFrameSize, 0);
  const Camera behind = scissored.defaultCamera().orbited(3.1f, 0.1f);
  const auto render = [&](const FaceRenderer& renderer) {
    target.bind();
    renderer.draw(behind, {kGoldenFrameSize, kGoldenFrameSize});
    return target.readImage();
  };
  const RgbaImage clipped_image = render(scissored);
  const RgbaImage unclipped_image = render(unclipped);
  EXPECT_EQ(compareImages(clipped_image, unclipped_image, 0).max_abs, 0);
}

// The buffers hold each part's vertices in the order llvmpipe shades them best (face_renderer.cpp's
// shadingOrder()): a frame runs the vertex shader about once per vertex, where the model's own
// order and triangle order cost 1.5 runs per vertex (llvmpipe's pipeline statistics). The bound
// counts every vertex of the model and of the mouth bowl, drawn or not.
TEST_F(DefaultHeadGolden, EachVertexIsShadedAboutOnce) {
  FaceRenderer renderer(*model_);
  OffscreenTarget target(kGoldenFrameSize, kGoldenFrameSize, 0);
  target.bind();
  renderer.draw(renderer.defaultCamera(), {kGoldenFrameSize, kGoldenFrameSize});  // compiles the shaders
  GLuint query = 0;
  glGenQueries(1, &query);
  glBeginQuery(GL_VERTEX_SHADER_INVOCATIONS_ARB, query);
  renderer.draw(renderer.defaultCamera(), {kGoldenFrameSize, kGoldenFrameSize});
  glEndQuery(GL_VERTEX_SHADER_INVOCATIONS_ARB);
  GLuint64 runs = 0;
  glGetQueryObjectui64v(query, GL_QUERY_RESULT, &runs);
  glDeleteQueries(1, &query);
  constexpr std::size_t kBowlVertices = 13 * 25;  // face_renderer.cpp's makeBowl(): 12 rings, 24 segments
  const std::size_t vertices = model_->vertexCount() + kBowlVertices;
  EXPECT_GT(runs, vertices / 2);
  EXPECT_LT(static_cast<double>(runs), 1.1 * static_cast<double>(vertices));
}

// Values in FAPU: open_jaw 3 moves the chin down by MNS units (1024 MNS = the mouth-nose distance);
// joy after EMFACS AU6+12 and surprise after AU1+2+5+26 (expressions_fap.csv gives signs only:
// magnitudes chosen to read clearly); speech is an open vowel, the jaw down and the upper lip up
// (FAP 4 lower_t_midlip, negative raises it), the corners stretched; close_t_*_eyelid 19, 20 lower
// the upper lids by IRISD units (1024 = the lid opening at the pupil).
INSTANTIATE_TEST_SUITE_P(
    DefaultHead, DefaultHeadGolden,
    ::testing::Values(DefaultHeadCase{"neutral", {}},
                      DefaultHeadCase{"joy",
                                      {{6, 150.0f},
                                       {7, 150.0f},
                                       {53, 150.0f},
                                       {54, 150.0f},
                                       {12, 250.0f},
                                       {13, 250.0f},
                                       {59, 250.0f},
                                       {60, 250.0f},
                                       {41, 300.0f},
                                       {42, 300.0f},
                                       {21, 200.0f},
                                       {22, 200.0f},
                                       {3, 150.0f}}},
                      DefaultHeadCase{"surprise",
                                      {{31, 250.0f},
                                       {32, 250.0f},
                                       {33, 300.0f},
                                       {34, 300.0f},
                                       {35, 250.0f},
                                       {36, 250.0f},
                                       {19, -250.0f},
                                       {20, -250.0f},
                                       {3, 500.0f}}},
                      DefaultHeadCase{"speech_jaw_open", {{3, 650.0f}, {4, -80.0f}, {6, 60.0f}, {7, 60.0f}}},
                      DefaultHeadCase{"blink", {{19, 1024.0f}, {20, 1024.0f}}}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(GoldenSet, DefaultHeadPosesAreDistinguishable) {
  const auto load = [](const char* name) { return readPng(goldenFrame(name)); };
  const RgbaImage neutral = load("neutral");
  for (const char* name : {"joy", "surprise", "speech_jaw_open", "blink"}) {
    const ImageDiff diff = compareImages(neutral, load(name), kGoldenPixelThreshold);
    EXPECT_GT(diff.fraction_over, 3 * kGoldenPixelFraction) << name;
  }
}

}  // namespace
