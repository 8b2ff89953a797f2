#pragma once
#include <osg/Node>
#include <osg/ref_ptr>

namespace marssim::render {

/// Recognisable models at true size, in the body's forward-left-up axes with
/// the body origin at the chassis centre. Sizes are the presets' (vehicles/ugv.hpp,
/// vehicles/quadrotor.hpp): the Jaguar-class rover's 0.64 × 0.52 × 0.18 m chassis
/// on 0.135 m wheels, the quadrotor's four 0.127 m rotors on a plus-shaped frame.
osg::ref_ptr<osg::Node> MakeRoverModel();
osg::ref_ptr<osg::Node> MakeQuadrotorModel();
/// The Hokuyo UTM-30LX head (60 × 60 × 87 mm, datasheet) in the laser frame
/// (x the scan's 0° direction, scan plane x-y), with a pointer along x so a
/// turning turret can be seen turning.
osg::ref_ptr<osg::Node> MakeScannerModel();

}  // namespace marssim::render
