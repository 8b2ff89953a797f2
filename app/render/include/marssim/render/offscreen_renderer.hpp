#pragma once
#include <osg/Image>
#include <osg/Node>
#include <osg/ref_ptr>

#include <memory>
#include <string>

#include "marssim/render/camera.hpp"

namespace marssim::render {

/// Draws scene graphs into memory with Mesa's software rasteriser (OSMesa,
/// llvmpipe): no display, no GPU. OSG is embedded in the OSMesa context with
/// osgViewer's setUpViewerAsEmbeddedInWindow. The executable must link OSMesa
/// ahead of libGL so that OSG's GL calls reach it (see app/CMakeLists.txt).
class OffscreenRenderer {
 public:
  /// A std::runtime_error when OSMesa cannot make a context of this size.
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;
  int height() const;
  /// One frame of `scene` from `view`: RGB pixels, OSG's bottom-up row order.
  osg::ref_ptr<osg::Image> Render(osg::Node* scene, const View& view);
  /// The GL renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes a PNG; an InputError naming the path when it cannot.
void WritePng(const osg::Image& image, const std::string& path);

}  // namespace marssim::render
