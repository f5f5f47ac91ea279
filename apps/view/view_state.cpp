#include "view_state.h"

#include "scene_source.h"

#include <pcl/mlwave/common/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace pcl {
namespace mlwave {
namespace view {

namespace {

constexpr double kRangeStep = 1.25;
constexpr double kMinimumSpan = 0.01;

std::string
rangeStatus (const ViewState& state)
{
  char text[64];
  std::snprintf (text, sizeof (text), "colour range %.2f - %.2f mm", state.range_min, state.range_max);
  return text;
}

} // namespace

CameraView
parseCameraView (const std::string& name)
{
  if (name == "front")
    return CameraView::Front;
  if (name == "left")
    return CameraView::Left;
  if (name == "right")
    return CameraView::Right;
  throw InvalidInputError ("unknown camera '" + name + "' (front, left or right)");
}

std::string
toString (CameraView view)
{
  switch (view) {
    case CameraView::Front: return "front";
    case CameraView::Left: return "left";
    case CameraView::Right: return "right";
  }
  return "front";
}

std::string
toString (Shading shading)
{
  switch (shading) {
    case Shading::Smooth: return "smooth";
    case Shading::Flat: return "flat";
    case Shading::Wireframe: return "wireframe";
  }
  return "smooth";
}

CameraPose
cameraPose (const Bounds& bounds, CameraView view, double aspect, double view_angle_deg, double azimuth_deg)
{
  CameraPose pose;
  pose.view_angle_deg = view_angle_deg;
  pose.view_up = Eigen::Vector3d::UnitY ();
  if (bounds.empty ()) {
    pose.position = Eigen::Vector3d (0.0, 0.0, 1.0);
    return pose;
  }
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ ();
  if (view == CameraView::Left)
    direction = Eigen::Vector3d::UnitX ();
  else if (view == CameraView::Right)
    direction = -Eigen::Vector3d::UnitX ();
  const double azimuth = azimuth_deg * M_PI / 180.0;
  direction = Eigen::Vector3d (std::cos (azimuth) * direction.x () + std::sin (azimuth) * direction.z (), direction.y (),
                               -std::sin (azimuth) * direction.x () + std::cos (azimuth) * direction.z ());
  // The horizontal half angle of a perspective camera is atan (aspect * tan (vertical half angle)).
  const double half_vertical = 0.5 * view_angle_deg * M_PI / 180.0;
  const double half_horizontal = std::atan (std::max (aspect, 1e-3) * std::tan (half_vertical));
  const double half_angle = std::min (half_vertical, half_horizontal);
  const double radius = std::max (bounds.radius (), 1e-3);
  pose.focal_point = bounds.centre ();
  pose.position = pose.focal_point + direction * (radius / std::sin (half_angle));
  return pose;
}

std::vector<double>
turntableAzimuths (int views)
{
  if (views < 1 || views > kMaxTurntableViews)
    throw InvalidInputError ("--turntable " + std::to_string (views) + ": between 1 and " +
                             std::to_string (kMaxTurntableViews) + " views");
  if (views == 1)
    return {0.0};
  std::vector<double> azimuths;
  for (int k = 0; k < views; ++k)
    azimuths.push_back (-90.0 + 180.0 * k / (views - 1));
  return azimuths;
}

void
ViewState::validate () const
{
  if (width < 16 || width > 8192 || height < 16 || height > 8192)
    throw InvalidInputError ("image size " + std::to_string (width) + " x " + std::to_string (height) +
                             " is outside 16 .. 8192 pixels");
  if (!std::isfinite (range_min) || !std::isfinite (range_max) || range_min < 0.0 || !(range_min < range_max))
    throw InvalidInputError ("colour range must be 0 <= MIN < MAX (mm), not " + std::to_string (range_min) + " " +
                             std::to_string (range_max));
}

ViewAction
applyViewKey (ViewState& state, const std::string& key)
{
  if (key == "h" || key == "question") {
    state.show_help = !state.show_help;
    return ViewAction::Redraw;
  }
  if (key == "s") {
    state.show_scan = !state.show_scan;
    state.status = std::string ("scan ") + (state.show_scan ? "shown" : "hidden");
    return ViewAction::Redraw;
  }
  if (key == "f") {
    state.show_fit = !state.show_fit;
    state.status = std::string ("fit ") + (state.show_fit ? "shown" : "hidden");
    return ViewAction::Redraw;
  }
  if (key == "l") {
    state.show_landmarks = !state.show_landmarks;
    state.status = std::string ("landmarks ") + (state.show_landmarks ? "shown" : "hidden");
    return ViewAction::Redraw;
  }
  if (key == "b") {
    state.show_scalar_bar = !state.show_scalar_bar;
    return ViewAction::Redraw;
  }
  if (key == "t") {
    state.show_caption = !state.show_caption;
    return ViewAction::Redraw;
  }
  if (key == "g") {
    state.show_histogram = !state.show_histogram;
    return ViewAction::Redraw;
  }
  if (key == "o") {
    state.translucent_scan = !state.translucent_scan;
    state.status = std::string ("scan ") + (state.translucent_scan ? "translucent over the fit" : "opaque");
    return ViewAction::Redraw;
  }
  if (key == "m") {
    state.shading = state.shading == Shading::Smooth ? Shading::Flat
                    : state.shading == Shading::Flat ? Shading::Wireframe
                                                     : Shading::Smooth;
    state.status = "shading " + toString (state.shading);
    return ViewAction::Redraw;
  }
  if (key == "c") {
    state.camera = state.camera == CameraView::Front ? CameraView::Left
                   : state.camera == CameraView::Left ? CameraView::Right
                                                      : CameraView::Front;
    state.status = "camera " + toString (state.camera);
    return ViewAction::ResetCamera;
  }
  if (key == "r") {
    state.status = "camera " + toString (state.camera);
    return ViewAction::ResetCamera;
  }
  if (key == "plus" || key == "equal" || key == "KP_Add") {
    state.range_max = state.range_min + (state.range_max - state.range_min) * kRangeStep;
    state.status = rangeStatus (state);
    return ViewAction::Redraw;
  }
  if (key == "minus" || key == "KP_Subtract") {
    state.range_max = state.range_min + std::max (kMinimumSpan, (state.range_max - state.range_min) / kRangeStep);
    state.status = rangeStatus (state);
    return ViewAction::Redraw;
  }
  if (key == "p")
    return ViewAction::Screenshot;
  if (key == "q" || key == "Escape")
    return ViewAction::Quit;
  return ViewAction::None;
}

const std::vector<KeyBinding>&
viewKeyBindings ()
{
  static const std::vector<KeyBinding> bindings = {
      {"h ?", "show or hide this help"},
      {"s f l", "show or hide the scan, the fit, the landmarks"},
      {"b t", "show or hide the colour bar, the caption"},
      {"g", "show or hide the distance histogram"},
      {"o", "scan opaque (default) or translucent over the fit"},
      {"m", "shading: smooth, flat, wireframe"},
      {"c", "camera: front, left, right"},
      {"r", "reset the camera"},
      {"+ -", "widen or narrow the colour range"},
      {"p", "save a screenshot (mlw_view_NNN.png here)"},
      {"q Esc", "quit"},
      {"mouse", "left: rotate, middle: pan, right or wheel: zoom"}};
  return bindings;
}

std::string
helpText (const std::vector<KeyBinding>& extra)
{
  std::ostringstream text;
  const auto write = [&text] (const KeyBinding& binding) {
    text << binding.keys << std::string (binding.keys.size () < 9 ? 9 - binding.keys.size () : 1, ' ')
         << binding.action << "\n";
  };
  for (const KeyBinding& binding : viewKeyBindings ())
    write (binding);
  for (const KeyBinding& binding : extra)
    write (binding);
  std::string result = text.str ();
  if (!result.empty ())
    result.pop_back ();
  return result;
}

std::vector<std::string>
splitKeys (const std::string& keys)
{
  std::vector<std::string> result;
  std::string current;
  for (char c : keys + ",") {
    if (c == ',') {
      if (!current.empty ())
        result.push_back (current);
      current.clear ();
    }
    else if (c != ' ')
      current += c;
  }
  return result;
}

ViewAction
applyKeys (const std::vector<std::string>& keys, ViewState& state, SceneSource& source)
{
  ViewAction last = ViewAction::None;
  for (const std::string& key : keys) {
    const ViewAction action = applyViewKey (state, key);
    if (action != ViewAction::None)
      last = action;
    else
      source.handleKey (key);
  }
  return last;
}

} // namespace view
} // namespace mlwave
} // namespace pcl
