#pragma once
// Shared helpers of the viewer tests: meshes of known size, pixel counts, running mlw_view.

#include "render.h"

#include <pcl/mlwave/common/mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <sys/wait.h>

namespace view_test {

using namespace pcl::mlwave;
using view::Rgb;
using view::RgbImage;

/** Skips the test when nothing can be drawn here (no display: run under tests/view/with_xvfb.sh or xvfb-run). */
#define MLW_REQUIRE_DISPLAY()                                                                                      \
  do {                                                                                                             \
    std::string reason_;                                                                                           \
    if (!pcl::mlwave::view::displayAvailable (reason_))                                                            \
      GTEST_SKIP () << reason_;                                                                                    \
  } while (0)

/** A square of side \a side mm in the plane z = \a z, centred on the z axis: n x n quads facing +z. */
inline Mesh
planeMesh (double side, double z = 0.0, int n = 20)
{
  Mesh mesh;
  mesh.vertices.resize (3, (n + 1) * (n + 1));
  for (int r = 0; r <= n; ++r)
    for (int c = 0; c <= n; ++c)
      mesh.vertices.col (r * (n + 1) + c) << side * (c / double (n) - 0.5), side * (r / double (n) - 0.5), z;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const int a = r * (n + 1) + c;
      mesh.faces.add ({a, a + 1, a + n + 2, a + n + 1});
    }
  return mesh;
}

/** A UV sphere of radius \a radius at the origin. */
inline Mesh
sphereMesh (double radius, int rings = 24, int segments = 48)
{
  Mesh mesh;
  mesh.vertices.resize (3, (rings + 1) * segments);
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = M_PI * r / rings, phi = 2.0 * M_PI * s / segments;
      mesh.vertices.col (r * segments + s) << radius * std::sin (theta) * std::cos (phi),
          radius * std::cos (theta), radius * std::sin (theta) * std::sin (phi);
    }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      mesh.faces.add ({a, a + segments, b + segments, b});
    }
  return mesh;
}

inline std::size_t
countPixels (const RgbImage& image, const std::function<bool (const Rgb&)>& test)
{
  std::size_t count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      count += test (image.at (x, y)) ? 1 : 0;
  return count;
}

inline bool
isBackground (const Rgb& pixel)
{
  return pixel == view::palette::kBackground;
}

inline double
coverage (const RgbImage& image)
{
  return 1.0 - countPixels (image, isBackground) / double (image.width * image.height);
}

inline std::size_t
countColour (const RgbImage& image, const Rgb& colour)
{
  return countPixels (image, [&colour] (const Rgb& pixel) { return pixel == colour; });
}

/** Pixels that differ between two images of one size. */
inline std::size_t
differingPixels (const RgbImage& a, const RgbImage& b)
{
  std::size_t count = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      count += a.at (x, y) != b.at (x, y) ? 1 : 0;
  return count;
}

/** A view of bare geometry: no caption, no colour bar. */
inline view::ViewState
bareState (int width = 240, int height = 240)
{
  view::ViewState state;
  state.width = width;
  state.height = height;
  state.show_caption = false;
  state.show_scalar_bar = false;
  return state;
}

/** Runs a shell command; its exit status. */
inline int
runCommand (const std::string& command)
{
  const int status = std::system (command.c_str ());
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

} // namespace view_test
