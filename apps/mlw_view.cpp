// mlw_view: looks at scans, fits and sequences (the fit coloured by its distance to the data), and explores the
// model's shape space; in a window, or rendered offscreen to a PNG or JPEG.
#include "app_support.h"
#include "view/render.h"
#include "view/scene.h"
#include "view/sequence.h"
#include "view/shape_explorer.h"

#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/model_io.h>

#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>

using namespace pcl::mlwave;

namespace {

struct Flags
{
  view::SceneFiles files;
  std::string sequence;
  int frame = 0;
  bool frame_given = false;
  std::string model;
  bool model_given = false;
  std::vector<std::string> faces;
  std::pair<int, double> identity {1, 0.0};
  bool identity_given = false;
  std::pair<int, double> expression {1, 0.0};
  bool expression_given = false;
  std::string screenshot;
  int turntable = 0;
  std::string camera = "front";
  std::string shading = "smooth";
  bool side_by_side = false;
  std::pair<double, double> range {0.0, 5.0};
  std::pair<int, int> size {1024, 768};
  std::vector<std::string> hide;
  std::string keys;
};

/** The shipped table from a data set's landmark names to the template's, chosen by the landmark file's format. */
std::string
defaultLandmarkMap (const std::string& landmarks)
{
  const std::string extension = formatExtension (landmarks);
  const char* table = extension == ".lm3" ? "launch_configs/landmarks/bosphorus.yaml"
                      : extension == ".bnd" ? "launch_configs/landmarks/bu3dfe_bnd.yaml"
                                            : nullptr;
  if (!table)
    return "";
  const std::string path = mlw_app::dataFile (table);
  std::error_code error;
  return std::filesystem::is_regular_file (path, error) ? path : "";
}

/** The shape-space explorer: a model and nothing else to show. */
bool
explorerMode (const Flags& flags)
{
  return flags.model_given && flags.files.fit.empty () && flags.files.scan.empty () && flags.sequence.empty ();
}

view::ViewState
viewState (const Flags& flags)
{
  view::ViewState state;
  state.width = flags.size.first;
  state.height = flags.size.second;
  state.camera = view::parseCameraView (flags.camera);
  state.shading = flags.shading == "flat" ? view::Shading::Flat
                  : flags.shading == "wireframe" ? view::Shading::Wireframe
                                                 : view::Shading::Smooth;
  state.side_by_side = flags.side_by_side;
  state.range_min = flags.range.first;
  state.range_max = flags.range.second;
  for (const std::string& layer : flags.hide) {
    if (layer == "scan")
      state.show_scan = false;
    else if (layer == "fit")
      state.show_fit = false;
    else if (layer == "landmarks")
      state.show_landmarks = false;
    else if (layer == "bar")
      state.show_scalar_bar = false;
    else if (layer == "caption")
      state.show_caption = false;
    else if (layer == "histogram")
      state.show_histogram = false;
  }
  state.validate ();
  return state;
}

std::unique_ptr<view::SceneSource>
makeSource (const Flags& flags, std::string& title)
{
  const bool explorer = explorerMode (flags);
  if ((flags.identity_given || flags.expression_given) && !explorer)
    throw InvalidInputError ("--identity and --expression set the explorer's weights: give --model without --fit, "
                             "--scan or --sequence");
  if (flags.frame_given && flags.sequence.empty ())
    throw InvalidInputError ("--frame picks a frame of a --sequence");
  if (!flags.faces.empty () && !explorer)
    throw InvalidInputError ("--faces gives the explorer its directions: give --model without --fit, --scan or --sequence");

  std::shared_ptr<const MultilinearWaveletModel> model;
  if (flags.model_given)
    model = std::make_shared<const MultilinearWaveletModel> (loadModel (flags.model));

  if (!flags.sequence.empty ()) {
    const view::SceneFiles& f = flags.files;
    if (!f.fit.empty () || !f.scan.empty () || !f.landmarks.empty () || !f.fit_landmarks.empty ())
      throw InvalidInputError ("--sequence shows a folder of frames on its own (with NNN.landmarks.txt beside them): "
                               "leave out --scan, --fit and the landmark files (--ground-truth takes a folder)");
    auto sequence = std::make_unique<view::SequenceSource> (flags.sequence);
    if (!f.ground_truth.empty ())
      sequence->setGroundTruth (f.ground_truth);
    if (flags.frame_given)
      sequence->selectFrame (flags.frame);
    title = "mlw_view: " + flags.sequence;
    return sequence;
  }
  if (explorer) {
    if (!flags.files.landmarks.empty () || !flags.files.ground_truth.empty () || !flags.files.fit_landmarks.empty ())
      throw InvalidInputError ("the explorer shows the model alone: --landmarks, --fit-landmarks and --ground-truth "
                               "need a --fit");
    auto explorer_source =
        std::make_unique<view::ShapeExplorer> (model, std::filesystem::path (flags.model).filename ().string ());
    if (!flags.faces.empty ()) {
      std::vector<view::ExplorerFace> faces;
      for (const std::string& path : flags.faces) {
        const FitWeights weights = loadFitWeights (path);
        std::string name = std::filesystem::path (path).filename ().string ();
        for (const char* suffix : {".gz", ".txt", ".weights"})
          if (name.size () > std::strlen (suffix) && name.compare (name.size () - std::strlen (suffix), std::string::npos, suffix) == 0)
            name.resize (name.size () - std::strlen (suffix));
        faces.push_back ({name, weights.identity, weights.expression});
      }
      explorer_source->setFaces (std::move (faces));
    }
    if (flags.identity_given)
      explorer_source->setIdentity (flags.identity.first - 1, flags.identity.second);
    if (flags.expression_given)
      explorer_source->setExpression (flags.expression.first - 1, flags.expression.second);
    title = "mlw_view: " + flags.model;
    return explorer_source;
  }
  view::SceneFiles files = flags.files;
  if (files.landmark_map.empty () && !files.landmarks.empty ())
    files.landmark_map = defaultLandmarkMap (files.landmarks);
  title = "mlw_view: " + (files.fit.empty () ? files.scan : files.fit);
  return std::make_unique<view::StaticSceneSource> (view::loadScene (files, model.get ()));
}

} // namespace

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_view: look at a scan and its fit (coloured by distance), a tracked sequence, or the model's "
                "shape space; in a window, or offscreen into a PNG (--screenshot)",
                "mlw_view"};
  app.footer (std::string ("Keys in the window (h shows them):\n") + view::helpText ({}) +
              "\nsequences: space play/pause, Left/Right step, Home/End first/last\n"
              "explorer: j/J k/K choose the identity/expression component, i/I e/E move it, 0 the mean face\n\n"
              "Needs an X display, offscreen too: on a machine without one use\n"
              "  xvfb-run -a -s \"-screen 0 1280x1024x24\" mlw_view ...\n" +
              mlw_app::standardFooter ());
  Flags flags;
  app.add_option ("--scan", flags.files.scan, "scan or point cloud (.bnt .wrl .obj .ply .off .pcd .stl, .gz too)");
  app.add_option ("--fit", flags.files.fit, "fitted mesh, coloured by its distance to the ground truth or the scan");
  app.add_option ("--ground-truth", flags.files.ground_truth,
                  "reference surface the fit's colours measure to; with --sequence a folder of per-frame ones "
                  "(NNN.obj, as mlw_synth's ground_truth/F001/Happy)");
  app.add_option ("--landmarks", flags.files.landmarks, "data landmarks (.lm3 .bnd .txt), drawn magenta");
  app.add_option ("--fit-landmarks", flags.files.fit_landmarks, "model landmarks of the fit (.txt), drawn white");
  mlw_app::addLandmarkMappingOption (app, flags.files.landmark_map,
                                     "YAML table from data to fit landmark names for the pair lines (default: the "
                                     "shipped Bosphorus or BU-3DFE table for .lm3 or .bnd, used when no names match)");
  app.add_option ("--landmark-map", flags.files.landmark_map, "the spelling before --landmark-mapping")->group ("");
  app.add_option ("--sequence", flags.sequence, "folder of per-frame meshes (000.obj, 001.obj, ...) and frames.csv");
  app.add_option ("--frame", flags.frame, "sequence frame number to show first (default: the first frame)")
    ->check (mlw_app::atLeast (0));
  mlw_app::addModelOption (app, flags.model,
                           "model file (default " + mlw_app::dataFile ("models/default.mlw.gz") +
                             "); without --fit: the shape-space explorer")
    ->expected (0, 1);
  app.add_option ("--faces", flags.faces,
                  "explorer: weights files of faces (mlw_fit's BASE.weights.txt) whose identities and expressions "
                  "become the directions, so that every slider position is a face (key n: a random blend)");
  app.add_option ("--identity", flags.identity,
                  "explorer: identity component J (1..rank) at T standard deviations; with --faces towards face J, "
                  "T = 1 its identity");
  app.add_option ("--expression", flags.expression, "explorer: expression component J at T standard deviations "
                                                    "(with --faces: towards face J's expression)");
  mlw_app::addThreadsOption (app, flags.files.threads, "threads of the fit's distances to a surface (0: all cores)");
  app.add_option ("--screenshot", flags.screenshot, "render offscreen into this .png or .jpg file and exit (no window)");
  app.add_option ("--turntable", flags.turntable,
                  "with --screenshot: N pictures side by side in one image, the camera turned from the face's right "
                  "(-90 degrees) to its left (+90), evenly (the front among them for an odd N; 1 .. 36)")
    ->check (CLI::Range (1, view::kMaxTurntableViews));
  app.add_option ("--camera", flags.camera, "view from front (+z), left (+x, the face's left) or right")
    ->check (CLI::IsMember ({"front", "left", "right"}));
  app.add_option ("--shading", flags.shading, "smooth, flat or wireframe")
    ->check (CLI::IsMember ({"smooth", "flat", "wireframe"}));
  app.add_flag ("--side-by-side", flags.side_by_side, "scan on the left, fit on the right (one camera)");
  app.add_option ("--range", flags.range, "colour range MIN MAX in mm (default 0 5; explorer 0 15)");
  app.add_option ("--size", flags.size, "window or image size W H in pixels (default 1024 768)");
  app.add_option ("--hide", flags.hide, "layers to start hidden: scan fit landmarks bar caption histogram")
    ->check (CLI::IsMember ({"scan", "fit", "landmarks", "bar", "caption", "histogram"}));
  app.add_option ("--tau", flags.files.tau_mm, "mm: the caption counts the fit's vertices farther than this (default 10, "
                                               "mlw_fit's max_correspondence_distance)")
    ->check (CLI::PositiveNumber);
  app.add_option ("--keys", flags.keys,
                  "keys pressed at start, comma-separated keysyms (e.g. Right,Right,m); with --screenshot they "
                  "set up the picture");
  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;
  flags.model_given = app.count ("--model") > 0;
  flags.frame_given = app.count ("--frame") > 0;
  flags.identity_given = app.count ("--identity") > 0;
  flags.expression_given = app.count ("--expression") > 0;
  if (flags.model_given && flags.model.empty ())
    flags.model = mlw_app::dataFile ("models/default.mlw.gz");

  return mlw_app::run ("mlw_view", [&] {
    if (explorerMode (flags) && app.count ("--range") == 0)
      flags.range.second = view::ShapeExplorer::kSuggestedRangeMax;
    if (!flags.screenshot.empty ())
      view::checkImagePath (flags.screenshot);  // before anything is loaded or drawn
    if (flags.turntable > 0 && flags.screenshot.empty ())
      throw InvalidInputError ("--turntable makes one picture strip: give --screenshot FILE.png");
    view::ViewState state = viewState (flags);
    std::string title;
    std::unique_ptr<view::SceneSource> source = makeSource (flags, title);
    const std::vector<std::string> keys = view::splitKeys (flags.keys);
    if (!flags.screenshot.empty ()) {
      view::applyKeys (keys, state, *source);
      state.status.clear ();
      const view::RgbImage image = flags.turntable > 0 ? view::renderTurntable (source->scene (), state, flags.turntable)
                                                       : view::renderToImage (source->scene (), state);
      view::saveImage (flags.screenshot, image);
      std::cout << "mlw_view: wrote " << flags.screenshot << " (" << image.width << " x " << image.height << ")\n";
      return 0;
    }
    view::runInteractive (*source, state, title, keys);
    return 0;
  });
}
