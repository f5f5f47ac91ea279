// The one translation unit of the viewer that includes VTK (slow to compile): scenes drawn offscreen into images,
// PNG encoding and decoding, and the interactive window.
#include "render.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include <zlib.h>

#if MLW_WITH_VTK
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkCoordinate.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3D.h>
#include <vtkImageData.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkJPEGWriter.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSliderRepresentation2D.h>
#include <vtkSliderWidget.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
// Last: Xlib defines macros (None, Status, Bool) that must not reach the VTK headers.
#include <X11/Xlib.h>
#undef None
#undef Bool
#undef Status
#endif

namespace pcl {
namespace mlwave {
namespace view {

namespace {

const char kPngMagic[] = "\x89PNG\r\n\x1a\n";
constexpr std::uint64_t kMaxPngPixels = std::uint64_t (1) << 28;

std::uint32_t
bigEndian32 (const unsigned char* bytes)
{
  return std::uint32_t (bytes[0]) << 24 | std::uint32_t (bytes[1]) << 16 | std::uint32_t (bytes[2]) << 8 | bytes[3];
}

/** Checks a PNG completely before libpng sees it: libpng reading from memory (vtkPNGReader) crashes on truncated
  * or corrupt data instead of failing. The signature, every chunk's length and CRC, an 8-bit IHDR first, and an
  * image stream that inflates to exactly the size the header announces (filter bytes included), then IEND. */
void
validatePng (std::string_view bytes, const std::string& source)
{
  if (bytes.empty ())
    throw FileError (source, "empty file");
  if (bytes.size () < 8 || std::memcmp (bytes.data (), kPngMagic, 8) != 0)
    throw FileError (source, "not a PNG file (wrong signature)");
  const auto* data = reinterpret_cast<const unsigned char*> (bytes.data ());
  std::size_t at = 8;
  std::uint64_t expected = 0;
  z_stream stream {};
  if (inflateInit (&stream) != Z_OK)
    throw MlwException ("zlib inflateInit failed");
  struct End { z_stream& s; ~End () { inflateEnd (&s); } } end {stream};
  std::uint64_t inflated = 0;
  bool stream_done = false, seen_header = false;
  std::vector<unsigned char> scratch (1 << 16);
  for (;;) {
    if (bytes.size () - at < 12)
      throw FileError::atByte (source, at, "truncated PNG chunk");
    const std::uint32_t length = bigEndian32 (data + at);
    const std::string type (bytes.substr (at + 4, 4));
    if (length > bytes.size () - at - 12)
      throw FileError::atByte (source, at, "PNG chunk " + type + " runs past the end of the file");
    const unsigned char* body = data + at + 8;
    const auto crc = static_cast<std::uint32_t> (crc32 (crc32 (0L, Z_NULL, 0), data + at + 4, length + 4));
    if (crc != bigEndian32 (body + length))
      throw FileError::atByte (source, at, "PNG chunk " + type + " fails its CRC");
    if (!seen_header) {
      if (type != "IHDR" || length != 13)
        throw FileError::atByte (source, at, "PNG does not start with its IHDR chunk");
      const std::uint64_t width = bigEndian32 (body), height = bigEndian32 (body + 4);
      const int depth = body[8], colour = body[9], interlace = body[12];
      const int channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 0;
      if (width == 0 || height == 0 || width * height > kMaxPngPixels)
        throw FileError::atByte (source, at + 8, "PNG size " + std::to_string (width) + " x " + std::to_string (height));
      if (depth != 8 || channels == 0 || interlace != 0)
        throw FileError::atByte (source, at + 16, "only 8-bit grey, RGB and RGBA PNG images without interlacing are read");
      expected = height * (1 + width * channels);
      seen_header = true;
    }
    else if (type == "IDAT") {
      if (stream_done)
        throw FileError::atByte (source, at, "PNG image data after the end of its stream");
      stream.next_in = const_cast<unsigned char*> (body);
      stream.avail_in = length;
      while (stream.avail_in > 0 && !stream_done) {
        stream.next_out = scratch.data ();
        stream.avail_out = static_cast<uInt> (scratch.size ());
        const int result = inflate (&stream, Z_NO_FLUSH);
        inflated += scratch.size () - stream.avail_out;
        if (result == Z_STREAM_END)
          stream_done = true;
        else if (result != Z_OK)
          throw FileError::atByte (source, at, "corrupt PNG image data");
        if (inflated > expected)
          throw FileError::atByte (source, at, "PNG image data larger than its header says");
      }
    }
    else if (type == "IEND") {
      if (!stream_done || inflated != expected)
        throw FileError::atByte (source, at, "PNG image data incomplete");
      return;
    }
    at += 12 + static_cast<std::size_t> (length);
  }
}

} // namespace

#if MLW_WITH_VTK
namespace {

constexpr double kScanOpacity = 0.5;

void
setColour (vtkProperty* property, const Rgb& colour)
{
  property->SetColor (colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0);
}

void
setColour (vtkTextProperty* property, const Rgb& colour)
{
  property->SetColor (colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0);
}

vtkSmartPointer<vtkPoints>
toPoints (const Eigen::Matrix3Xd& vertices)
{
  auto points = vtkSmartPointer<vtkPoints>::New ();
  points->SetDataTypeToDouble ();
  points->SetNumberOfPoints (vertices.cols ());
  for (Eigen::Index v = 0; v < vertices.cols (); ++v)
    points->SetPoint (v, vertices (0, v), vertices (1, v), vertices (2, v));
  return points;
}

/** The mesh as polygons with point normals (for smooth shading), or a point cloud as vertex cells. */
vtkSmartPointer<vtkPolyData>
toPolyData (const Mesh& mesh, const Eigen::VectorXd& scalars)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New ();
  poly->SetPoints (toPoints (mesh.vertices));
  if (scalars.size () == mesh.numVertices ()) {
    vtkNew<vtkDoubleArray> values;
    values->SetName ("mm");
    values->SetNumberOfValues (scalars.size ());
    for (Eigen::Index v = 0; v < scalars.size (); ++v)
      values->SetValue (v, scalars[v]);
    poly->GetPointData ()->SetScalars (values);
  }
  vtkNew<vtkCellArray> cells;
  if (mesh.faces.empty ()) {
    for (int v : drawnVertices (mesh)) {
      const vtkIdType id = v;
      cells->InsertNextCell (1, &id);
    }
    poly->SetVerts (cells);
    return poly;
  }
  std::vector<vtkIdType> ids;
  for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
    const PolygonView polygon = mesh.faces[f];
    if (polygon.size () < 3)
      continue;
    ids.assign (polygon.begin (), polygon.end ());
    cells->InsertNextCell (static_cast<vtkIdType> (ids.size ()), ids.data ());
  }
  poly->SetPolys (cells);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData (poly);
  normals->ComputePointNormalsOn ();
  normals->ComputeCellNormalsOff ();
  normals->SplittingOff ();
  normals->ConsistencyOff ();
  normals->AutoOrientNormalsOff ();
  normals->Update ();
  return normals->GetOutput ();
}

vtkSmartPointer<vtkPolyData>
landmarkGlyphs (const LandmarkSet& landmarks, double radius)
{
  vtkNew<vtkPoints> points;
  for (const Landmark& landmark : landmarks)
    points->InsertNextPoint (landmark.position.x (), landmark.position.y (), landmark.position.z ());
  vtkNew<vtkPolyData> centres;
  centres->SetPoints (points);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius (radius);
  sphere->SetThetaResolution (16);
  sphere->SetPhiResolution (12);
  vtkNew<vtkGlyph3D> glyphs;
  glyphs->SetSourceConnection (sphere->GetOutputPort ());
  glyphs->SetInputData (centres);
  glyphs->ScalingOff ();
  glyphs->OrientOff ();
  glyphs->Update ();
  return glyphs->GetOutput ();
}

vtkSmartPointer<vtkPolyData>
pairLines (const Scene& scene)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New ();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (const auto& [d, f] : scene.landmark_pairs) {
    if (d >= scene.data_landmarks.size () || f >= scene.fit_landmarks.size ())
      continue;
    const Eigen::Vector3d& a = scene.data_landmarks[d].position;
    const Eigen::Vector3d& b = scene.fit_landmarks[f].position;
    const vtkIdType ids[2] = {points->InsertNextPoint (a.x (), a.y (), a.z ()),
                              points->InsertNextPoint (b.x (), b.y (), b.z ())};
    lines->InsertNextCell (2, ids);
  }
  poly->SetPoints (points);
  poly->SetLines (lines);
  return poly;
}

/** The distance colour map of palette.h as a VTK lookup table. */
vtkSmartPointer<vtkLookupTable>
colourTable ()
{
  auto table = vtkSmartPointer<vtkLookupTable>::New ();
  const int n = 256;
  table->SetNumberOfTableValues (n);
  for (int i = 0; i < n; ++i) {
    const Rgb colour = colourMap (i / double (n - 1));
    table->SetTableValue (i, colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0, 1.0);
  }
  table->SetNanColor (palette::kScan[0] / 255.0, palette::kScan[1] / 255.0, palette::kScan[2] / 255.0, 1.0);
  table->Build ();
  return table;
}

/** An unlit actor (landmarks, lines): its pixels are exactly its colour. */
vtkSmartPointer<vtkActor>
unlitActor (vtkPolyData* data, const Rgb& colour, double line_width = 1.0)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData (data);
  mapper->ScalarVisibilityOff ();
  auto actor = vtkSmartPointer<vtkActor>::New ();
  actor->SetMapper (mapper);
  setColour (actor->GetProperty (), colour);
  actor->GetProperty ()->SetLighting (false);
  actor->GetProperty ()->SetLineWidth (static_cast<float> (line_width));
  return actor;
}

vtkSmartPointer<vtkTextActor>
textActor (double x, double y)
{
  auto actor = vtkSmartPointer<vtkTextActor>::New ();
  actor->GetPositionCoordinate ()->SetCoordinateSystemToNormalizedViewport ();
  actor->GetPositionCoordinate ()->SetValue (x, y);
  setColour (actor->GetTextProperty (), palette::kText);
  actor->GetTextProperty ()->SetFontFamilyToCourier ();
  return actor;
}

/** Where the histogram sits in the overlay (normalised viewport), and its bins over the colour range (the last
  * one also counting everything beyond it). */
constexpr double kHistogramLeft = 0.02, kHistogramRight = 0.30, kHistogramBottom = 0.06, kHistogramTop = 0.22;
constexpr int kHistogramBins = 20;

/** Bars of \a shares (tallest bar the full height) in the colour map's colour of their bin, on a base line. */
vtkSmartPointer<vtkPolyData>
histogramBars (const std::vector<double>& shares)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New ();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents (3);
  const double tallest = shares.empty () ? 0.0 : *std::max_element (shares.begin (), shares.end ());
  const double bin_width = (kHistogramRight - kHistogramLeft) / static_cast<double> (shares.size ());
  for (std::size_t b = 0; b < shares.size (); ++b) {
    if (!(tallest > 0.0) || shares[b] <= 0.0)
      continue;
    const double x0 = kHistogramLeft + b * bin_width, x1 = x0 + 0.85 * bin_width;
    const double y1 = kHistogramBottom + (kHistogramTop - kHistogramBottom) * std::max (0.02, shares[b] / tallest);
    const vtkIdType ids[4] = {points->InsertNextPoint (x0, kHistogramBottom, 0.0), points->InsertNextPoint (x1, kHistogramBottom, 0.0),
                              points->InsertNextPoint (x1, y1, 0.0), points->InsertNextPoint (x0, y1, 0.0)};
    polys->InsertNextCell (4, ids);
    const Rgb colour = colourMap ((b + 0.5) / static_cast<double> (shares.size ()));
    colours->InsertNextTypedTuple (colour.data ());
  }
  // The base line, as a thin bar in the text colour.
  const vtkIdType base[4] = {points->InsertNextPoint (kHistogramLeft, kHistogramBottom - 0.004, 0.0),
                             points->InsertNextPoint (kHistogramRight, kHistogramBottom - 0.004, 0.0),
                             points->InsertNextPoint (kHistogramRight, kHistogramBottom, 0.0),
                             points->InsertNextPoint (kHistogramLeft, kHistogramBottom, 0.0)};
  polys->InsertNextCell (4, base);
  colours->InsertNextTypedTuple (palette::kText.data ());
  poly->SetPoints (points);
  poly->SetPolys (polys);
  poly->GetCellData ()->SetScalars (colours);
  return poly;
}

/** Where a sequence's plot sits in the overlay (normalised viewport). */
constexpr double kPlotLeft = 0.36, kPlotRight = 0.86, kPlotBottom = 0.05, kPlotTop = 0.18;  // right of the histogram

/** The plot's lines: each series over the frames scaled to its own largest value (segments between neighbouring
  * finite values, in the series' colour), a base line and the current frame's vertical line (text colour). */
vtkSmartPointer<vtkPolyData>
plotLines (const ScenePlot& plot)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New ();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents (3);
  std::size_t frames = 0;
  for (const ScenePlot::Series& series : plot.series)
    frames = std::max (frames, series.values.size ());
  const auto x = [frames] (std::size_t k) {
    return frames < 2 ? 0.5 * (kPlotLeft + kPlotRight) : kPlotLeft + (kPlotRight - kPlotLeft) * k / double (frames - 1);
  };
  const auto segment = [&] (double x0, double y0, double x1, double y1, const Rgb& colour) {
    const vtkIdType ids[2] = {points->InsertNextPoint (x0, y0, 0.0), points->InsertNextPoint (x1, y1, 0.0)};
    lines->InsertNextCell (2, ids);
    colours->InsertNextTypedTuple (colour.data ());
  };
  segment (kPlotLeft, kPlotBottom, kPlotRight, kPlotBottom, palette::kText);
  for (const ScenePlot::Series& series : plot.series) {
    double largest = 0.0;
    for (double v : series.values)
      if (std::isfinite (v))
        largest = std::max (largest, v);
    const auto y = [largest] (double v) {
      return kPlotBottom + (kPlotTop - kPlotBottom) * (largest > 0.0 ? v / largest : 0.0);
    };
    for (std::size_t k = 0; k + 1 < series.values.size (); ++k)
      if (std::isfinite (series.values[k]) && std::isfinite (series.values[k + 1]))
        segment (x (k), y (series.values[k]), x (k + 1), y (series.values[k + 1]), series.colour);
    if (series.values.size () == 1 && std::isfinite (series.values[0]))
      segment (x (0) - 0.005, y (series.values[0]), x (0) + 0.005, y (series.values[0]), series.colour);
  }
  if (plot.marker >= 0 && static_cast<std::size_t> (plot.marker) < std::max<std::size_t> (frames, 1))
    segment (x (static_cast<std::size_t> (plot.marker)), kPlotBottom, x (static_cast<std::size_t> (plot.marker)),
             kPlotTop + 0.01, palette::kText);
  poly->SetPoints (points);
  poly->SetLines (lines);
  poly->GetCellData ()->SetScalars (colours);
  return poly;
}

/** "residual rms (max 0.52 mm), jitter (max 0.10 mm)": the series' names and scales, left to right as drawn. */
std::string
plotLabel (const ScenePlot& plot)
{
  std::string label;
  for (const ScenePlot::Series& series : plot.series) {
    double largest = 0.0;
    for (double v : series.values)
      if (std::isfinite (v))
        largest = std::max (largest, v);
    char text[96];
    std::snprintf (text, sizeof (text), "%s%s (top %.3f mm)", label.empty () ? "" : ", ", series.name.c_str (), largest);
    label += text;
  }
  return label + " per frame";
}

std::string
joinLines (const std::vector<std::string>& lines)
{
  std::string text;
  for (const std::string& line : lines)
    text += (text.empty () ? "" : "\n") + line;
  return text;
}

/** The props of one scene in a window: one or two viewports sharing a camera, and an overlay for text. */
class SceneView
{
public:
  explicit SceneView (vtkRenderWindow* window) : window_ (window)
  {
    vtkMapper::SetResolveCoincidentTopologyToPolygonOffset ();
    window_->SetNumberOfLayers (3);
    camera_ = vtkSmartPointer<vtkCamera>::New ();
    for (vtkSmartPointer<vtkRenderer>* renderer : {&main_, &second_}) {
      *renderer = vtkSmartPointer<vtkRenderer>::New ();
      (*renderer)->SetBackground (palette::kBackground[0] / 255.0, palette::kBackground[1] / 255.0,
                                  palette::kBackground[2] / 255.0);
      (*renderer)->SetActiveCamera (camera_);
      (*renderer)->SetLayer (0);
    }
    second_->SetViewport (0.5, 0.0, 1.0, 1.0);
    // The fit over an opaque scan: a layer of its own (own depth buffer, no background), so that the scan never
    // speckles the colours where it lies a little in front of the fit.
    top_ = vtkSmartPointer<vtkRenderer>::New ();
    top_->SetActiveCamera (camera_);
    top_->SetLayer (1);
    top_->SetInteractive (0);
    overlay_ = vtkSmartPointer<vtkRenderer>::New ();
    overlay_->SetLayer (2);
    overlay_->SetInteractive (0);
    window_->AddRenderer (main_);
    window_->AddRenderer (overlay_);

    table_ = colourTable ();
    bar_ = vtkSmartPointer<vtkScalarBarActor>::New ();
    bar_->SetLookupTable (table_);
    bar_->SetTitle ("mm");
    bar_->SetNumberOfLabels (6);
    bar_->UnconstrainedFontSizeOn ();
    bar_->SetMaximumWidthInPixels (60);
    bar_->SetVerticalTitleSeparation (8);
    bar_->GetPositionCoordinate ()->SetCoordinateSystemToNormalizedViewport ();
    bar_->GetPositionCoordinate ()->SetValue (0.90, 0.14);
    bar_->SetWidth (0.08);
    bar_->SetHeight (0.74);
    for (vtkTextProperty* text : {bar_->GetTitleTextProperty (), bar_->GetLabelTextProperty ()}) {
      setColour (text, palette::kText);
      text->ShadowOff ();
      text->ItalicOff ();
    }
    caption_ = textActor (0.01, 0.99);
    caption_->GetTextProperty ()->SetVerticalJustificationToTop ();
    status_ = textActor (0.01, 0.01);
    help_ = textActor (0.5, 0.5);
    help_->GetTextProperty ()->SetVerticalJustificationToCentered ();
    help_->GetTextProperty ()->SetBackgroundColor (0.0, 0.0, 0.0);
    help_->GetTextProperty ()->SetBackgroundOpacity (0.85);
    plot_ = vtkSmartPointer<vtkActor2D>::New ();
    plot_->GetProperty ()->SetLineWidth (2.0f);
    plot_label_ = textActor (kPlotLeft, kPlotTop + 0.02);
    overlay_->AddViewProp (plot_);
    overlay_->AddViewProp (plot_label_);
    histogram_ = vtkSmartPointer<vtkActor2D>::New ();
    histogram_label_ = textActor (kHistogramLeft, kHistogramTop + 0.01);
    for (vtkProp* prop : {static_cast<vtkProp*> (bar_), static_cast<vtkProp*> (caption_),
                          static_cast<vtkProp*> (status_), static_cast<vtkProp*> (help_),
                          static_cast<vtkProp*> (histogram_), static_cast<vtkProp*> (histogram_label_)})
      overlay_->AddViewProp (prop);
  }

  vtkRenderer* mainRenderer () const { return main_; }
  vtkRenderer* overlayRenderer () const { return overlay_; }

  void
  setHelp (const std::string& text)
  {
    help_->SetInput (text.c_str ());
    help_columns_ = 0;
    for (std::size_t begin = 0, end; begin <= text.size (); begin = end + 1) {
      end = std::min (text.find ('\n', begin), text.size ());
      help_columns_ = std::max (help_columns_, end - begin);
    }
  }

  /** Builds the props of \a scene (the camera stays where it is). */
  void
  setScene (const Scene& scene)
  {
    bounds_ = viewBounds (scene);
    const double glyph_radius = std::max (0.5, 0.008 * 2.0 * bounds_.radius ());
    scan_ = fit_ = nullptr;
    for (auto& set : landmarks_)
      set.clear ();
    if (scene.hasScan ()) {
      scan_points_ = scene.scan.faces.empty ();
      scan_ = surfaceActor (toPolyData (scene.scan, Eigen::VectorXd ()), palette::kScan);
      if (scan_points_)
        scan_->GetProperty ()->SetPointSize (2.0f);
    }
    fit_has_scalars_ = false;
    if (scene.hasFit ()) {
      fit_has_scalars_ = scene.fit_scalars.size () == scene.fit.numVertices ();
      fit_ = surfaceActor (toPolyData (scene.fit, scene.fit_scalars), palette::kPlainFit);
      auto* mapper = vtkPolyDataMapper::SafeDownCast (fit_->GetMapper ());
      if (fit_has_scalars_) {
        mapper->SetLookupTable (table_);  // NaN (filled vertices) in the scan's grey
        mapper->SetScalarModeToUsePointData ();
        mapper->ScalarVisibilityOn ();
        mapper->InterpolateScalarsBeforeMappingOn ();
      }
      // Where the fit and the data coincide the fit wins the depth test: it is what is being judged.
      mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters (-1.5, -1.5);
    }
    // One set of landmark props per viewport: a prop belongs to one renderer.
    for (auto& set : landmarks_) {
      if (!scene.data_landmarks.empty ())
        set.push_back (unlitActor (landmarkGlyphs (scene.data_landmarks, glyph_radius), palette::kDataLandmark));
      if (!scene.fit_landmarks.empty ())
        set.push_back (unlitActor (landmarkGlyphs (scene.fit_landmarks, glyph_radius), palette::kFitLandmark));
      if (!scene.landmark_pairs.empty ())
        set.push_back (unlitActor (pairLines (scene), palette::kLandmarkPair, 2.0));
    }
    caption_text_ = joinLines (scene.caption);
    histogram_scalars_ = fit_has_scalars_ ? scene.fit_scalars : Eigen::VectorXd ();
    histogram_vertices_ = scene.histogram_vertices.empty () && scene.hasFit () ? drawnVertices (scene.fit)
                                                                               : scene.histogram_vertices;
    histogram_range_[0] = histogram_range_[1] = -1.0;
    has_plot_ = !scene.plot.empty ();
    if (has_plot_) {
      vtkNew<vtkCoordinate> viewport;
      viewport->SetCoordinateSystemToNormalizedViewport ();
      vtkNew<vtkPolyDataMapper2D> mapper;
      mapper->SetInputData (plotLines (scene.plot));
      mapper->SetTransformCoordinate (viewport);
      mapper->SetScalarModeToUseCellData ();
      mapper->SetColorModeToDirectScalars ();
      plot_->SetMapper (mapper);
      plot_label_->SetInput (plotLabel (scene.plot).c_str ());
    }
    layout_valid_ = false;
  }

  /** Shows what \a state asks for: layout, layers, shading, colour range and texts. */
  void
  update (const ViewState& state)
  {
    const bool split = state.side_by_side && scan_ && fit_;
    const bool layered = !split && !state.translucent_scan && scan_ && fit_;
    if (split != split_ || layered != layered_ || !layout_valid_) {
      main_->RemoveAllViewProps ();
      second_->RemoveAllViewProps ();
      top_->RemoveAllViewProps ();
      if (split && !split_)
        window_->AddRenderer (second_);
      else if (!split && split_)
        window_->RemoveRenderer (second_);
      if (layered && !layered_)
        window_->AddRenderer (top_);
      else if (!layered && layered_)
        window_->RemoveRenderer (top_);
      split_ = split;
      layered_ = layered;
      main_->SetViewport (0.0, 0.0, split ? 0.5 : 1.0, 1.0);
      vtkRenderer* fit_renderer = split ? second_.GetPointer () : layered ? top_.GetPointer () : main_.GetPointer ();
      if (scan_)
        main_->AddActor (scan_);
      if (fit_)
        fit_renderer->AddActor (fit_);
      for (const auto& actor : landmarks_[0])
        (layered ? top_ : main_)->AddActor (actor);
      if (split)
        for (const auto& actor : landmarks_[1])
          second_->AddActor (actor);
      layout_valid_ = true;
    }
    if (scan_) {
      scan_->SetVisibility (state.show_scan);
      styleSurface (scan_, state, scan_points_);
      const bool over_fit = fit_ && !split && state.show_fit && !scan_points_;
      scan_->GetProperty ()->SetOpacity (over_fit && state.translucent_scan ? kScanOpacity : 1.0);
    }
    if (fit_) {
      fit_->SetVisibility (state.show_fit);
      styleSurface (fit_, state, false);
      fit_->GetMapper ()->SetScalarRange (state.range_min, state.range_max);
    }
    table_->SetRange (state.range_min, state.range_max);
    for (const auto& set : landmarks_)
      for (const auto& actor : set)
        actor->SetVisibility (state.show_landmarks);
    const double span = state.range_max - state.range_min;
    bar_->SetLabelFormat (span >= 5.0 ? "%.1f" : "%.2f");
    bar_->SetVisibility (fit_ && fit_has_scalars_ && state.show_fit && state.show_scalar_bar);
    const int font = std::clamp (state.height / 48, 10, 22);
    bar_->GetTitleTextProperty ()->SetFontSize (font + 2);
    bar_->GetLabelTextProperty ()->SetFontSize (font);
    caption_->SetInput (caption_text_.c_str ());
    caption_->GetTextProperty ()->SetFontSize (font);
    caption_->SetVisibility (state.show_caption && !caption_text_.empty ());
    const bool histogram = fit_has_scalars_ && state.show_fit && state.show_caption && state.show_histogram;
    if (histogram && (histogram_range_[0] != state.range_min || histogram_range_[1] != state.range_max)) {
      vtkNew<vtkCoordinate> viewport;
      viewport->SetCoordinateSystemToNormalizedViewport ();
      vtkNew<vtkPolyDataMapper2D> mapper;
      const std::vector<double> shares =
        distanceHistogram (histogram_scalars_, histogram_vertices_, state.range_min, state.range_max, kHistogramBins);
      histogram_empty_ = std::all_of (shares.begin (), shares.end (), [] (double share) { return share == 0.0; });
      mapper->SetInputData (histogramBars (shares));
      mapper->SetTransformCoordinate (viewport);
      mapper->SetScalarModeToUseCellData ();
      mapper->SetColorModeToDirectScalars ();
      histogram_->SetMapper (mapper);
      char label[96];
      std::snprintf (label, sizeof (label), "vertices by distance, %g to %g mm (last bar: beyond)", state.range_min,
                     state.range_max);
      histogram_label_->SetInput (label);
      histogram_range_[0] = state.range_min;
      histogram_range_[1] = state.range_max;
    }
    plot_->SetVisibility (has_plot_ && state.show_caption);
    plot_label_->GetTextProperty ()->SetFontSize (std::max (9, font - 2));
    plot_label_->SetVisibility (has_plot_ && state.show_caption);
    histogram_->SetVisibility (histogram && !histogram_empty_);  // nothing to count: the mean face in the explorer
    histogram_label_->GetTextProperty ()->SetFontSize (std::max (9, font - 2));
    histogram_label_->SetVisibility (histogram && !histogram_empty_);
    status_->SetInput (state.status.c_str ());
    status_->GetTextProperty ()->SetFontSize (font);
    status_->SetVisibility (!state.status.empty ());
    help_->GetTextProperty ()->SetFontSize (font);
    help_->SetVisibility (state.show_help);
    // Left-justified lines (keys in a column), the block centred: Courier is about 0.6 font sizes wide.
    const int* size = window_->GetSize ();
    const double width = size[0] > 0 ? size[0] : state.width;
    help_->GetPositionCoordinate ()->SetValue (std::max (0.01, 0.5 - 0.3 * font * help_columns_ / width), 0.5);
  }

  /** Puts the camera where \a state's view direction and the scene's bounds say. */
  void
  resetCamera (const ViewState& state)
  {
    const double aspect = (split_ ? 0.5 : 1.0) * state.width / static_cast<double> (state.height);
    const CameraPose pose = cameraPose (bounds_, state.camera, aspect, 30.0, state.azimuth_deg);
    camera_->SetPosition (pose.position.data ());
    camera_->SetFocalPoint (pose.focal_point.data ());
    camera_->SetViewUp (pose.view_up.data ());
    camera_->SetViewAngle (pose.view_angle_deg);
    // Clip to everything there is, shown or not, so that toggling a layer never cuts it.
    Bounds all;
    for (vtkActor* actor : {scan_.GetPointer (), fit_.GetPointer ()})
      if (actor) {
        const double* b = actor->GetBounds ();
        all.add (Eigen::Vector3d (b[0], b[2], b[4]));
        all.add (Eigen::Vector3d (b[1], b[3], b[5]));
      }
    if (all.empty ())
      all = bounds_;
    double clip[6] = {all.min.x (), all.max.x (), all.min.y (), all.max.y (), all.min.z (), all.max.z ()};
    main_->ResetCameraClippingRange (clip);
  }

private:
  static vtkSmartPointer<vtkActor>
  surfaceActor (vtkPolyData* data, const Rgb& colour)
  {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData (data);
    mapper->ScalarVisibilityOff ();
    auto actor = vtkSmartPointer<vtkActor>::New ();
    actor->SetMapper (mapper);
    setColour (actor->GetProperty (), colour);
    actor->GetProperty ()->SetAmbient (0.15);
    actor->GetProperty ()->SetDiffuse (0.85);
    actor->GetProperty ()->SetSpecular (0.0);
    return actor;
  }

  static void
  styleSurface (vtkActor* actor, const ViewState& state, bool points)
  {
    vtkProperty* property = actor->GetProperty ();
    if (points) {
      property->SetRepresentationToPoints ();
      return;
    }
    property->SetRepresentation (state.shading == Shading::Wireframe ? VTK_WIREFRAME : VTK_SURFACE);
    property->SetInterpolation (state.shading == Shading::Flat ? VTK_FLAT : VTK_GOURAUD);
  }

  vtkRenderWindow* window_;
  vtkSmartPointer<vtkCamera> camera_;
  vtkSmartPointer<vtkRenderer> main_, second_, top_, overlay_;
  vtkSmartPointer<vtkLookupTable> table_;
  vtkSmartPointer<vtkScalarBarActor> bar_;
  vtkSmartPointer<vtkTextActor> caption_, status_, help_, histogram_label_, plot_label_;
  vtkSmartPointer<vtkActor2D> histogram_, plot_;
  bool has_plot_ = false;
  Eigen::VectorXd histogram_scalars_;
  std::vector<int> histogram_vertices_;
  double histogram_range_[2] = {-1.0, -1.0};
  bool histogram_empty_ = true;
  vtkSmartPointer<vtkActor> scan_, fit_;
  std::vector<vtkSmartPointer<vtkActor>> landmarks_[2];
  std::string caption_text_;
  std::size_t help_columns_ = 0;
  Bounds bounds_;
  bool scan_points_ = false;
  bool fit_has_scalars_ = false;
  bool split_ = false;
  bool layered_ = false;
  bool layout_valid_ = false;
};

void
requireDisplay ()
{
  std::string reason;
  if (!displayAvailable (reason))
    throw MlwException (reason);
}

/** The window's pixels, rows from the top. */
RgbImage
grabImage (vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput (window);
  grab->SetInputBufferTypeToRGB ();
  grab->ReadFrontBufferOff ();
  grab->ShouldRerenderOff ();
  grab->Update ();
  vtkImageData* data = grab->GetOutput ();
  int dims[3];
  data->GetDimensions (dims);
  RgbImage image;
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize (static_cast<std::size_t> (image.width) * image.height * 3);
  const auto* pixels = static_cast<const unsigned char*> (data->GetScalarPointer ());
  const std::size_t row = static_cast<std::size_t> (image.width) * 3;
  for (int y = 0; y < image.height; ++y)  // VTK's rows start at the bottom
    std::memcpy (image.rgb.data () + y * row, pixels + (image.height - 1 - y) * row, row);
  return image;
}

std::string
nextScreenshotName ()
{
  for (int k = 1; k < 100000; ++k) {
    char name[32];
    std::snprintf (name, sizeof (name), "mlw_view_%03d.png", k);
    std::error_code error;
    if (!std::filesystem::exists (name, error))
      return name;
  }
  return "mlw_view.png";
}

class Viewer;

/** Trackball camera with the viewer's keys instead of VTK's one-letter commands (e quits, 3 is stereo, ...). */
class ViewerStyle : public vtkInteractorStyleTrackballCamera
{
public:
  static ViewerStyle* New ();
  vtkTypeMacro (ViewerStyle, vtkInteractorStyleTrackballCamera);

  void OnKeyPress () override;
  void OnChar () override {}

  Viewer* viewer = nullptr;
};
vtkStandardNewMacro (ViewerStyle);

/** Forwards a VTK event to a member of the viewer. */
class ViewerCommand : public vtkCommand
{
public:
  static ViewerCommand* New () { return new ViewerCommand; }
  void Execute (vtkObject* caller, unsigned long event, void* data) override;

  Viewer* viewer = nullptr;
  std::size_t slider = 0;
};

class Viewer
{
public:
  Viewer (SceneSource& source, ViewState state, const std::string& title) : source_ (source), state_ (std::move (state))
  {
    window_ = vtkSmartPointer<vtkRenderWindow>::New ();
    window_->SetSize (state_.width, state_.height);
    window_->SetWindowName (title.c_str ());
    view_ = std::make_unique<SceneView> (window_);
    view_->setScene (source_.scene ());
    view_->setHelp (helpText (source_.keyBindings ()));
    view_->update (state_);
    view_->resetCamera (state_);
    interactor_ = vtkSmartPointer<vtkRenderWindowInteractor>::New ();
    interactor_->SetRenderWindow (window_);
    vtkNew<ViewerStyle> style;
    style->viewer = this;
    interactor_->SetInteractorStyle (style);
  }

  ~Viewer ()
  {
    for (auto& slider : sliders_)
      slider->EnabledOff ();
  }

  void
  run (const std::vector<std::string>& keys)
  {
    interactor_->Initialize ();
    timer_command_ = vtkSmartPointer<ViewerCommand>::New ();
    timer_command_->viewer = this;
    interactor_->AddObserver (vtkCommand::TimerEvent, timer_command_);
    makeSliders ();
    window_->Render ();
    pending_keys_ = keys;
    if (!pending_keys_.empty ())
      keys_timer_ = interactor_->CreateOneShotTimer (200);
    syncPlayback ();
    interactor_->Start ();
  }

  void
  onKey (const std::string& key)
  {
    if (quitting_)
      return;
    const std::string previous_status = state_.status;
    state_.status.clear ();
    try {
      switch (applyViewKey (state_, key)) {
        case ViewAction::None:
          if (!source_.handleKey (key)) {
            state_.status = previous_status;
            return;
          }
          sceneChanged ();
          break;
        case ViewAction::Redraw:
          break;
        case ViewAction::ResetCamera:
          view_->resetCamera (state_);
          break;
        case ViewAction::Screenshot:
          saveScreenshot ();
          break;
        case ViewAction::Quit:
          quitting_ = true;
          interactor_->TerminateApp ();
          return;
      }
    }
    catch (const std::exception& error) {
      showError (error);
    }
    redraw ();
  }

  void
  onTimer (int id)
  {
    if (id == keys_timer_) {
      keys_timer_ = -1;
      const std::vector<std::string> keys = std::move (pending_keys_);
      for (const std::string& key : keys) {
        if (quitting_)
          break;
        // Through the interactor, as a typed key would go.
        interactor_->SetKeyEventInformation (0, key == "I" || key == "J" || key == "K" || key == "E",
                                             key.size () == 1 ? key[0] : 0, 0, key.c_str ());
        interactor_->InvokeEvent (vtkCommand::KeyPressEvent, nullptr);
      }
      return;
    }
    if (id != playback_timer_ || quitting_)
      return;
    try {
      if (source_.advance ())
        sceneChanged ();
    }
    catch (const std::exception& error) {
      showError (error);
    }
    redraw ();
  }

  void
  onSlider (std::size_t index, double value)
  {
    try {
      if (source_.setSlider (index, value))
        sceneChanged ();
    }
    catch (const std::exception& error) {
      showError (error);
    }
    redraw ();
  }

private:
  void
  sceneChanged ()
  {
    view_->setScene (source_.scene ());
    syncSliders ();
    syncPlayback ();
  }

  void
  redraw ()
  {
    view_->update (state_);
    window_->Render ();
  }

  void
  showError (const std::exception& error)
  {
    state_.status = std::string ("error: ") + error.what ();
    source_.pause ();
    syncPlayback ();
  }

  void
  saveScreenshot ()
  {
    view_->update (state_);
    window_->Render ();
    const std::string name = nextScreenshotName ();
    savePng (name, grabImage (window_));
    state_.status = "saved " + name;
  }

  void
  makeSliders ()
  {
    const std::vector<SliderSpec> specs = source_.sliders ();
    for (std::size_t i = 0; i < specs.size (); ++i) {
      vtkNew<vtkSliderRepresentation2D> representation;
      const double left = 0.05 + i * 0.45, right = left + 0.38;
      representation->GetPoint1Coordinate ()->SetCoordinateSystemToNormalizedDisplay ();
      representation->GetPoint1Coordinate ()->SetValue (left, 0.1);
      representation->GetPoint2Coordinate ()->SetCoordinateSystemToNormalizedDisplay ();
      representation->GetPoint2Coordinate ()->SetValue (right, 0.1);
      representation->SetSliderLength (0.02);
      representation->SetSliderWidth (0.03);
      representation->SetEndCapLength (0.01);
      representation->SetTubeWidth (0.005);
      representation->SetTitleHeight (0.025);
      representation->SetLabelHeight (0.025);
      representation->SetLabelFormat ("%+.1f");
      representation->GetTitleProperty ()->ShadowOff ();
      representation->GetLabelProperty ()->ShadowOff ();
      auto widget = vtkSmartPointer<vtkSliderWidget>::New ();
      widget->SetInteractor (interactor_);
      widget->SetCurrentRenderer (view_->overlayRenderer ());
      widget->SetRepresentation (representation);
      widget->SetAnimationModeToJump ();
      auto command = vtkSmartPointer<ViewerCommand>::New ();
      command->viewer = this;
      command->slider = i;
      widget->AddObserver (vtkCommand::InteractionEvent, command);
      widget->EnabledOn ();
      sliders_.push_back (widget);
      slider_commands_.push_back (command);
    }
    syncSliders ();
  }

  void
  syncSliders ()
  {
    const std::vector<SliderSpec> specs = source_.sliders ();
    for (std::size_t i = 0; i < sliders_.size () && i < specs.size (); ++i) {
      auto* representation = static_cast<vtkSliderRepresentation2D*> (sliders_[i]->GetRepresentation ());
      representation->SetMinimumValue (specs[i].minimum);
      representation->SetMaximumValue (specs[i].maximum);
      representation->SetValue (specs[i].value);
      representation->SetTitleText (specs[i].title.c_str ());
    }
  }

  void
  syncPlayback ()
  {
    if (!interactor_)
      return;
    if (source_.playing () && playback_timer_ < 0)
      playback_timer_ = interactor_->CreateRepeatingTimer (static_cast<unsigned long> (source_.frameIntervalMs ()));
    else if (!source_.playing () && playback_timer_ >= 0) {
      interactor_->DestroyTimer (playback_timer_);
      playback_timer_ = -1;
    }
  }

  SceneSource& source_;
  ViewState state_;
  vtkSmartPointer<vtkRenderWindow> window_;
  std::unique_ptr<SceneView> view_;
  vtkSmartPointer<vtkRenderWindowInteractor> interactor_;
  vtkSmartPointer<ViewerCommand> timer_command_;
  std::vector<vtkSmartPointer<vtkSliderWidget>> sliders_;
  std::vector<vtkSmartPointer<ViewerCommand>> slider_commands_;
  std::vector<std::string> pending_keys_;
  int keys_timer_ = -1;
  int playback_timer_ = -1;
  bool quitting_ = false;
};

void
ViewerStyle::OnKeyPress ()
{
  if (viewer && Interactor && Interactor->GetKeySym ())
    viewer->onKey (Interactor->GetKeySym ());
}

void
ViewerCommand::Execute (vtkObject* caller, unsigned long event, void* data)
{
  if (!viewer)
    return;
  if (event == vtkCommand::TimerEvent && data)
    viewer->onTimer (*static_cast<int*> (data));
  else if (event == vtkCommand::InteractionEvent)
    if (auto* widget = vtkSliderWidget::SafeDownCast (caller))
      viewer->onSlider (slider, static_cast<vtkSliderRepresentation*> (widget->GetRepresentation ())->GetValue ());
}

} // namespace

bool
rendererBuilt ()
{
  return true;
}

bool
displayAvailable (std::string& reason)
{
  // VTK 9.1 aborts the process when it cannot open a display, so ask Xlib first. The connection stays open for
  // the life of the process: closing it could leave the X server without clients, and Xvfb resets then, refusing
  // the connection that VTK opens next.
  static Display* display = XOpenDisplay (nullptr);
  if (!display) {
    const char* name = std::getenv ("DISPLAY");
    reason = std::string ("no X display could be opened (DISPLAY=") + (name ? name : "") +
             "); VTK here draws through X only, offscreen too: run on a desktop, or under "
             "xvfb-run -a -s \"-screen 0 1280x1024x24\"";
    return false;
  }
  return true;
}

RgbImage
renderToImage (const Scene& scene, const ViewState& state)
{
  state.validate ();
  if (!scene.hasScan () && !scene.hasFit ())
    throw InvalidInputError ("nothing to render: the scene has no scan and no fit");
  requireDisplay ();
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering (1);
  window->SetMultiSamples (0);
  window->SetSize (state.width, state.height);
  SceneView view (window);
  view.setScene (scene);
  view.update (state);
  view.resetCamera (state);
  window->Render ();
  return grabImage (window);
}

std::string
encodePng (const RgbImage& image)
{
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size () != static_cast<std::size_t> (image.width) * image.height * 3)
    throw InvalidInputError ("cannot encode an image whose pixels do not match its size");
  vtkNew<vtkImageData> data;
  data->SetDimensions (image.width, image.height, 1);
  data->AllocateScalars (VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<unsigned char*> (data->GetScalarPointer ());
  const std::size_t row = static_cast<std::size_t> (image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::memcpy (pixels + (image.height - 1 - y) * row, image.rgb.data () + y * row, row);
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData (data);
  writer->WriteToMemoryOn ();
  writer->SetCompressionLevel (9);
  writer->Write ();
  vtkUnsignedCharArray* result = writer->GetResult ();
  if (writer->GetErrorCode () != 0 || !result || result->GetNumberOfValues () == 0)
    throw MlwException ("PNG encoding failed");
  return std::string (reinterpret_cast<const char*> (result->GetPointer (0)),
                      static_cast<std::size_t> (result->GetNumberOfValues ()));
}

std::string
encodeJpeg (const RgbImage& image, int quality)
{
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size () != static_cast<std::size_t> (image.width) * image.height * 3)
    throw InvalidInputError ("cannot encode an image whose pixels do not match its size");
  if (quality < 1 || quality > 100)
    throw InvalidInputError ("JPEG quality " + std::to_string (quality) + " is not in 1 .. 100");
  vtkNew<vtkImageData> data;
  data->SetDimensions (image.width, image.height, 1);
  data->AllocateScalars (VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<unsigned char*> (data->GetScalarPointer ());
  const std::size_t row = static_cast<std::size_t> (image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::memcpy (pixels + (image.height - 1 - y) * row, image.rgb.data () + y * row, row);
  vtkNew<vtkJPEGWriter> writer;
  writer->SetInputData (data);
  writer->WriteToMemoryOn ();
  writer->SetQuality (quality);
  writer->ProgressiveOff ();
  writer->Write ();
  vtkUnsignedCharArray* result = writer->GetResult ();
  if (writer->GetErrorCode () != 0 || !result || result->GetNumberOfValues () == 0)
    throw MlwException ("JPEG encoding failed");
  return std::string (reinterpret_cast<const char*> (result->GetPointer (0)),
                      static_cast<std::size_t> (result->GetNumberOfValues ()));
}

RgbImage
decodePng (std::string_view bytes, const std::string& source)
{
  validatePng (bytes, source);
  vtkNew<vtkPNGReader> reader;
  reader->SetMemoryBuffer (bytes.data ());
  reader->SetMemoryBufferLength (static_cast<vtkIdType> (bytes.size ()));
  reader->Update ();
  vtkImageData* data = reader->GetOutput ();
  int dims[3] = {0, 0, 0};
  if (data)
    data->GetDimensions (dims);
  if (reader->GetErrorCode () != 0 || !data || dims[0] <= 0 || dims[1] <= 0 || !data->GetScalarPointer ())
    throw FileError (source, "corrupt or truncated PNG data");
  if (data->GetScalarType () != VTK_UNSIGNED_CHAR)
    throw FileError (source, "only 8-bit PNG images are read");
  const int components = data->GetNumberOfScalarComponents ();
  if (components < 1 || components > 4)
    throw FileError (source, "unexpected PNG colour layout");
  RgbImage image;
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize (static_cast<std::size_t> (image.width) * image.height * 3);
  const auto* pixels = static_cast<const unsigned char*> (data->GetScalarPointer ());
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const unsigned char* in = pixels + (static_cast<std::size_t> (image.height - 1 - y) * image.width + x) * components;
      std::uint8_t* out = image.rgb.data () + (static_cast<std::size_t> (y) * image.width + x) * 3;
      for (int c = 0; c < 3; ++c)
        out[c] = components >= 3 ? in[c] : in[0];  // grey (+ alpha): one value for all three
    }
  return image;
}

void
runInteractive (SceneSource& source, ViewState state, const std::string& title, const std::vector<std::string>& keys)
{
  state.validate ();
  if (!source.scene ().hasScan () && !source.scene ().hasFit ())
    throw InvalidInputError ("nothing to show: the scene has no scan and no fit");
  requireDisplay ();
  Viewer viewer (source, std::move (state), title);
  viewer.run (keys);
}

#else

namespace {
const char* kNoVtk = "this build has no viewer (VTK's rendering modules or X11 were not found at configure time)";
}

bool
rendererBuilt ()
{
  return false;
}

bool
displayAvailable (std::string& reason)
{
  reason = kNoVtk;
  return false;
}

RgbImage
renderToImage (const Scene&, const ViewState&)
{
  throw MlwException (kNoVtk);
}

std::string
encodePng (const RgbImage&)
{
  throw MlwException (kNoVtk);
}

std::string
encodeJpeg (const RgbImage&, int)
{
  throw MlwException (kNoVtk);
}

RgbImage
decodePng (std::string_view bytes, const std::string& source)
{
  validatePng (bytes, source);
  throw MlwException (kNoVtk);
}

void
runInteractive (SceneSource&, ViewState, const std::string&, const std::vector<std::string>&)
{
  throw MlwException (kNoVtk);
}

#endif

RgbImage
renderTurntable (const Scene& scene, const ViewState& state, int views)
{
  const std::vector<double> azimuths = turntableAzimuths (views);
  if (static_cast<long> (state.width) * views > 16384)
    throw InvalidInputError ("--turntable " + std::to_string (views) + " pictures of " + std::to_string (state.width) +
                             " pixels: wider than 16384 in all (use a smaller --size)");
  RgbImage strip;
  strip.width = state.width * views;
  strip.height = state.height;
  strip.rgb.assign (static_cast<std::size_t> (strip.width) * strip.height * 3, 0);
  ViewState turned = state;
  for (int k = 0; k < views; ++k) {
    turned.azimuth_deg = azimuths[static_cast<std::size_t> (k)];
    const RgbImage picture = renderToImage (scene, turned);
    for (int y = 0; y < picture.height; ++y)
      std::copy_n (picture.rgb.begin () + 3 * static_cast<std::ptrdiff_t> (y) * picture.width, 3 * picture.width,
                   strip.rgb.begin () + 3 * (static_cast<std::ptrdiff_t> (y) * strip.width + k * picture.width));
  }
  return strip;
}

void
savePng (const std::string& path, const RgbImage& image)
{
  writeFileAtomically (path, encodePng (image));
}

ImageFormat
checkImagePath (const std::string& path)
{
  std::string extension = std::filesystem::path (path).extension ().string ();
  std::transform (extension.begin (), extension.end (), extension.begin (), [] (unsigned char c) { return std::tolower (c); });
  if (extension == ".png")
    return ImageFormat::Png;
  if (extension == ".jpg" || extension == ".jpeg")
    return ImageFormat::Jpeg;
  throw InvalidInputError (path + ": unknown image format '" + extension + "'; write .png or .jpg");
}

void
saveImage (const std::string& path, const RgbImage& image)
{
  writeFileAtomically (path, checkImagePath (path) == ImageFormat::Png ? encodePng (image) : encodeJpeg (image));
}

RgbImage
loadPng (const std::string& path)
{
  return decodePng (readFileBytes (path), path);
}

} // namespace view
} // namespace mlwave
} // namespace pcl
