#include "../parallel_for.h"
#include "../progress_reporter.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/bnd_io.h>
#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/lm3_io.h>
#include <pcl/mlwave/io/obj_io.h>
#include <pcl/mlwave/io/wrl_io.h>
#include <pcl/mlwave/synth/seeded_random.h>
#include <pcl/mlwave/synth/synthetic_dataset_config.h>
#include <pcl/mlwave/synth/synthetic_datasets.h>
#include <pcl/mlwave/synth/training_database.h>
#include <pcl/mlwave/synth/unseen_expressions.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

namespace pcl {
namespace mlwave {

namespace {
// Purposes of the random streams: each draws from its own seed derived from the user's, so that no two
// purposes share a stream (syntheticIdentityCoefficients uses stream (seed, identity index) directly).
constexpr std::uint64_t kFacialHairStreams = 0x5EED'0001'0000'0000ULL;
constexpr std::uint64_t kNoisyScanStreams = 0x5EED'0002'0000'0000ULL;
constexpr std::uint64_t kOccludedScanStreams = 0x5EED'0003'0000'0000ULL;
constexpr std::uint64_t kSequenceStreams = 0x5EED'0004'0000'0000ULL;
constexpr std::uint64_t kWideIdentityStreams = 0x5EED'0005'0000'0000ULL;
constexpr std::uint64_t kLandmarkNoiseStreams = 0x5EED'0006'0000'0000ULL;
constexpr std::uint64_t kScanFrameStreams = 0x5EED'0007'0000'0000ULL;

constexpr double kPi = 3.14159265358979323846;

std::uint64_t
purposeSeed (std::uint64_t seed, std::uint64_t purpose)
{
  return SeededRandom::stream (seed, purpose).next ();
}

std::string
number (double value)
{
  char buffer[32];
  const auto result = std::to_chars (buffer, buffer + sizeof (buffer), value);
  return std::string (buffer, result.ptr);
}

std::string
padded (int value, int width)
{
  char buffer[32];
  std::snprintf (buffer, sizeof (buffer), "%0*d", width, value);
  return buffer;
}

/** Rounds every coordinate to \a decimals decimals (mm), so that text files stay compact and every file that
  * repeats a position (a .bnd row, a .lm3 label) repeats exactly the number of the mesh. */
void
roundCoordinates (Eigen::Matrix3Xd& points, int decimals)
{
  if (decimals < 0)
    return;
  const double scale = std::pow (10.0, decimals);
  points = (points.array () * scale).round () / scale;
}

/** Writes files atomically and counts them. Thread-safe. */
class OutputWriter
{
public:
  explicit OutputWriter (std::string root) : root_ (std::move (root)) {}

  std::string
  path (const std::string& relative) const
  {
    return (std::filesystem::path (root_) / relative).string ();
  }

  void
  write (const std::string& relative, const std::string& bytes)
  {
    const std::filesystem::path full (path (relative));
    std::error_code error;
    std::filesystem::create_directories (full.parent_path (), error);
    if (error)
      throw FileError (full.parent_path ().string (), "cannot create directory: " + error.message ());
    writeFileAtomically (full.string (), bytes);
    files_ += 1;
    bytes_ += bytes.size ();
  }

  void
  fill (SyntheticRunSummary& summary) const
  {
    summary.files = files_.load ();
    summary.bytes = bytes_.load ();
  }

private:
  std::string root_;
  std::atomic<std::size_t> files_ {0};
  std::atomic<std::size_t> bytes_ {0};
};

void
checkRunOptions (const SyntheticRunOptions& options, const char* what)
{
  if (options.out_dir.empty ())
    throw InvalidInputError (std::string (what) + ": no output directory");
  if (options.count < 1)
    throw InvalidInputError (std::string (what) + ": count must be at least 1, got " + std::to_string (options.count));
  if (options.first_identity < 0)
    throw InvalidInputError (std::string (what) + ": first_identity must not be negative");
  if (options.decimals > 12)
    throw InvalidInputError (std::string (what) + ": decimals must be at most 12 (or -1 for exact doubles)");
}

/** identities.csv: one row per identity with its N(0, 1) coefficients. */
std::string
identitiesCsv (const std::vector<std::string>& names, const std::vector<int>& indices, std::uint64_t seed, int modes)
{
  std::string csv = "subject,identity_index";
  for (int k = 0; k < modes; ++k)
    csv += ",c" + padded (k, 3);
  csv += '\n';
  for (std::size_t i = 0; i < names.size (); ++i) {
    csv += names[i] + ',' + std::to_string (indices[i]);
    const Eigen::VectorXd coefficients = syntheticIdentityCoefficients (seed, indices[i], modes);
    for (int k = 0; k < modes; ++k)
      csv += ',' + number (coefficients[k]);
    csv += '\n';
  }
  return csv;
}

std::string
generationYaml (const std::string& set, const SyntheticRunOptions& options, const SyntheticFaceSource& source,
                const std::string& extra)
{
  std::string yaml = "# Written by mlw_synth; the same settings and seed give byte-identical files.\n";
  yaml += "set: " + set + "\n";
  yaml += "seed: " + std::to_string (options.seed) + "\n";
  yaml += "count: " + std::to_string (options.count) + "\n";
  yaml += "first_identity: " + std::to_string (options.first_identity) + "\n";
  yaml += "coupling: " + toString (source.generator->getCoupling ()) + "\n";
  yaml += "identity_modes: " + std::to_string (source.kit->numIdentityModes ()) + "\n";
  yaml += "face_region_vertices: " + std::to_string (source.kit->getNeutral ().numVertices ()) + "\n";
  yaml += "decimals: " + std::to_string (options.decimals) + "\n";
  return yaml + extra;
}

/** The 12 numbers of the 3 x 4 matrix of \a pose, row-major. */
std::string
poseNumbers (const Eigen::Affine3d& pose, const char* separator)
{
  std::string text;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      if (r + c > 0)
        text += separator;
      text += number (pose.matrix () (r, c));
    }
  return text;
}

/** Rotation angle of a similarity in degrees. */
double
rotationDegrees (const Eigen::Affine3d& pose, double scale)
{
  const Eigen::Matrix3d rotation = pose.linear () / scale;
  const double cosine = std::clamp (0.5 * (rotation.trace () - 1.0), -1.0, 1.0);
  return std::acos (cosine) * 180.0 / kPi;
}

Mesh
faceMesh (const SyntheticFaceSource& source, Eigen::Matrix3Xd vertices)
{
  Mesh mesh;
  mesh.vertices = std::move (vertices);
  mesh.faces = source.kit->getNeutral ().faces;
  return mesh;
}

double
secondsSince (std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// The source

SyntheticFaceSource
SyntheticFaceSource::load (const Paths& paths, ExpressionCoupling coupling, int identity_modes)
{
  SyntheticFaceSource source;
  source.recipes = ExpressionRecipes::load (paths.recipes);
  source.bnd_layout = BndLayout::load (paths.bnd_layout);
  source.bosphorus = loadLandmarkMapping (paths.bosphorus_landmarks);
  std::vector<std::string> template_names;
  for (const IctLandmark& landmark : ictLandmarks ())
    template_names.push_back (landmark.name);
  try {
    source.bosphorus.validateTemplateNames (template_names);
  }
  catch (const InvalidInputError& error) {
    throw FileError (paths.bosphorus_landmarks, error.what ());
  }
  const std::filesystem::path shapes (ictShapeDirectory (paths.ict_dir));
  std::error_code error;
  if (!std::filesystem::exists (shapes / "generic_neutral_mesh.obj.gz", error) &&
      !std::filesystem::exists (shapes / "generic_neutral_mesh.obj", error))
    throw FileError (paths.ict_dir, "ICT-FaceKit not found (no FaceXModel/generic_neutral_mesh.obj or .obj.gz)");
  IctFaceKit::Options options;
  options.identity_modes = identity_modes;
  // Every shape of the kit: the unseen evaluation expressions draw from all of them.
  options.expressions.clear ();
  source.kit = std::make_shared<const IctFaceKit> (IctFaceKit::load (paths.ict_dir, options));
  for (int vertex : source.bnd_layout.vertices ())
    if (vertex >= source.kit->getNeutral ().numVertices ())
      throw FileError (paths.bnd_layout, "vertex " + std::to_string (vertex) + " is outside the ICT face region");
  source.generator = std::make_shared<const FaceGenerator> (source.kit, coupling);
  return source;
}

LandmarkSet
SyntheticFaceSource::bosphorusLandmarks (const Eigen::Matrix3Xd& vertices) const
{
  LandmarkSet landmarks;
  for (const LandmarkMapping::Entry& entry : bosphorus.entries ()) {
    int vertex = -1;
    for (const IctLandmark& landmark : ictLandmarks ())
      if (landmark.name == entry.second)
        vertex = landmark.vertex;
    if (vertex < 0 || vertex >= vertices.cols ())
      throw InvalidInputError ("Bosphorus label '" + entry.first + "' has no vertex on this face");
    landmarks.add (entry.first, vertices.col (vertex), vertex);
  }
  return landmarks;
}

// ---------------------------------------------------------------------------------------------------------------
// Database

SyntheticRunSummary
generateDatabase (const SyntheticFaceSource& source, const DatabaseOptions& options)
{
  checkRunOptions (options, "database");
  const auto start = std::chrono::steady_clock::now ();
  const std::vector<std::string> labels = source.recipes.bu3dfeLabels ();
  const int modes = source.kit->numIdentityModes ();
  const std::size_t identities = static_cast<std::size_t> (options.count);
  std::vector<std::string> subjects;
  std::vector<int> indices;
  for (std::size_t i = 0; i < identities; ++i) {
    subjects.push_back (options.subject_prefix + padded (static_cast<int> (i) + 1, 4));
    indices.push_back (options.first_identity + static_cast<int> (i));
  }
  OutputWriter out (options.out_dir);
  detail::ProgressReporter bar (options.progress, "database", identities * labels.size (), "faces");
  detail::parallelFor<std::size_t> (identities, static_cast<unsigned> (std::max (0, options.threads)), [&] (std::size_t i) {
    const Eigen::VectorXd coefficients = syntheticIdentityCoefficients (options.seed, indices[i], modes);
    for (const std::string& label : labels) {
      const auto [code, fraction] = source.recipes.parseLabel (label);
      Mesh mesh = faceMesh (source, source.generator->face (coefficients, source.recipes.blendWeights (code, fraction)));
      roundCoordinates (mesh.vertices, options.decimals);
      const std::string stem = subjects[i] + "/" + subjects[i] + "_" + label + options.race_code + "_F3D";
      out.write (stem + ".wrl", formatWrl (mesh));
      out.write (stem + ".bnd", formatBnd (source.bnd_layout.landmarksOn (mesh.vertices)));
      bar.advance ();
    }
  });

  out.write ("identities.csv", identitiesCsv (subjects, indices, options.seed, modes));
  out.write ("generation.yaml",
             generationYaml ("database", options, source,
                             "expressions: " + std::to_string (labels.size ()) + "\nsubject_prefix: " +
                               options.subject_prefix + "\nrace_code: " + options.race_code + "\n"));
  std::string manifest = "mesh,landmarks,subject,identity_index,expression,code,level,fraction\n";
  for (std::size_t i = 0; i < identities; ++i)
    for (const std::string& label : labels) {
      const auto [code, fraction] = source.recipes.parseLabel (label);
      const std::string stem = subjects[i] + "/" + subjects[i] + "_" + label + options.race_code + "_F3D";
      const std::string name = code == "NE" ? std::string ("Neutral") : source.recipes.expression (code).name;
      manifest += stem + ".wrl," + stem + ".bnd," + subjects[i] + ',' + std::to_string (indices[i]) + ',' + name +
                  ',' + code + ',' + label.substr (2) + ',' + number (fraction) + '\n';
    }
  out.write ("manifest.csv", manifest);  // last: its presence says the set is complete

  SyntheticRunSummary summary;
  summary.items = identities * labels.size ();
  out.fill (summary);
  summary.seconds = secondsSince (start);
  return summary;
}

// ---------------------------------------------------------------------------------------------------------------
// Scans

std::string
toString (ScanSet set)
{
  return set == ScanSet::Noisy ? "noisy" : "occluded";
}

ScanSet
parseScanSet (const std::string& text)
{
  if (text == "noisy")
    return ScanSet::Noisy;
  if (text == "occluded")
    return ScanSet::Occluded;
  throw InvalidInputError ("unknown scan set '" + text + "' (expected noisy or occluded)");
}

namespace {
/** Bosphorus' name of a BU expression code. */
std::string
bosphorusExpression (const std::string& code)
{
  static const std::pair<const char*, const char*> names[] = {{"AN", "ANGER"}, {"DI", "DISGUST"}, {"FE", "FEAR"},
                                                              {"HA", "HAPPY"}, {"SA", "SADNESS"}, {"SU", "SURPRISE"}};
  for (const auto& [bu, bosphorus] : names)
    if (code == bu)
      return bosphorus;
  throw InvalidInputError ("no Bosphorus name for expression '" + code + "' (expected NE, AN, DI, FE, HA, SA or SU)");
}

std::string
upper (std::string text)
{
  for (char& c : text)
    c = static_cast<char> (std::toupper (static_cast<unsigned char> (c)));
  return text;
}

struct ScanRecord
{
  std::string stem;
  std::string code;
  double fraction = 0.0;
  std::string occlusion = "none";
  std::string nearest_label;
  bool facial_hair = false;
  double scale = 1.0;
  Eigen::Affine3d pose = Eigen::Affine3d::Identity ();
  Eigen::Index valid_points = 0;
  std::size_t landmarks = 0;
  std::size_t occluder_pixels = 0;
};
} // namespace

std::string
bosphorusScanName (int subject, const std::string& expression_code, const Occlusion* occlusion)
{
  const std::string prefix = "bs" + padded (subject, 3) + "_";
  if (occlusion)
    return prefix + "O_" + upper (toString (*occlusion)) + "_0";
  if (expression_code == "NE")
    return prefix + "N_N_0";
  return prefix + "E_" + bosphorusExpression (expression_code) + "_0";
}

SyntheticRunSummary
generateScans (const SyntheticFaceSource& source, const ScanSetOptions& options)
{
  checkRunOptions (options, "scans");
  const bool noisy = options.set == ScanSet::Noisy;
  const std::size_t per_subject = noisy ? options.expressions.size () : options.occlusions.size ();
  if (per_subject == 0)
    throw InvalidInputError (noisy ? "the noisy set needs at least one expression" : "the occluded set needs an occluder");
  if (!(options.intensity_min >= 0.0 && options.intensity_min <= options.intensity_max) ||
      !(options.mild_intensity_min >= 0.0 && options.mild_intensity_min <= options.mild_intensity_max))
    throw InvalidInputError ("scans: intensity ranges must satisfy 0 <= min <= max");
  if (!(options.landmark_noise >= 0.0) || !(options.wide_identity_fraction >= 0.0 && options.wide_identity_fraction <= 1.0) ||
      !(options.wide_identity_factor > 0.0))
    throw InvalidInputError ("scans: landmark_noise must be >= 0, wide_identity_fraction in [0, 1], wide_identity_factor > 0");
  const UnseenExpressions unseen (source.recipes, source.kit->expressionNames ());
  std::vector<std::string> checked = options.expressions;
  checked.insert (checked.end (), options.occluded_expressions.begin (), options.occluded_expressions.end ());
  for (const std::string& code : checked)
    if (code != "NE" && !UnseenExpressions::isKind (code)) {  // unknown codes fail before any work
      source.recipes.expression (code);
      bosphorusExpression (code);
    }
  // The generic displacement of every training label, to name the nearest one per scan.
  const std::vector<std::string> labels = source.recipes.bu3dfeLabels ();
  std::vector<Eigen::Matrix3Xd> label_deltas;
  for (const std::string& label : labels) {
    const auto [code, fraction] = source.recipes.parseLabel (label);
    label_deltas.push_back (source.generator->expressionDelta (source.recipes.blendWeights (code, fraction)));
  }
  const auto nearestLabel = [&] (const BlendWeights& weights) {
    const Eigen::Matrix3Xd delta = source.generator->expressionDelta (weights);
    std::size_t best = 0;
    for (std::size_t i = 1; i < labels.size (); ++i)
      if ((delta - label_deltas[i]).squaredNorm () < (delta - label_deltas[best]).squaredNorm ())
        best = i;
    return labels[best];
  };
  std::vector<std::string> mild_codes;
  for (const ExpressionRecipes::Expression& expression : source.recipes.expressions ())
    mild_codes.push_back (expression.code);

  const auto start = std::chrono::steady_clock::now ();
  const int modes = source.kit->numIdentityModes ();
  const std::size_t subjects = static_cast<std::size_t> (options.count);
  std::vector<std::string> names;
  std::vector<int> indices;
  std::vector<bool> facial_hair;
  for (std::size_t s = 0; s < subjects; ++s) {
    names.push_back ("bs" + padded (static_cast<int> (s), 3));
    indices.push_back (options.first_identity + static_cast<int> (s));
    SeededRandom hair = SeededRandom::stream (purposeSeed (options.seed, kFacialHairStreams), static_cast<std::uint64_t> (indices.back ()));
    facial_hair.push_back (noisy && hair.uniform () < options.facial_hair_fraction);
  }
  const std::uint64_t scan_seed = purposeSeed (options.seed, noisy ? kNoisyScanStreams : kOccludedScanStreams);

  OutputWriter out (options.out_dir);
  std::vector<ScanRecord> records (subjects * per_subject);
  detail::ProgressReporter bar (options.progress, noisy ? "noisy scans" : "occluded scans", records.size (), "scans");
  detail::parallelFor<std::size_t> (records.size (), static_cast<unsigned> (std::max (0, options.threads)), [&] (std::size_t item) {
    const std::size_t s = item / per_subject, k = item % per_subject;
    SeededRandom random = SeededRandom::stream (scan_seed, static_cast<std::uint64_t> (indices[s]) * 1024 + k);
    ScanRecord& record = records[item];
    std::optional<Occlusion> occlusion;
    BlendWeights blend;
    const auto drawExpression = [&] (const std::string& code) {
      record.code = code;
      if (UnseenExpressions::isKind (code)) {
        record.fraction = 1.0;
        blend = unseen.draw (code, random);
        return;
      }
      if (code != "NE")
        record.fraction = random.uniform (options.intensity_min, options.intensity_max);
      blend = source.recipes.blendWeights (record.code, record.fraction);
    };
    if (noisy)
      drawExpression (options.expressions[k]);
    else {
      occlusion = options.occlusions[k];
      record.occlusion = toString (*occlusion);
      record.code = "NE";
      if (!options.occluded_expressions.empty ())
        drawExpression (options.occluded_expressions[k % options.occluded_expressions.size ()]);
      else if (random.uniform () < options.mild_expression_probability) {
        record.code = mild_codes[static_cast<std::size_t> (random.uniform () * mild_codes.size ()) % mild_codes.size ()];
        record.fraction = random.uniform (options.mild_intensity_min, options.mild_intensity_max);
        blend = source.recipes.blendWeights (record.code, record.fraction);
      }
    }
    record.nearest_label = nearestLabel (blend);
    record.facial_hair = facial_hair[s];
    const std::string name = UnseenExpressions::isKind (record.code) && !occlusion
                               ? names[s] + "_CAU_" + record.code + "_" + std::to_string (k)
                               : bosphorusScanName (static_cast<int> (s), record.code, occlusion ? &*occlusion : nullptr);
    record.stem = names[s] + "/" + name;

    Eigen::VectorXd coefficients = syntheticIdentityCoefficients (options.seed, indices[s], modes);
    SeededRandom wide = SeededRandom::stream (purposeSeed (options.seed, kWideIdentityStreams), static_cast<std::uint64_t> (indices[s]));
    if (wide.uniform () < options.wide_identity_fraction)
      coefficients *= options.wide_identity_factor;
    const Mesh face = faceMesh (source, source.generator->face (coefficients, blend));
    ScanSettings settings = options.scan;
    settings.facial_hair = record.facial_hair;
    SimulatedScan scan = simulateScan (face, source.bosphorusLandmarks (face.vertices), occlusion, settings, random);
    roundCoordinates (scan.ground_truth.vertices, options.decimals);
    LandmarkSet visible;
    SeededRandom annotator =
      SeededRandom::stream (purposeSeed (options.seed, kLandmarkNoiseStreams), static_cast<std::uint64_t> (indices[s]) * 1024 + k);
    for (const Landmark& landmark : scan.landmarks) {
      Eigen::Vector3d position = scan.ground_truth.vertices.col (landmark.vertex_index);
      if (options.landmark_noise > 0.0) {
        for (int axis = 0; axis < 3; ++axis)
          position[axis] += annotator.normal (0.0, options.landmark_noise);
        Eigen::Matrix3Xd rounded = position;
        roundCoordinates (rounded, options.decimals);
        position = rounded.col (0);
      }
      visible.add (landmark.name, position);
    }
    scan.bnt.image_file = name + ".png";
    LandmarkSet exact;
    for (const Landmark& landmark : scan.landmarks)
      exact.add (landmark.name, scan.ground_truth.vertices.col (landmark.vertex_index));

    // The frame the scan is stored in: turned about the face's centre, then into the output unit.
    if (options.frame_max_yaw_deg > 0.0 || options.frame_max_pitch_deg > 0.0 || options.unit != LengthUnit::Millimetre) {
      SeededRandom frame_random =
        SeededRandom::stream (purposeSeed (options.seed, kScanFrameStreams), static_cast<std::uint64_t> (indices[s]) * 1024 + k);
      const double yaw = frame_random.uniform (-options.frame_max_yaw_deg, options.frame_max_yaw_deg);
      const double pitch = frame_random.uniform (-options.frame_max_pitch_deg, options.frame_max_pitch_deg);
      const Eigen::Vector3d centre = scan.ground_truth.vertices.rowwise ().mean ();
      const double unit_scale = 1.0 / millimetresPer (options.unit);
      Eigen::Affine3d frame = Eigen::Affine3d::Identity ();
      frame.scale (unit_scale);
      frame.translate (centre);
      frame.rotate (Eigen::AngleAxisd (yaw * kPi / 180.0, Eigen::Vector3d::UnitY ()));
      frame.rotate (Eigen::AngleAxisd (pitch * kPi / 180.0, Eigen::Vector3d::UnitX ()));
      frame.translate (-centre);
      for (Eigen::Index p = 0; p < scan.bnt.numPixels (); ++p)
        if (scan.bnt.isValid (p)) {
          const Eigen::Vector3d point = frame * Eigen::Vector3d (scan.bnt.x[p], scan.bnt.y[p], scan.bnt.z[p]);
          scan.bnt.x[p] = point.x ();
          scan.bnt.y[p] = point.y ();
          scan.bnt.z[p] = point.z ();
        }
      const auto moved = [&] (const LandmarkSet& landmarks) {
        LandmarkSet result;
        for (const Landmark& landmark : landmarks) {
          Eigen::Matrix3Xd position = frame * landmark.position;
          roundCoordinates (position, options.decimals);
          result.add (landmark.name, position.col (0), landmark.vertex_index);
        }
        return result;
      };
      visible = moved (visible);
      exact = moved (exact);
      scan.ground_truth.vertices = frame * scan.ground_truth.vertices;
      roundCoordinates (scan.ground_truth.vertices, options.decimals);
      scan.pose = frame * scan.pose;
      scan.scale *= unit_scale;
    }

    out.write (record.stem + ".bnt", formatBnt (scan.bnt));
    out.write (record.stem + ".lm3", formatLm3 (visible));
    if (options.true_landmarks)
      out.write (record.stem + "_gt.lm3", formatLm3 (exact));
    out.write (record.stem + "_gt.obj", formatObj (scan.ground_truth));
    record.scale = scan.scale;
    record.pose = scan.pose;
    record.valid_points = scan.bnt.numValid ();
    record.landmarks = visible.size ();
    record.occluder_pixels = scan.occluder_pixels;
    bar.advance ();
  });

  out.write ("identities.csv", identitiesCsv (names, indices, options.seed, modes));
  std::string extra = "scan_set: " + toString (options.set) + "\n";
  extra += "depth_sigma: " + number (options.scan.noise.depth_sigma) + "\n";
  extra += "max_rotation_deg: " + number (options.scan.max_rotation_deg) + "\n";
  extra += "target_valid_points: " + std::to_string (options.scan.target_valid_points) + "\n";
  extra += "landmark_noise: " + number (options.landmark_noise) + "\n";
  extra += "frame_max_yaw_deg: " + number (options.frame_max_yaw_deg) + "\n";
  extra += "frame_max_pitch_deg: " + number (options.frame_max_pitch_deg) + "\n";
  extra += "unit: " + toString (options.unit) + "\n";
  extra += "wide_identity_fraction: " + number (options.wide_identity_fraction) + "\n";
  out.write ("generation.yaml", generationYaml ("scans", options, source, extra));
  std::string manifest = "scan,landmarks,ground_truth,subject,identity_index,expression,fraction,occlusion,facial_hair,"
                         "valid_points,visible_landmarks,occluder_pixels,scale,rotation_deg,"
                         "m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,nearest_label\n";
  for (std::size_t item = 0; item < records.size (); ++item) {
    const ScanRecord& record = records[item];
    const std::size_t s = item / per_subject;
    manifest += record.stem + ".bnt," + record.stem + ".lm3," + record.stem + "_gt.obj," + names[s] + ',' +
                std::to_string (indices[s]) + ',' + record.code + ',' + number (record.fraction) + ',' + record.occlusion +
                ',' + (record.facial_hair ? "1" : "0") + ',' + std::to_string (record.valid_points) + ',' +
                std::to_string (record.landmarks) + ',' + std::to_string (record.occluder_pixels) + ',' +
                number (record.scale) + ',' + number (rotationDegrees (record.pose, record.scale)) + ',' +
                poseNumbers (record.pose, ",") + ',' + record.nearest_label + '\n';
  }
  out.write ("manifest.csv", manifest);

  SyntheticRunSummary summary;
  summary.items = records.size ();
  out.fill (summary);
  summary.seconds = secondsSince (start);
  return summary;
}

// ---------------------------------------------------------------------------------------------------------------
// Sequences

namespace {
struct SequencePlan
{
  std::string subject;
  int identity_index = 0;
  std::string code;
  std::string folder;            ///< BU-4DFE expression folder, e.g. "Happy"
  std::uint64_t frame_seed = 0;  ///< frame f draws from SeededRandom::stream (frame_seed, f)
  std::unique_ptr<ExpressionTimeline> timeline;
  std::unique_ptr<HeadMotion> motion;
  Eigen::Affine3d start_pose = Eigen::Affine3d::Identity ();
  double scale = 1.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero ();
  Eigen::VectorXd coefficients;
  bool unseen = false;           ///< an unseen kind: apex drawn for this sequence
  BlendWeights apex;
  std::unique_ptr<FacialActivity> activity;  ///< blinks and speech (null when both are off)
};

/** "MIX" -> "Mix": the folder of an unseen kind's sequences. */
std::string
kindFolder (const std::string& kind)
{
  std::string folder = kind;
  for (std::size_t k = 1; k < folder.size (); ++k)
    folder[k] = static_cast<char> (std::tolower (static_cast<unsigned char> (folder[k])));
  return folder;
}

struct FrameRecord
{
  double intensity = 0.0;
  Eigen::Affine3d pose = Eigen::Affine3d::Identity ();
  Eigen::Index valid_points = 0;
  int landmarks_on_vertices = 0;
};

/** The row of each landmark: the nearest frame vertex within \a reach (mm), else -1. */
LandmarkSet
bndOnFrame (const LandmarkSet& truth, const Eigen::Matrix3Xd& frame_vertices, double reach, int& matched)
{
  LandmarkSet rows;
  matched = 0;
  for (const Landmark& landmark : truth) {
    Eigen::Index nearest = -1;
    double best = reach * reach;
    for (Eigen::Index v = 0; v < frame_vertices.cols (); ++v) {
      const double distance = (frame_vertices.col (v) - landmark.position).squaredNorm ();
      if (distance <= best)
        best = distance, nearest = v;
    }
    matched += nearest >= 0;
    rows.add (landmark.name, landmark.position, static_cast<int> (nearest));
  }
  return rows;
}
} // namespace

std::string
toString (SequenceOptions::LandmarkFrames frames)
{
  switch (frames) {
    case SequenceOptions::LandmarkFrames::All: return "all";
    case SequenceOptions::LandmarkFrames::First: return "first";
    case SequenceOptions::LandmarkFrames::None: return "none";
  }
  return "all";
}

SequenceOptions::LandmarkFrames
parseLandmarkFrames (const std::string& text)
{
  for (SequenceOptions::LandmarkFrames frames : {SequenceOptions::LandmarkFrames::All, SequenceOptions::LandmarkFrames::First,
                                                 SequenceOptions::LandmarkFrames::None})
    if (text == toString (frames))
      return frames;
  throw InvalidInputError ("landmark_frames must be all, first or none, not '" + text + "'");
}

SyntheticRunSummary
generateSequences (const SyntheticFaceSource& source, const SequenceOptions& options)
{
  checkRunOptions (options, "sequences");
  if (options.expressions.empty ())
    throw InvalidInputError ("sequences: no expressions");
  if (!(options.fps > 0.0))
    throw InvalidInputError ("sequences: fps must be positive");
  if (!(options.blinks_per_minute >= 0.0))
    throw InvalidInputError ("sequences: blinks_per_minute must be >= 0");
  const UnseenExpressions unseen (source.recipes, source.kit->expressionNames ());
  for (const std::string& code : options.expressions)
    if (!UnseenExpressions::isKind (code))
      source.recipes.expression (code);  // unknown codes fail before any work
  const auto start = std::chrono::steady_clock::now ();
  const int modes = source.kit->numIdentityModes ();
  const std::uint64_t sequence_seed = purposeSeed (options.seed, kSequenceStreams);

  std::vector<std::string> subjects;
  std::vector<int> indices;
  std::vector<SequencePlan> plans;
  for (int s = 0; s < options.count; ++s) {
    subjects.push_back (options.subject_prefix + padded (s + 1, 3));
    indices.push_back (options.first_identity + s);
    const Eigen::VectorXd coefficients = syntheticIdentityCoefficients (options.seed, indices.back (), modes);
    const Eigen::Vector3d centre = source.kit->identityShape (coefficients).rowwise ().mean ();
    for (std::size_t e = 0; e < options.expressions.size (); ++e) {
      SequencePlan plan;
      plan.subject = subjects.back ();
      plan.identity_index = indices.back ();
      plan.unseen = UnseenExpressions::isKind (options.expressions[e]);
      plan.code = plan.unseen ? options.expressions[e] : source.recipes.expression (options.expressions[e]).code;
      plan.folder = plan.unseen ? kindFolder (plan.code) : source.recipes.expression (plan.code).name;
      SeededRandom random = SeededRandom::stream (sequence_seed, static_cast<std::uint64_t> (plan.identity_index) * 1024 + e);
      plan.timeline = std::make_unique<ExpressionTimeline> (options.frames, random);
      plan.motion = std::make_unique<HeadMotion> (options.head_motion, random, options.fps);
      plan.start_pose = randomScanPose (centre, options.scan, random, plan.scale);
      plan.frame_seed = random.next ();
      // Drawn after everything above, so that the sequences without them stay as they were.
      if (plan.unseen)
        plan.apex = unseen.draw (plan.code, random);
      if (options.blinks_per_minute > 0.0 || options.speech)
        plan.activity = std::make_unique<FacialActivity> (options.frames, options.fps, options.blinks_per_minute,
                                                          options.speech, random);
      plan.centre = centre;
      plan.coefficients = coefficients;
      plans.push_back (std::move (plan));
    }
  }

  const std::size_t frames = static_cast<std::size_t> (options.frames);
  std::vector<FrameRecord> records (plans.size () * frames);
  OutputWriter out (options.out_dir);
  detail::ProgressReporter bar (options.progress, "sequences", records.size (), "frames");
  detail::parallelFor<std::size_t> (records.size (), static_cast<unsigned> (std::max (0, options.threads)), [&] (std::size_t item) {
    const SequencePlan& plan = plans[item / frames];
    const int f = static_cast<int> (item % frames);
    FrameRecord& record = records[item];
    SeededRandom random = SeededRandom::stream (plan.frame_seed, static_cast<std::uint64_t> (f));
    record.intensity = plan.timeline->intensity (f);
    BlendWeights blend;
    if (plan.unseen)
      for (const auto& [shape, weight] : plan.apex)
        blend[shape] = weight * record.intensity;
    else
      blend = source.recipes.blendWeights (plan.code, record.intensity);
    if (plan.activity)
      blend = FacialActivity::combine (std::move (blend), plan.activity->weights (f));
    const Mesh face = faceMesh (source, source.generator->face (plan.coefficients, blend));
    record.pose = plan.motion->pose (f, plan.start_pose * plan.centre) * plan.start_pose;
    SimulatedScan scan = scanPosedFace (face, source.bosphorusLandmarks (face.vertices), record.pose, plan.scale,
                                        std::nullopt, options.scan, random);
    Mesh frame = bntToMesh (scan.bnt, true);
    frame.texcoords.resize (2, 0);  // no texture image is written
    frame.texcoord_faces = PolygonList ();
    roundCoordinates (frame.vertices, options.decimals);
    roundCoordinates (scan.ground_truth.vertices, options.decimals);
    const LandmarkSet truth = source.bnd_layout.landmarksOn (scan.ground_truth.vertices);

    const std::string relative = plan.subject + "/" + plan.folder + "/" + padded (f, 3);
    out.write (relative + ".wrl", formatWrl (frame));
    const LandmarkSet on_frame = bndOnFrame (truth, frame.vertices, 2.0, record.landmarks_on_vertices);
    if (options.landmark_frames == SequenceOptions::LandmarkFrames::All ||
        (options.landmark_frames == SequenceOptions::LandmarkFrames::First && f == 0))
      out.write ("landmarks/" + relative + ".bnd", formatBnd (on_frame));
    out.write ("ground_truth/" + relative + ".obj", formatObj (scan.ground_truth));
    record.valid_points = frame.numVertices ();
    bar.advance ();
  });

  std::string manifest = "subject,identity_index,expression,code,frames,fps,onset_start,apex_start,offset_start,"
                         "offset_end,scale,frames_dir,landmarks_dir,ground_truth_dir\n";
  for (std::size_t p = 0; p < plans.size (); ++p) {
    const SequencePlan& plan = plans[p];
    const std::string relative = plan.subject + "/" + plan.folder;
    std::string yaml = "# One synthetic BU-4DFE-style sequence written by mlw_synth.\n";
    yaml += "subject: " + plan.subject + "\nidentity_index: " + std::to_string (plan.identity_index) + "\n";
    yaml += "expression: " + plan.folder + "\ncode: " + plan.code + "\n";
    yaml += "frames: " + std::to_string (options.frames) + "\nfps: " + number (options.fps) + "\n";
    yaml += "timeline: {onset_start: " + std::to_string (plan.timeline->onsetStart ()) +
            ", apex_start: " + std::to_string (plan.timeline->apexStart ()) +
            ", offset_start: " + std::to_string (plan.timeline->offsetStart ()) +
            ", offset_end: " + std::to_string (plan.timeline->offsetEnd ()) + "}\n";
    yaml += "scale: " + number (plan.scale) + "\n";
    if (plan.unseen) {
      yaml += "apex: {";
      for (auto it = plan.apex.begin (); it != plan.apex.end (); ++it)
        yaml += (it == plan.apex.begin () ? "" : ", ") + it->first + ": " + number (it->second);
      yaml += "}\n";
    }
    if (plan.activity && !plan.activity->blinkTimes ().empty ()) {
      yaml += "blink_seconds: [";
      for (std::size_t b = 0; b < plan.activity->blinkTimes ().size (); ++b)
        yaml += (b ? ", " : "") + number (plan.activity->blinkTimes ()[b]);
      yaml += "]\n";
    }
    yaml += "# pose: the 3 x 4 similarity face model -> scan coordinates, row-major\n";
    yaml += "per_frame:\n";
    for (std::size_t f = 0; f < frames; ++f) {
      const FrameRecord& record = records[p * frames + f];
      yaml += "  - {frame: " + std::to_string (f) + ", intensity: " + number (record.intensity) +
              ", valid_points: " + std::to_string (record.valid_points) +
              ", landmarks_on_vertices: " + std::to_string (record.landmarks_on_vertices) +
              ", pose: [" + poseNumbers (record.pose, ", ") + "]}\n";
    }
    out.write ("ground_truth/" + relative + "/sequence.yaml", yaml);
    manifest += plan.subject + ',' + std::to_string (plan.identity_index) + ',' + plan.folder + ',' + plan.code + ',' +
                std::to_string (options.frames) + ',' + number (options.fps) + ',' +
                std::to_string (plan.timeline->onsetStart ()) + ',' + std::to_string (plan.timeline->apexStart ()) + ',' +
                std::to_string (plan.timeline->offsetStart ()) + ',' + std::to_string (plan.timeline->offsetEnd ()) +
                ',' + number (plan.scale) + ',' + relative + ",landmarks/" + relative + ",ground_truth/" + relative + '\n';
  }
  out.write ("identities.csv", identitiesCsv (subjects, indices, options.seed, modes));
  std::string extra = "frames: " + std::to_string (options.frames) + "\nfps: " + number (options.fps) + "\n";
  extra += "depth_sigma: " + number (options.scan.noise.depth_sigma) + "\n";
  extra += "target_valid_points: " + std::to_string (options.scan.target_valid_points) + "\n";
  if (options.blinks_per_minute > 0.0 || options.speech || options.landmark_frames != SequenceOptions::LandmarkFrames::All)
    extra += "blinks_per_minute: " + number (options.blinks_per_minute) + "\nspeech: " +
             (options.speech ? "true" : "false") + "\nlandmark_frames: " + toString (options.landmark_frames) + "\n";
  if (options.blinks_per_minute > 0.0 || options.speech || options.landmark_frames != SequenceOptions::LandmarkFrames::All)
    extra += "blinks_per_minute: " + number (options.blinks_per_minute) + "\nspeech: " +
             (options.speech ? "true" : "false") + "\nlandmark_frames: " + toString (options.landmark_frames) + "\n";
  out.write ("generation.yaml", generationYaml ("sequences", options, source, extra));
  out.write ("manifest.csv", manifest);

  SyntheticRunSummary summary;
  summary.items = records.size ();
  out.fill (summary);
  summary.seconds = secondsSince (start);
  return summary;
}

} // namespace mlwave
} // namespace pcl
