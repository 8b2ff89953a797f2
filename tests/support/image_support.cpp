#include "image_support.hpp"

#include <gtest/gtest.h>
#include <osgDB/ReadFile>

#include <algorithm>
#include <cstdlib>

namespace marssim::testing {

osg::ref_ptr<osg::Image> LoadPng(const std::string& path) {
  osg::ref_ptr<osg::Image> image = osgDB::readImageFile(path);
  EXPECT_TRUE(image.valid()) << "cannot read " << path;
  if (image.valid() && image->getPixelFormat() != GL_RGB) {
    // Screenshots and frames are RGB; anything else is converted channel by channel.
    osg::ref_ptr<osg::Image> rgb = new osg::Image;
    rgb->allocateImage(image->s(), image->t(), 1, GL_RGB, GL_UNSIGNED_BYTE);
    for (int y = 0; y < image->t(); ++y) {
      for (int x = 0; x < image->s(); ++x) {
        const osg::Vec4 c = image->getColor(x, y);
        unsigned char* d = rgb->data(x, y);
        for (int k = 0; k < 3; ++k) d[k] = static_cast<unsigned char>(std::lround(c[k] * 255.0f));
      }
    }
    return rgb;
  }
  return image;
}

Pixel PixelAt(const osg::Image& image, int x, int y) {
  const unsigned char* d = image.data(x, y);
  return {d[0], d[1], d[2]};
}

int CountPixels(const osg::Image& image, const PixelTest& test) {
  int n = 0;
  for (int y = 0; y < image.t(); ++y) {
    for (int x = 0; x < image.s(); ++x) n += test(PixelAt(image, x, y)) ? 1 : 0;
  }
  return n;
}

osg::ref_ptr<osg::Image> DiffMask(const osg::Image& a, const osg::Image& b, int tolerance) {
  EXPECT_EQ(a.s(), b.s());
  EXPECT_EQ(a.t(), b.t());
  osg::ref_ptr<osg::Image> m = new osg::Image;
  m->allocateImage(a.s(), a.t(), 1, GL_RGB, GL_UNSIGNED_BYTE);
  for (int y = 0; y < a.t(); ++y) {
    for (int x = 0; x < a.s(); ++x) {
      const Pixel p = PixelAt(a, x, y), q = PixelAt(b, x, y);
      const bool differs = std::abs(p.r - q.r) > tolerance || std::abs(p.g - q.g) > tolerance ||
                           std::abs(p.b - q.b) > tolerance;
      std::fill_n(m->data(x, y), 3, differs ? 255 : 0);
    }
  }
  return m;
}

osg::ref_ptr<osg::Image> Dilate(const osg::Image& mask, int radius) {
  osg::ref_ptr<osg::Image> m = new osg::Image;
  m->allocateImage(mask.s(), mask.t(), 1, GL_RGB, GL_UNSIGNED_BYTE);
  for (int y = 0; y < mask.t(); ++y) {
    for (int x = 0; x < mask.s(); ++x) {
      bool set = false;
      for (int dy = -radius; dy <= radius && !set; ++dy) {
        for (int dx = -radius; dx <= radius && !set; ++dx) {
          const int u = x + dx, v = y + dy;
          set = u >= 0 && v >= 0 && u < mask.s() && v < mask.t() && mask.data(u, v)[0] > 0;
        }
      }
      std::fill_n(m->data(x, y), 3, set ? 255 : 0);
    }
  }
  return m;
}

int CountSet(const osg::Image& mask) {
  return CountPixels(mask, [](const Pixel& p) { return p.r > 0; });
}

double ShareInside(const osg::Image& mask, const osg::Image& within) {
  int set = 0, inside = 0;
  for (int y = 0; y < mask.t(); ++y) {
    for (int x = 0; x < mask.s(); ++x) {
      if (mask.data(x, y)[0] == 0) continue;
      ++set;
      inside += within.data(x, y)[0] > 0 ? 1 : 0;
    }
  }
  return set == 0 ? 1.0 : static_cast<double>(inside) / set;
}

bool IsBackground(const Pixel& p) { return p.r == 15 && p.g == 15 && p.b == 23; }
bool IsRed(const Pixel& p) { return p.r > 180 && p.g < 90 && p.b < 90; }
bool IsBlue(const Pixel& p) { return p.b > 180 && p.r < 90 && p.g < 90; }

}  // namespace marssim::testing
