#pragma once
#include <osg/Image>
#include <osg/ref_ptr>

#include <functional>
#include <string>

namespace marssim::testing {

struct Pixel {
  int r, g, b;
};
using PixelTest = std::function<bool(const Pixel&)>;

/// A PNG as RGB; fails the test (and returns null) when it cannot be read.
osg::ref_ptr<osg::Image> LoadPng(const std::string& path);
Pixel PixelAt(const osg::Image& image, int x, int y);
int CountPixels(const osg::Image& image, const PixelTest& test);
/// Pixels that differ between a and b by more than `tolerance` in any channel.
osg::ref_ptr<osg::Image> DiffMask(const osg::Image& a, const osg::Image& b, int tolerance = 0);
/// Set pixels (any channel > 0) of a mask grown by `radius` pixels.
osg::ref_ptr<osg::Image> Dilate(const osg::Image& mask, int radius);
/// Set pixels of `mask` and the share of them that are set in `within`.
int CountSet(const osg::Image& mask);
double ShareInside(const osg::Image& mask, const osg::Image& within);

/// The renderer's clear colour (OffscreenRenderer), the frame's empty sky.
bool IsBackground(const Pixel& p);
bool IsRed(const Pixel& p);   // the UGV cloud
bool IsBlue(const Pixel& p);  // the UAV cloud

}  // namespace marssim::testing
