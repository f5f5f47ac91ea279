#pragma once
// The viewer's drawing (VTK, offscreen or in a window). VTK stays inside render_vtk.cpp: this header has plain
// types only, so mlw_view and the tests compile without VTK headers.

#include "palette.h"
#include "scene_source.h"
#include "view_state.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {
namespace view {

/** \brief An 8-bit RGB image, rows from the top. */
struct RgbImage
{
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3

  Rgb
  at (int x, int y) const
  {
    const std::size_t k = 3 * (static_cast<std::size_t> (y) * width + x);
    return {rgb[k], rgb[k + 1], rgb[k + 2]};
  }
};

/** \brief Whether this build has the VTK renderer (PNG encoding and decoding need nothing more). */
bool
rendererBuilt ();

/** \brief Whether this build can draw and an X display opens; otherwise \a reason says why and what to do
  * (VTK 9.1 on Debian renders through X only: use a display or xvfb-run). */
bool
displayAvailable (std::string& reason);

/** \brief Renders \a scene offscreen as \a state says (no interactor) and reads the pixels back. Throws
  * InvalidInputError for an invalid state or an empty scene, MlwException when there is no display. */
RgbImage
renderToImage (const Scene& scene, const ViewState& state);

/** \brief turntableAzimuths (\a views) rendered side by side, left to right, into one image \a views times
  * \a state's width wide (each picture framed as renderToImage frames it; \a state.azimuth_deg is replaced). */
RgbImage
renderTurntable (const Scene& scene, const ViewState& state, int views);

/** \brief \a image as PNG file bytes. */
std::string
encodePng (const RgbImage& image);

/** \brief Writes \a image as a PNG, atomically (a temporary file in the same folder, then a rename). */
void
savePng (const std::string& path, const RgbImage& image);

/** \brief \a image as baseline JPEG file bytes (VTK's writer; \a quality 1 .. 100). */
std::string
encodeJpeg (const RgbImage& image, int quality = 95);

enum class ImageFormat { Png, Jpeg };

/** \brief The format a screenshot path asks for by its extension (.png, .jpg, .jpeg, any case); InvalidInputError
  * naming the path for any other, so that a picture is never written under a name of another format. */
ImageFormat
checkImagePath (const std::string& path);

/** \brief Writes \a image atomically as PNG or JPEG, as checkImagePath (\a path) says. */
void
saveImage (const std::string& path, const RgbImage& image);

/** \brief Decodes PNG bytes (8-bit grey, RGB or RGBA; alpha is dropped); throws FileError naming \a source for
  * anything else. */
RgbImage
decodePng (std::string_view bytes, const std::string& source);

RgbImage
loadPng (const std::string& path);

/** \brief Opens a window on \a source and runs until it is closed (q, Escape or the window's close button).
  * \a keys are pressed once the window is up, as if typed (scripted demos, tests). Throws MlwException when
  * there is no display. */
void
runInteractive (SceneSource& source, ViewState state, const std::string& title, const std::vector<std::string>& keys);

} // namespace view
} // namespace mlwave
} // namespace pcl
