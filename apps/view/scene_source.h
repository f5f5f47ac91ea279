#pragma once
// What the window asks of whatever it shows: the current scene, the keys and sliders that change it, and a clock
// for playback. A static scene, a sequence and the shape-space explorer are the three sources.

#include "scene.h"
#include "view_state.h"

#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {
namespace view {

/** \brief A slider of the window: title, range and current value. */
struct SliderSpec
{
  std::string title;
  double minimum = 0.0;
  double maximum = 1.0;
  double value = 0.0;
};

/** \brief A scene that may change with keys, sliders and time. */
class SceneSource
{
public:
  virtual ~SceneSource () = default;

  /** \brief The scene to draw now. */
  virtual const Scene& scene () const = 0;

  /** \brief The source's keys, for the help overlay. */
  virtual std::vector<KeyBinding> keyBindings () const { return {}; }

  /** \brief Handles a key the viewer did not take; true when the scene changed. */
  virtual bool handleKey (const std::string& /*keysym*/) { return false; }

  /** \brief Whether the source plays by itself (the window then calls advance() every frameIntervalMs()). */
  virtual bool playing () const { return false; }
  virtual int frameIntervalMs () const { return 40; }
  /** \brief One step of playback; true when the scene changed. */
  virtual bool advance () { return false; }
  /** \brief Stops playback (after an error). */
  virtual void pause () {}

  /** \brief The sliders to show, with their current values. */
  virtual std::vector<SliderSpec> sliders () const { return {}; }
  /** \brief A slider moved; true when the scene changed. */
  virtual bool setSlider (std::size_t /*index*/, double /*value*/) { return false; }
};

/** \brief A scene that never changes (scan and fit). */
class StaticSceneSource : public SceneSource
{
public:
  explicit StaticSceneSource (Scene scene) : scene_ (std::move (scene)) {}
  const Scene& scene () const override { return scene_; }

private:
  Scene scene_;
};

/** \brief Feeds \a keys to \a state, then to \a source, as the window would (without one): the way --keys
  * prepares a screenshot. Returns the last action other than None that the viewer asked for. */
ViewAction
applyKeys (const std::vector<std::string>& keys, ViewState& state, SceneSource& source);

} // namespace view
} // namespace mlwave
} // namespace pcl
