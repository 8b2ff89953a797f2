// marssim-view: the interactive window. `marssim view SCENE` runs this program
// (it needs GLX, while marssim itself draws through OSMesa; see app/CMakeLists.txt).
// Keys: space play/pause, n step, + and - speed, f follow the next vehicle,
// 1–8 toggle the layers (terrain, meshes, vehicles, beams, clouds, octomap,
// trajectories, hud), p screenshot, Esc quit. The mouse orbits, pans and zooms.
#include <CLI/CLI.hpp>
#include <osgDB/WriteFile>
#include <osgGA/OrbitManipulator>
#include <osgViewer/Viewer>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/app/simulation_scene.hpp"
#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/render/frame_spec.hpp"

namespace {

using namespace marssim;

struct ViewOptions {
  std::string scene;
  std::string camera = "orbit";
  std::string layers;
  std::string size = "1280x720";
  std::string screenshot_dir = ".";
  double speed = 1.0;
  bool paused = false;
  std::optional<std::uint64_t> seed;
};

/// Play state the keys change; read by the main loop.
struct Controls {
  bool playing = true;
  bool step = false;
  double speed = 1.0;
  int follow = -1;  // vehicle index, -1: free camera
  bool screenshot = false;
  render::LayerSet layers = render::LayerSet::All();
  bool layers_changed = true;
};

constexpr double kStepS = 0.1;  // sim seconds per 'n'

class KeyHandler : public osgGA::GUIEventHandler {
 public:
  KeyHandler(Controls* c, int vehicles) : c_(c), vehicles_(vehicles) {}
  bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override {
    if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN) return false;
    const int key = ea.getKey();
    if (key == ' ') {
      c_->playing = !c_->playing;
    } else if (key == 'n') {
      c_->playing = false;
      c_->step = true;
    } else if (key == '+' || key == '=') {
      c_->speed = std::min(c_->speed * 2.0, 1024.0);
    } else if (key == '-') {
      c_->speed = std::max(c_->speed / 2.0, 1.0 / 64.0);
    } else if (key == 'f') {
      c_->follow = c_->follow + 1 < vehicles_ ? c_->follow + 1 : -1;
    } else if (key == 'p') {
      c_->screenshot = true;
    } else if (key >= '1' && key < '1' + static_cast<int>(render::kLayerCount)) {
      c_->layers.toggle(static_cast<render::Layer>(key - '1'));
      c_->layers_changed = true;
    } else {
      return false;
    }
    return true;
  }

 private:
  Controls* c_;
  int vehicles_;
};

/// Reads the window's pixels after the frame is drawn, for 'p'.
struct Screenshot : osg::Camera::DrawCallback {
  mutable bool armed = false;
  mutable std::string path;
  void operator()(osg::RenderInfo& info) const override {
    if (!armed) return;
    armed = false;
    const osg::Viewport* vp = info.getCurrentCamera()->getViewport();
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->readPixels(static_cast<int>(vp->x()), static_cast<int>(vp->y()), static_cast<int>(vp->width()),
                      static_cast<int>(vp->height()), GL_RGB, GL_UNSIGNED_BYTE);
    if (osgDB::writeImageFile(*image, path)) {
      std::cout << "screenshot " << path << std::endl;
    } else {
      std::cerr << "marssim: error: " << path << ": cannot write the screenshot\n";
    }
  }
};

osg::Vec3d Osg(const Eigen::Vector3d& v) { return osg::Vec3d(v.x(), v.y(), v.z()); }

std::string ControlsText(const Controls& c, const app::World& w) {
  char text[200];
  std::snprintf(text, sizeof text, "\n%s   speed %gx   camera %s   [space n + - f 1-8 p Esc]",
                c.playing ? "playing" : "paused", c.speed,
                c.follow < 0 ? "free" : ("follow " + w.vehicles[static_cast<std::size_t>(c.follow)].name).c_str());
  return text;
}

/// Sim seconds simulated per wall second, over the last wall second.
class RateMeter {
 public:
  void Add(double sim_s, double wall_s) {
    sim_s_ += sim_s;
    wall_s_ += wall_s;
    if (wall_s_ < 1.0) return;
    rate_ = sim_s_ / wall_s_;
    sim_s_ = wall_s_ = 0.0;
  }
  double rate() const { return rate_; }

 private:
  double rate_ = 0.0, sim_s_ = 0.0, wall_s_ = 0.0;
};

/// The window on `display`, titled "marssim: <scene>" so that scripts find it (xdotool search --name).
void OpenWindow(osgViewer::Viewer& viewer, const std::string& title, const char* display, int width, int height) {
  osg::setNotifyLevel(osg::FATAL);  // OSG's own lines about a failed window; ours below says it once
  viewer.setUpViewInWindow(40, 40, width, height);
  viewer.setThreadingModel(osgViewer::Viewer::SingleThreaded);
  viewer.setLightingMode(osg::View::NO_LIGHT);  // the scene graph carries its own sun
  viewer.getCamera()->setClearColor(osg::Vec4(0.06f, 0.06f, 0.09f, 1.0f));
  viewer.realize();
  osg::setNotifyLevel(osg::WARN);
  if (!viewer.isRealized()) throw std::runtime_error(std::string("cannot open a window on display '") + display + "'");
  osgViewer::Viewer::Windows windows;
  viewer.getWindows(windows);
  for (auto* w : windows) w->setWindowName(title);
}

int View(const ViewOptions& o) {
  int width = 0, height = 0;
  render::ParseFrameSize(o.size, &width, &height);
  const render::CameraSpec camera = render::CameraSpec::Parse(o.camera);
  Controls controls;
  if (!o.layers.empty()) controls.layers = render::LayerSet::Parse(o.layers);
  controls.playing = !o.paused;
  controls.speed = o.speed;
  std::error_code ec;
  std::filesystem::create_directories(o.screenshot_dir, ec);
  if (ec) throw core::InputError(o.screenshot_dir + ": cannot create the screenshot folder (" + ec.message() + ")");
  app::SceneConfig config = app::LoadScene(o.scene);
  if (o.seed) config.seed = *o.seed;
  for (const std::string& w : app::SceneWarnings(config)) std::cerr << "marssim: warning: " << w << "\n";
  // Input problems first, then the display, then the costly world.
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw std::runtime_error("no display: DISPLAY is not set (start an X server or Xvfb; 'marssim render' needs none)");
  }
  const app::World world = app::BuildWorld(config);
  app::SimulationScene scene(world);
  const render::CameraContext context = scene.Context(camera);
  for (std::size_t v = 0; v < world.vehicles.size(); ++v) {
    if (camera.mode == render::CameraSpec::Mode::kFollow && world.vehicles[v].name == camera.vehicle) {
      controls.follow = static_cast<int>(v);
    }
  }
  app::Simulation sim(world, "", false);

  osgViewer::Viewer viewer;
  OpenWindow(viewer, "marssim: " + config.name, display, width, height);
  viewer.setSceneData(scene.graph().root());
  viewer.addEventHandler(new KeyHandler(&controls, static_cast<int>(world.vehicles.size())));
  osg::ref_ptr<osgGA::OrbitManipulator> orbit = new osgGA::OrbitManipulator;
  const render::View home = render::ViewAt(camera, context, 0.0, static_cast<double>(width) / height);
  orbit->setHomePosition(Osg(home.eye_W), Osg(home.target_W), Osg(home.up_W));
  viewer.setCameraManipulator(orbit);
  osg::ref_ptr<Screenshot> screenshot = new Screenshot;
  viewer.getCamera()->setFinalDrawCallback(screenshot);

  double target_s = 0.0;
  int shots = 0;
  RateMeter rate;
  auto last = std::chrono::steady_clock::now();
  while (!viewer.done()) {
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    target_s = std::min(config.duration_s, target_s + (controls.playing ? dt * controls.speed : 0.0) +
                                               (controls.step ? kStepS : 0.0));
    controls.step = false;
    if (target_s >= config.duration_s) controls.playing = false;
    const double before_s = core::ToSeconds(sim.time());
    sim.AdvanceTo(core::FromSeconds(target_s));
    rate.Add(core::ToSeconds(sim.time()) - before_s, dt);
    if (controls.layers_changed) scene.graph().SetLayers(controls.layers);
    controls.layers_changed = false;
    scene.Update(sim, 1.0);
    scene.graph().SetHud(scene.HudText(sim, rate.rate()) + ControlsText(controls, world), width, height);
    if (controls.follow >= 0) {
      orbit->setCenter(Osg(scene.vehicle_pose_W(static_cast<std::size_t>(controls.follow)).translation()));
    }
    if (controls.screenshot) {
      char name[64];
      std::snprintf(name, sizeof name, "view_%03d.png", shots++);
      screenshot->path = (std::filesystem::path(o.screenshot_dir) / name).string();
      screenshot->armed = true;
      controls.screenshot = false;
    }
    viewer.frame(core::ToSeconds(sim.time()));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"marssim view: watch and steer a scene in a window (keys: space n + - f 1-8 p Esc)"};
  ViewOptions o;
  app.add_option("scene", o.scene, "Scene file (docs/scene-format.md)")->required();
  app.add_option("--camera", o.camera, "orbit, top, side, follow:VEHICLE or E,N,U:E,N,U (eye:target, map metres)");
  app.add_option("--layers", o.layers, "Layers shown at start (default all): terrain,meshes,vehicles,beams,clouds,octomap,trajectories,hud");
  app.add_option("--size", o.size, "Window size WxH in pixels");
  app.add_option("--speed", o.speed, "Sim seconds per wall second at start")->check(CLI::Range(1.0 / 64.0, 1024.0));
  app.add_flag("--paused", o.paused, "Start paused (space plays)");
  app.add_option("--screenshot-dir", o.screenshot_dir, "Folder for 'p' screenshots (view_NNN.png)");
  app.add_option("--seed", o.seed, "Override the scene's seed");
  try {
    app.parse(argc, argv);
    return View(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const core::InputError& e) {
    std::cerr << "marssim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "marssim: error: " << e.what() << "\n";
    return 1;
  }
}
