#pragma once
// How the viewer shows a scene (camera, shading, visible layers, colour range) and the keys that change it, in
// plain types: the key handling is the same for the window, for --keys and for the tests.

#include "scene.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {
namespace view {

/** \brief Where the camera looks from. The face looks along +z towards the viewer, y up, x to the face's left. */
enum class CameraView
{
  Front,  ///< from +z
  Left,   ///< from +x: the face's left side
  Right   ///< from -x: the face's right side
};

enum class Shading { Smooth, Flat, Wireframe };

/** \brief "front", "left" or "right"; throws InvalidInputError otherwise. */
CameraView
parseCameraView (const std::string& name);
std::string
toString (CameraView view);
std::string
toString (Shading shading);

/** \brief A perspective camera: position, focal point, up direction and vertical view angle. */
struct CameraPose
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero ();
  Eigen::Vector3d focal_point = Eigen::Vector3d::Zero ();
  Eigen::Vector3d view_up = Eigen::Vector3d::UnitY ();
  double view_angle_deg = 30.0;
};

/** \brief The camera looking at the centre of \a bounds from \a view, far enough that the sphere around the box
  * fills the narrower of the vertical and horizontal view angles of an image \a aspect (width / height) wide;
  * \a azimuth_deg turns it about the vertical (y) axis through the centre, positive towards the face's left (+x). */
CameraPose
cameraPose (const Bounds& bounds, CameraView view, double aspect, double view_angle_deg = 30.0, double azimuth_deg = 0.0);

/** \brief The azimuths (degrees) of a turntable strip of \a views pictures: evenly from the face's right (-90) to its
  * left (+90), the front (0) among them for an odd count; one view is the front. Throws InvalidInputError outside
  * 1 .. kMaxTurntableViews. */
constexpr int kMaxTurntableViews = 36;
std::vector<double>
turntableAzimuths (int views);

/** \brief The viewer's settings: everything that changes how a scene looks but not what it holds. */
struct ViewState
{
  int width = 1024;
  int height = 768;
  CameraView camera = CameraView::Front;
  Shading shading = Shading::Smooth;
  bool side_by_side = false;  ///< scan on the left, fit on the right, one camera
  bool show_scan = true;
  bool show_fit = true;
  bool show_landmarks = true;
  bool show_scalar_bar = true;
  bool show_caption = true;
  bool show_histogram = true;  ///< the distance histogram under the caption's figures (shown with the caption)
  bool show_help = false;
  /** The scan half transparent where it overlays a fit; off by default: the scan opaque in its own grey, drawn
    * under the fit (which wins where the two coincide), so that the colours stay clean. */
  bool translucent_scan = false;
  double range_min = 0.0;  ///< mm at the blue end of the colour map
  double range_max = 5.0;  ///< mm at the red end
  double azimuth_deg = 0.0;  ///< the camera turned about the vertical axis from \a camera (turntable pictures)
  std::string status;      ///< a transient line at the bottom left ("saved mlw_view_001.png")

  /** \brief Throws InvalidInputError for a size outside [16, 8192] or a range that is not 0 <= min < max. */
  void validate () const;
};

/** \brief What a key asks of the window beyond the state change. */
enum class ViewAction { None, Redraw, ResetCamera, Screenshot, Quit };

/** \brief A line of the help overlay. */
struct KeyBinding
{
  std::string keys;
  std::string action;
};

/** \brief Applies a viewer key (an X keysym as VTK reports it: "h", "plus", "Escape", ...) to \a state. None:
  * the key is not the viewer's (a scene source may take it). */
ViewAction
applyViewKey (ViewState& state, const std::string& keysym);

/** \brief The viewer's own keys, for the help overlay and the README. */
const std::vector<KeyBinding>&
viewKeyBindings ();

/** \brief The help overlay: the viewer's keys, then \a extra (the scene source's). */
std::string
helpText (const std::vector<KeyBinding>& extra);

/** \brief A key sequence as given on the command line: keysyms separated by commas ("h,Right,Right,p"). */
std::vector<std::string>
splitKeys (const std::string& keys);

} // namespace view
} // namespace mlwave
} // namespace pcl
