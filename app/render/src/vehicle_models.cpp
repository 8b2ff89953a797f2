#include "marssim/render/vehicle_models.hpp"

#include <osg/Geode>
#include <osg/ShapeDrawable>

namespace marssim::render {
namespace {

const osg::Quat kAlongX(osg::PI_2, osg::Vec3(0, 1, 0));  // a cylinder's axis z turned onto x
const osg::Quat kAlongY(osg::PI_2, osg::Vec3(1, 0, 0));

void Add(osg::Geode& g, osg::Shape* shape, const osg::Vec4& colour) {
  osg::ref_ptr<osg::ShapeDrawable> d = new osg::ShapeDrawable(shape);
  d->setColor(colour);
  g.addDrawable(d);
}

osg::Box* Box(const osg::Vec3& centre, const osg::Vec3& size, const osg::Quat& q = osg::Quat()) {
  auto* b = new osg::Box(centre, size.x(), size.y(), size.z());
  b->setRotation(q);
  return b;
}

osg::Cylinder* Cylinder(const osg::Vec3& centre, float radius, float length, const osg::Quat& q) {
  auto* c = new osg::Cylinder(centre, radius, length);
  c->setRotation(q);
  return c;
}

}  // namespace

osg::ref_ptr<osg::Node> MakeRoverModel() {
  osg::ref_ptr<osg::Geode> g = new osg::Geode;
  const osg::Vec4 body(0.75f, 0.12f, 0.10f, 1), dark(0.12f, 0.12f, 0.12f, 1), metal(0.6f, 0.6f, 0.62f, 1);
  Add(*g, Box(osg::Vec3(0, 0, 0), osg::Vec3(0.64f, 0.40f, 0.18f)), body);
  // Side pods over the tracks' width, as on the Jaguar.
  for (const float y : {0.23f, -0.23f}) Add(*g, Box(osg::Vec3(0, y, 0.02f), osg::Vec3(0.50f, 0.06f, 0.10f)), metal);
  for (const float x : {0.28f, -0.28f}) {
    for (const float y : {0.26f, -0.26f}) {
      Add(*g, Cylinder(osg::Vec3(x, y + (y > 0 ? 0.04f : -0.04f), -0.045f), 0.135f, 0.09f, kAlongY), dark);
    }
  }
  // Turret base on the deck (the scanner itself is drawn at the laser's pose).
  Add(*g, Cylinder(osg::Vec3(0.05f, 0, 0.13f), 0.07f, 0.08f, osg::Quat()), metal);
  return g;
}

osg::ref_ptr<osg::Node> MakeQuadrotorModel() {
  osg::ref_ptr<osg::Geode> g = new osg::Geode;
  const osg::Vec4 frame(0.15f, 0.15f, 0.18f, 1), rotor(0.15f, 0.35f, 0.95f, 1), hub(0.8f, 0.8f, 0.8f, 1);
  Add(*g, Box(osg::Vec3(0, 0, 0), osg::Vec3(0.16f, 0.16f, 0.07f)), hub);
  const float arm = 0.24f;
  Add(*g, Box(osg::Vec3(0, 0, 0.01f), osg::Vec3(2 * arm, 0.025f, 0.02f)), frame);
  Add(*g, Box(osg::Vec3(0, 0, 0.01f), osg::Vec3(0.025f, 2 * arm, 0.02f)), frame);
  for (const osg::Vec3& c : {osg::Vec3(arm, 0, 0.035f), osg::Vec3(-arm, 0, 0.035f), osg::Vec3(0, arm, 0.035f),
                             osg::Vec3(0, -arm, 0.035f)}) {
    Add(*g, Cylinder(c, 0.127f, 0.008f, osg::Quat()), rotor);
    Add(*g, Cylinder(c - osg::Vec3(0, 0, 0.015f), 0.018f, 0.03f, osg::Quat()), frame);
  }
  // Landing legs.
  for (const float s : {0.1f, -0.1f}) Add(*g, Box(osg::Vec3(0, s, -0.08f), osg::Vec3(0.22f, 0.012f, 0.012f)), frame);
  return g;
}

osg::ref_ptr<osg::Node> MakeScannerModel() {
  osg::ref_ptr<osg::Geode> g = new osg::Geode;
  const osg::Vec4 black(0.08f, 0.08f, 0.08f, 1), orange(1.0f, 0.55f, 0.05f, 1);
  Add(*g, Box(osg::Vec3(0, 0, -0.03f), osg::Vec3(0.06f, 0.06f, 0.06f)), black);
  Add(*g, Cylinder(osg::Vec3(0, 0, 0.005f), 0.021f, 0.027f, osg::Quat()), orange);
  Add(*g, Cylinder(osg::Vec3(0.06f, 0, 0.005f), 0.006f, 0.06f, kAlongX), orange);
  return g;
}

}  // namespace marssim::render
