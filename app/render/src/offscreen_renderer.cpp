#include "marssim/render/offscreen_renderer.hpp"

#include <GL/osmesa.h>
#include <osgDB/WriteFile>
#include <osgViewer/Viewer>

#include <stdexcept>
#include <vector>

#include "marssim/core/error.hpp"

namespace marssim::render {

struct OffscreenRenderer::Impl {
  int width, height;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, written by Mesa, bottom row first
  osg::ref_ptr<osgViewer::Viewer> viewer;
};

OffscreenRenderer::OffscreenRenderer(int width, int height) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (m.context == nullptr) throw std::runtime_error("OSMesa: cannot create a context");
  m.buffer.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  if (!OSMesaMakeCurrent(m.context, m.buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(m.context);
    throw std::runtime_error("OSMesa: cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                             " context current");
  }
  m.viewer = new osgViewer::Viewer;
  m.viewer->setUpViewerAsEmbeddedInWindow(0, 0, width, height);
  m.viewer->setThreadingModel(osgViewer::Viewer::SingleThreaded);
  m.viewer->setLightingMode(osg::View::NO_LIGHT);  // the scene graph carries its own sun
  m.viewer->getCamera()->setClearColor(osg::Vec4(0.06f, 0.06f, 0.09f, 1.0f));
  m.viewer->getCamera()->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
}

OffscreenRenderer::~OffscreenRenderer() {
  OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width, impl_->height);
  impl_->viewer = nullptr;  // releases GL objects while the context is still current
  OSMesaDestroyContext(impl_->context);
}

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }

osg::ref_ptr<osg::Image> OffscreenRenderer::Render(osg::Node* scene, const View& view) {
  Impl& m = *impl_;
  OSMesaMakeCurrent(m.context, m.buffer.data(), GL_UNSIGNED_BYTE, m.width, m.height);  // another renderer may have drawn since
  if (m.viewer->getSceneData() != scene) m.viewer->setSceneData(scene);
  osg::Camera* camera = m.viewer->getCamera();
  camera->setProjectionMatrixAsPerspective(view.vertical_fov_deg, static_cast<double>(m.width) / m.height,
                                           view.near_m, view.far_m);
  camera->setViewMatrixAsLookAt(osg::Vec3d(view.eye_W.x(), view.eye_W.y(), view.eye_W.z()),
                                osg::Vec3d(view.target_W.x(), view.target_W.y(), view.target_W.z()),
                                osg::Vec3d(view.up_W.x(), view.up_W.y(), view.up_W.z()));
  m.viewer->frame();
  glFinish();
  osg::ref_ptr<osg::Image> image = new osg::Image;
  image->allocateImage(m.width, m.height, 1, GL_RGB, GL_UNSIGNED_BYTE);
  unsigned char* out = image->data();
  for (std::size_t k = 0; k < static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height); ++k) {
    for (int c = 0; c < 3; ++c) out[3 * k + c] = m.buffer[4 * k + c];
  }
  return image;
}

std::string OffscreenRenderer::gl_renderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown";
}

void WritePng(const osg::Image& image, const std::string& path) {
  if (!osgDB::writeImageFile(image, path)) {
    throw core::InputError(path + ": cannot write the PNG (is the folder writable? is the osgdb_png plugin installed?)");
  }
}

}  // namespace marssim::render
