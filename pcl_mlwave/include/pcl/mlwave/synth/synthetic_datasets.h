#pragma once

#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/template/occlusion.h>
#include <pcl/mlwave/common/progress.h>
#include <pcl/mlwave/synth/bnd_layout.h>
#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/synth/ict_face_kit.h>
#include <pcl/mlwave/synth/motion_sequence.h>
#include <pcl/mlwave/synth/scan_simulator.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief Everything the synthetic data sets are made from: the ICT-FaceKit, the face generator, the
  * expression recipes, the 83 BU .bnd rows on the ICT face and the Bosphorus labels -> template landmarks. */
struct SyntheticFaceSource
{
  IctFaceKit::ConstPtr kit;
  std::shared_ptr<const FaceGenerator> generator;
  ExpressionRecipes recipes;
  BndLayout bnd_layout;
  LandmarkMapping bosphorus;

  /** \brief Where the parts come from (the tables are YAML files under launch_configs/). */
  struct Paths
  {
    std::string ict_dir;
    std::string recipes;               ///< launch_configs/synth/expressions.yaml
    std::string bnd_layout;            ///< launch_configs/synth/bu3dfe_83_on_ict.yaml
    std::string bosphorus_landmarks;   ///< launch_configs/landmarks/bosphorus.yaml
  };

  /** \brief Loads the tables, then the ICT face region (the first \a identity_modes identity modes, only the
    * expression shapes the recipes use). Throws FileError for a missing or malformed file, naming it (a missing
    * ICT-FaceKit says so). */
  static SyntheticFaceSource
  load (const Paths& paths, ExpressionCoupling coupling = ExpressionCoupling::IdentityDependent, int identity_modes = 100);

  /** \brief The 22 Bosphorus-labelled landmarks (table order) on \a vertices of the face region: each the
    * vertex of its template landmark (ictLandmarks ()), with that vertex index. */
  LandmarkSet bosphorusLandmarks (const Eigen::Matrix3Xd& vertices) const;
};

/** \brief Settings every generator shares. */
struct SyntheticRunOptions
{
  std::string out_dir;
  std::uint64_t seed = 2014;
  int count = 1;                 ///< identities (database, scans) or subjects (sequences)
  int first_identity = 0;        ///< index of the first identity drawn for \a seed (syntheticIdentityCoefficients)
  int threads = 0;               ///< 0 = all hardware threads; the output does not depend on it
  int decimals = 4;              ///< text files round coordinates to this many decimals (mm); -1 = exact doubles
  ProgressCallback progress;     ///< told of each item written (empty: nothing reported)
};

/** \brief What a generator wrote. */
struct SyntheticRunSummary
{
  std::size_t items = 0;         ///< faces, scans or frames
  std::size_t files = 0;
  std::size_t bytes = 0;
  double seconds = 0.0;
};

/** \brief A BU-3DFE-shaped training database. */
struct DatabaseOptions : SyntheticRunOptions
{
  DatabaseOptions () { count = 100; }
  std::string subject_prefix = "F";  ///< BU-3DFE names subjects F0001 / M0001
  std::string race_code = "WH";      ///< the two letters after the expression in BU-3DFE names
};

/** \brief Writes \a options.count identities x the 25 BU-3DFE expressions of \a source.recipes in the BU-3DFE
  * layout: OUT/F0001/F0001_HA03WH_F3D.wrl (the ICT face region, quads) and .bnd (83 rows: vertex index and
  * position of that vertex in the .wrl), plus OUT/identities.csv (the N(0,1) coefficients), OUT/generation.yaml
  * and, last, OUT/manifest.csv (one row per file pair with identity and expression labels). Identity i is
  * syntheticIdentityCoefficients (seed, first_identity + i). */
SyntheticRunSummary
generateDatabase (const SyntheticFaceSource& source, const DatabaseOptions& options);

/** \brief The two Bosphorus-shaped test sets of the paper. */
enum class ScanSet { Noisy, Occluded };

/** \brief "noisy" or "occluded". */
std::string toString (ScanSet set);
/** \brief Parses toString's names; throws InvalidInputError otherwise. */
ScanSet parseScanSet (const std::string& text);

/** \brief Bosphorus-shaped test scans of held-out identities (first_identity 100000 by default, far from any
  * database index). */
struct ScanSetOptions : SyntheticRunOptions
{
  ScanSetOptions () { count = 20; first_identity = 100000; scan.target_valid_points = 38500; }
  ScanSet set = ScanSet::Noisy;
  ScanSettings scan;                                   ///< pose, camera and noise
  /** Noisy set: the expressions (BU codes, NE = neutral), each at an apex fraction uniform in
    * [intensity_min, intensity_max] (1, 1 = apex), or kinds of UnseenExpressions (MIX, ASYM, SPEECH, HELD), each
    * drawn fresh per scan. */
  std::vector<std::string> expressions = {"NE", "AN", "DI", "FE", "HA", "SA", "SU"};
  double intensity_min = 0.5;
  double intensity_max = 1.0;
  double facial_hair_fraction = 0.25;                  ///< noisy set: share of identities with beard bumps
  /** Occluded set: the occluders, each over a neutral face, or with probability mild_expression_probability a
    * random expression at a fraction uniform in [mild_intensity_min, mild_intensity_max]. */
  std::vector<Occlusion> occlusions = {Occlusion::Eye, Occlusion::Glasses, Occlusion::Mouth, Occlusion::Hair};
  double mild_expression_probability = 0.5;
  double mild_intensity_min = 0.1;
  double mild_intensity_max = 0.3;
  /** Occluded set: when not empty, occluder k goes over expression occluded_expressions[k % size] (a BU code at
    * [intensity_min, intensity_max], or an unseen kind) instead of the mild random expression. */
  std::vector<std::string> occluded_expressions;
  /** Annotation noise of the .lm3 landmarks: Gaussian, this sigma per axis (mm; real annotators: 2-3 mm RMS). */
  double landmark_noise = 0.0;
  /** Share of identities whose N(0,1) coefficients are multiplied by wide_identity_factor: faces beyond the
    * +/- 2 sigma of the identity space that training saw. */
  double wide_identity_fraction = 0.0;
  double wide_identity_factor = 1.6;
  /** The frame the scans are stored in, as scanners and data sets choose their own: after scanning, the whole scan
    * (range image points, landmarks, ground truth, pose) is turned by a random yaw (about y) uniform in
    * +/- frame_max_yaw_deg, then a pitch (about x) in +/- frame_max_pitch_deg, about the scanned face's centre.
    * 0, 0: the camera frame (y up, face to +z). Drawn from a stream of its own: the scans are otherwise the same. */
  double frame_max_yaw_deg = 0.0;
  double frame_max_pitch_deg = 0.0;
  /** Unit of the written coordinates (.bnt, .lm3, _gt.obj); the manifest's pose maps model mm into it. */
  LengthUnit unit = LengthUnit::Millimetre;
  /** Also write the exact landmark positions (no annotation noise) as STEM_gt.lm3, for measuring detected ones. */
  bool true_landmarks = false;
};

/** \brief The Bosphorus file stem of one scan: "bs003_E_HAPPY_0", "bs003_N_N_0", "bs003_O_EYE_0". */
std::string
bosphorusScanName (int subject, const std::string& expression_code, const Occlusion* occlusion);

/** \brief Writes the scans: OUT/bs000/bs000_E_HAPPY_0.bnt (the range image), .lm3 (the 22 Bosphorus labels
  * on the posed face, those an occluder hides absent) and _gt.obj (the posed face region the scan measures),
  * plus OUT/identities.csv, OUT/generation.yaml and, last, OUT/manifest.csv (identity, expression, intensity,
  * occlusion, facial hair, scale, pose, valid points, and the training label whose generic expression displacement
  * is nearest to the scan's: what a label-given baseline is told). Unseen kinds are named bs000_CAU_MIX_k (k the
  * scan's index within its subject). */
SyntheticRunSummary
generateScans (const SyntheticFaceSource& source, const ScanSetOptions& options);

/** \brief BU-4DFE-shaped expression sequences of held-out identities (first_identity 200000 by default). */
struct SequenceOptions : SyntheticRunOptions
{
  SequenceOptions ()
  {
    count = 2;
    first_identity = 200000;
    scan.target_valid_points = 38500;
    scan.max_rotation_deg = 10.0;
    scan.max_translation = 10.0;
  }
  int frames = 100;
  double fps = 25.0;
  std::vector<std::string> expressions = {"AN", "DI", "FE", "HA", "SA", "SU"};  ///< BU codes
  std::string subject_prefix = "F";                  ///< BU-4DFE names subjects F001 / M001
  HeadMotion::Amplitudes head_motion;
  ScanSettings scan;                                  ///< the start pose (max_* limits), camera and noise
  /** Blinks per minute (0: none): each a both-eye eyeBlink pulse of 0.25 s (at least two frame intervals wide, so
    * that a sampled sequence sees it) at times drawn per sequence. */
  double blinks_per_minute = 0.0;
  /** Speech-like mouth motion on top of the expression: jaw opening and one viseme shape per syllable at about
    * 4 syllables per second, drawn per sequence. */
  bool speech = false;
  /** Which frames get a landmarks/.../NNN.bnd: every frame, the first only (as a sequence annotated once), or none
    * (BU-4DFE ships none). */
  enum class LandmarkFrames { All, First, None } landmark_frames = LandmarkFrames::All;
};

/** \brief "all", "first" or "none". */
std::string
toString (SequenceOptions::LandmarkFrames frames);

/** \brief Parses toString's names; throws InvalidInputError otherwise. */
SequenceOptions::LandmarkFrames
parseLandmarkFrames (const std::string& text);

/** \brief Writes the sequences (expressions: BU codes, or the unseen kinds MIX, ASYM, SPEECH, HELD of
  * synth/unseen_expressions.h, whose apex is drawn per sequence and follows the same onset-apex-offset curve; their
  * folders are Mix, Asym, Speech, Held): OUT/F001/Happy/000.wrl ... (each frame the triangulated range scan of the
  * posed face, with its own noise), OUT/landmarks/F001/Happy/000.bnd (83 rows: the nearest frame vertex, or -1
  * when none is within 2 mm, and the landmark on the posed ground-truth face), OUT/ground_truth/F001/Happy/000.obj
  * (the posed face region) and OUT/ground_truth/F001/Happy/sequence.yaml (identity, timeline, per-frame
  * intensity and pose), plus OUT/identities.csv, OUT/generation.yaml and, last, OUT/manifest.csv. */
SyntheticRunSummary
generateSequences (const SyntheticFaceSource& source, const SequenceOptions& options);

} // namespace mlwave
} // namespace pcl
