// Evidence that the lifting wavelet decorrelates and compacts smooth surfaces on the default grid
// (5 x 7 base refined 5 times, 24,897 vertices), for both bases:
//  - mean |Pearson correlation| across a set of shapes between pairs of coefficient coordinates,
//    versus between pairs of vertex coordinates (random pairs and neighbouring pairs);
//  - energy compaction after removing the mean shape: the share of coefficient energy in levels
//    0..k, and the share of signal energy reconstructed from levels 0..k alone.
//  - analysis stability: the L2 norm of the analysis weights of the central level-0 coefficient
//    as levels are added (bounded for a lowpass), Linear and Cubic with 0..3 update rings.
// Two shape sets: random smooth surfaces (low-frequency sinusoids + Gaussian bumps in z, small
// smooth warps in x, y), and a face-like height field with random variations.
//   ninja -C build wavelet_evidence && build/benchmarks/wavelet_evidence [shapes] [seed]

#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/synth/training_database.h>
#include <pcl/mlwave/wavelet/lifting_wavelet.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

using namespace pcl::mlwave;

namespace {

const double kPi = 3.14159265358979323846;

struct ShapeSet
{
  std::string name;
  Eigen::MatrixXd data;  // rows = vertices, 3 columns per shape
};

/** Grid coordinates in [0, 1] of every finest vertex. */
struct Domain
{
  Eigen::VectorXd u, w;
};

Domain
domainOf (const SubdivisionHierarchy& hierarchy)
{
  const GridLayout& grid = hierarchy.gridLayout ();
  Domain domain;
  domain.u.resize (hierarchy.numFinestVertices ());
  domain.w.resize (hierarchy.numFinestVertices ());
  for (int v = 0; v < hierarchy.numFinestVertices (); ++v) {
    const GridCell cell = grid.finestCell (v);
    domain.u[v] = static_cast<double> (cell.col) / (grid.finestCols () - 1);
    domain.w[v] = static_cast<double> (cell.row) / (grid.finestRows () - 1);
  }
  return domain;
}

/** A random smooth scalar field: a few low-frequency sinusoids and Gaussian bumps. */
Eigen::VectorXd
randomField (const Domain& d, std::mt19937& rng, double amplitude)
{
  std::uniform_real_distribution<double> unit (0.0, 1.0);
  Eigen::VectorXd field = Eigen::VectorXd::Zero (d.u.size ());
  for (int k = 0; k < 4; ++k) {
    const double fu = 3.0 * unit (rng), fw = 3.0 * unit (rng), phase = 2.0 * kPi * unit (rng);
    const double a = amplitude * (unit (rng) - 0.5) / (1.0 + fu + fw);
    field.array () += a * (2.0 * kPi * (fu * d.u.array () + fw * d.w.array ()) + phase).sin ();
  }
  for (int k = 0; k < 3; ++k) {
    const double cu = unit (rng), cw = unit (rng), width = 0.05 + 0.15 * unit (rng);
    const double a = amplitude * (unit (rng) - 0.5);
    field.array () += a * (-((d.u.array () - cu).square () + (d.w.array () - cw).square ()) / (2.0 * width * width)).exp ();
  }
  return field;
}

/** 192 x 128 mm grid, x = col, y = row, with smooth warps and a height field. */
ShapeSet
randomSmoothSurfaces (const Domain& d, int shapes, unsigned seed)
{
  std::mt19937 rng (seed);
  ShapeSet set {"random smooth surfaces", Eigen::MatrixXd (d.u.size (), 3 * shapes)};
  for (int s = 0; s < shapes; ++s) {
    set.data.col (3 * s) = 192.0 * d.u + randomField (d, rng, 4.0);
    set.data.col (3 * s + 1) = 128.0 * d.w + randomField (d, rng, 4.0);
    set.data.col (3 * s + 2) = randomField (d, rng, 30.0);
  }
  return set;
}

/** An ellipsoidal face-like relief (forehead, eye sockets, nose, cheeks, mouth, chin) whose
  * feature sizes, depths and positions vary randomly from shape to shape. */
ShapeSet
faceLikeSurfaces (const Domain& d, int shapes, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> jitter (0.0, 1.0);
  ShapeSet set {"face-like height fields", Eigen::MatrixXd (d.u.size (), 3 * shapes)};
  const auto bump = [&] (double cu, double cw, double su, double sw) {
    return (-((d.u.array () - cu) / su).square () - ((d.w.array () - cw) / sw).square ()).exp ().matrix ();
  };
  for (int s = 0; s < shapes; ++s) {
    const double width = 1.0 + 0.05 * jitter (rng), nose = 22.0 + 4.0 * jitter (rng), eyes = 9.0 + 2.0 * jitter (rng);
    const double eye_gap = 0.17 + 0.015 * jitter (rng), mouth = 0.78 + 0.02 * jitter (rng), smile = 0.5 * jitter (rng);
    const Eigen::ArrayXd x = (d.u.array () - 0.5) * 2.0 / width, y = (d.w.array () - 0.5) * 2.0;
    Eigen::VectorXd z = (60.0 * (1.0 - 0.6 * x.square () - 0.35 * y.square ()).max (0.0).sqrt ()).matrix ();
    z += nose * bump (0.5, 0.5 + 0.01 * jitter (rng), 0.045, 0.14);
    z -= eyes * (bump (0.5 - eye_gap, 0.38, 0.07, 0.05) + bump (0.5 + eye_gap, 0.38, 0.07, 0.05));
    z += (5.0 + jitter (rng)) * (bump (0.3, 0.6, 0.1, 0.1) + bump (0.7, 0.6, 0.1, 0.1));
    z -= (3.0 + 0.5 * jitter (rng)) * bump (0.5, mouth, 0.09, 0.02);
    z += smile * bump (0.5, mouth + 0.02, 0.12, 0.03);
    z += (6.0 + jitter (rng)) * bump (0.5, 0.93, 0.12, 0.06);
    set.data.col (3 * s) = 192.0 * d.u + (1.5 * jitter (rng)) * (kPi * d.w.array ()).sin ().matrix ();
    set.data.col (3 * s + 1) = 128.0 * d.w + (1.5 * jitter (rng)) * (kPi * d.u.array ()).sin ().matrix ();
    set.data.col (3 * s + 2) = z;
  }
  return set;
}

/** Pearson correlation over shapes between variables (row a, coord ka) and (row b, coord kb). */
double
correlation (const Eigen::MatrixXd& data, int a, int ka, int b, int kb)
{
  const Eigen::Index shapes = data.cols () / 3;
  double ma = 0, mb = 0;
  for (Eigen::Index s = 0; s < shapes; ++s) {
    ma += data (a, 3 * s + ka);
    mb += data (b, 3 * s + kb);
  }
  ma /= shapes;
  mb /= shapes;
  double sab = 0, saa = 0, sbb = 0;
  for (Eigen::Index s = 0; s < shapes; ++s) {
    const double da = data (a, 3 * s + ka) - ma, db = data (b, 3 * s + kb) - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (saa <= 1e-24 || sbb <= 1e-24)
    return std::nan ("");
  return sab / std::sqrt (saa * sbb);
}

struct PairSample
{
  int a, ka, b, kb;
};

double
meanAbsCorrelation (const Eigen::MatrixXd& data, const std::vector<PairSample>& pairs)
{
  double sum = 0.0;
  int counted = 0;
  for (const PairSample& p : pairs) {
    const double r = correlation (data, p.a, p.ka, p.b, p.kb);
    if (std::isfinite (r)) {
      sum += std::abs (r);
      ++counted;
    }
  }
  return counted > 0 ? sum / counted : std::nan ("");
}

/** Random pairs of distinct variables (any rows, any coordinates). */
std::vector<PairSample>
randomPairs (int rows, int count, std::mt19937& rng)
{
  std::uniform_int_distribution<int> row (0, rows - 1), coord (0, 2);
  std::vector<PairSample> pairs;
  while (static_cast<int> (pairs.size ()) < count) {
    PairSample p {row (rng), coord (rng), row (rng), coord (rng)};
    if (p.a != p.b || p.ka != p.kb)
      pairs.push_back (p);
  }
  return pairs;
}

/** Same-coordinate pairs of neighbours: grid neighbours at the finest level for vertices, and
  * for coefficients, neighbours at the level that introduced the first one (same level). */
std::vector<PairSample>
neighbourPairs (const SubdivisionHierarchy& hierarchy, bool same_level, int count, std::mt19937& rng)
{
  std::uniform_int_distribution<int> row (0, hierarchy.numFinestVertices () - 1), coord (0, 2);
  std::vector<PairSample> pairs;
  while (static_cast<int> (pairs.size ()) < count) {
    const int a = row (rng);
    const int level = same_level ? hierarchy.coefficientLevel (a) : hierarchy.finestLevel ();
    const IndexSpan ring = hierarchy.level (level).neighbours (a);
    std::vector<int> candidates;
    for (int b : ring)
      if (!same_level || hierarchy.coefficientLevel (b) == level)
        candidates.push_back (b);
    if (candidates.empty ())
      continue;
    const int k = coord (rng);
    pairs.push_back ({a, k, candidates[std::uniform_int_distribution<std::size_t> (0, candidates.size () - 1) (rng)], k});
  }
  return pairs;
}

void
report (const SubdivisionHierarchy::ConstPtr& hierarchy, const ShapeSet& set, unsigned seed)
{
  const int shapes = static_cast<int> (set.data.cols () / 3);
  std::printf ("\n== %s: %d shapes, %d vertices ==\n", set.name.c_str (), shapes, hierarchy->numFinestVertices ());
  std::mt19937 rng (seed);
  const std::vector<PairSample> random = randomPairs (hierarchy->numFinestVertices (), 20000, rng);
  const std::vector<PairSample> vertex_neighbours = neighbourPairs (*hierarchy, false, 20000, rng);
  const std::vector<PairSample> coefficient_neighbours = neighbourPairs (*hierarchy, true, 20000, rng);
  std::printf ("mean |correlation| over shapes          random pairs   neighbour pairs\n");
  std::printf ("  vertex coordinates                      %8.4f        %8.4f\n", meanAbsCorrelation (set.data, random),
               meanAbsCorrelation (set.data, vertex_neighbours));

  Eigen::MatrixXd centred = set.data;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd mean = Eigen::VectorXd::Zero (centred.rows ());
    for (int s = 0; s < shapes; ++s)
      mean += centred.col (3 * s + k);
    mean /= shapes;
    for (int s = 0; s < shapes; ++s)
      centred.col (3 * s + k) -= mean;
  }
  const double signal_energy = centred.squaredNorm ();

  for (WaveletBasis basis : {WaveletBasis::Linear, WaveletBasis::Cubic}) {
    const LiftingWavelet wavelet (hierarchy, basis);
    const auto start = std::chrono::steady_clock::now ();
    const Eigen::MatrixXd coefficients = wavelet.analyse (set.data);
    const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
    std::printf ("  %-6s wavelet coefficients                %8.4f        %8.4f   (analysis of all %d shapes: %.1f ms,"
                 " round trip %.1e)\n",
                 toString (basis).c_str (), meanAbsCorrelation (coefficients, random),
                 meanAbsCorrelation (coefficients, coefficient_neighbours), shapes, 1e3 * seconds,
                 (wavelet.synthesise (coefficients) - set.data).cwiseAbs ().maxCoeff () / set.data.cwiseAbs ().maxCoeff ());
  }

  std::printf ("energy compaction (mean shape removed)   coefficient energy in levels 0..k | signal energy"
               " reconstructed from levels 0..k\n");
  std::printf ("  basis    k=");
  for (int k = 0; k <= hierarchy->finestLevel (); ++k)
    std::printf ("%9d", k);
  std::printf ("   |");
  for (int k = 0; k <= hierarchy->finestLevel (); ++k)
    std::printf ("%9d", k);
  std::printf ("\n");
  for (WaveletBasis basis : {WaveletBasis::Linear, WaveletBasis::Cubic}) {
    const LiftingWavelet wavelet (hierarchy, basis);
    const Eigen::MatrixXd coefficients = wavelet.analyse (centred);
    const double coefficient_energy = coefficients.squaredNorm ();
    std::printf ("  %-6s     ", toString (basis).c_str ());
    for (int k = 0; k <= hierarchy->finestLevel (); ++k)
      std::printf ("%9.5f", coefficients.topRows (hierarchy->coefficientEnd (k)).squaredNorm () / coefficient_energy);
    std::printf ("   |");
    for (int k = 0; k <= hierarchy->finestLevel (); ++k) {
      Eigen::MatrixXd truncated = coefficients;
      truncated.bottomRows (truncated.rows () - hierarchy->coefficientEnd (k)).setZero ();
      const double residual = (wavelet.synthesise (truncated) - centred).squaredNorm ();
      std::printf ("%9.5f", 1.0 - residual / signal_energy);
    }
    std::printf ("\n");
  }
  std::printf ("  (levels 0..k hold");
  for (int k = 0; k <= hierarchy->finestLevel (); ++k)
    std::printf (" %d", hierarchy->coefficientEnd (k));
  std::printf (" of %d coefficients)\n", hierarchy->numCoefficients ());
}

/** Row \a c of D, from the transposed inverse lifting steps. */
Eigen::VectorXd
analysisRow (const LiftingWavelet& wavelet, int c)
{
  Eigen::VectorXd y = Eigen::VectorXd::Zero (wavelet.numRows ());
  y[c] = 1.0;
  for (int l = 0; l < wavelet.hierarchy ().finestLevel (); ++l)
    for (const LiftingStep& step : wavelet.steps (l))
      for (std::size_t i = 0; i < step.numTargets (); ++i) {
        const int t = step.target (i);
        const double scaled = y[t] / step.scale (i);
        const IndexSpan sources = step.sources (i);
        for (std::size_t k = 0; k < sources.size (); ++k)
          y[sources[k]] -= step.weights (i)[k] * scaled;
        y[t] = scaled;
      }
  return y;
}

void
reportStability ()
{
  std::printf ("\n== analysis stability: L2 (L1) norm of the analysis weights of the central level-0 coefficient ==\n");
  std::printf ("  levels   linear            cubic rings=0       cubic rings=1      cubic rings=2      cubic rings=3\n");
  for (int levels = 2; levels <= 5; ++levels) {
    const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (levels);
    const int centre = hierarchy->gridLayout ().vertex (0, 2, 3);
    std::printf ("  %d", levels);
    const Eigen::VectorXd linear = analysisRow (LiftingWavelet (hierarchy, WaveletBasis::Linear), centre);
    std::printf ("   %7.3f (%7.1f)", linear.norm (), linear.lpNorm<1> ());
    for (int rings = 0; rings <= 3; ++rings) {
      const Eigen::VectorXd cubic = analysisRow (LiftingWavelet (hierarchy, WaveletBasis::Cubic, rings), centre);
      std::printf ("  %8.3f (%7.1f)", cubic.norm (), cubic.lpNorm<1> ());
    }
    std::printf ("\n");
  }
  std::printf ("  (default cubic update: %d rings)\n", LiftingWavelet::kDefaultCubicUpdateRings);
}

/** Real faces: ICT-FaceKit identities in the 25 BU-3DFE expressions, resampled onto the template grid and
  * reordered into the hierarchy's numbering (the training data of the shipped model). */
ShapeSet
ictFaces (const SubdivisionHierarchy& hierarchy, int shapes, unsigned seed)
{
  const IctTemplate ict = buildIctTemplate (MLW_ICT_DIR);
  const auto kit = std::make_shared<IctFaceKit> (IctFaceKit::load (MLW_ICT_DIR));
  const FaceGenerator generator (kit);
  const ExpressionRecipes recipes = ExpressionRecipes::load (std::string (MLW_SOURCE_DIR) + "/launch_configs/synth/expressions.yaml");
  const int identities = std::max (2, (shapes + 24) / 25);
  const TrainingDatabase database = makeTrainingDatabase (generator, recipes, *ict.resampler, identities, seed);
  const std::vector<int> order = gridToHierarchyPermutation (hierarchy, ict.face_template.grid ());
  ShapeSet set {"ICT-FaceKit faces on the template grid", Eigen::MatrixXd (hierarchy.numFinestVertices (), 3 * shapes)};
  for (Eigen::Index j = 0; j < set.data.cols (); ++j)
    for (std::size_t g = 0; g < order.size (); ++g)
      set.data (order[g], j) = database.grid_shapes (static_cast<Eigen::Index> (g), j);
  return set;
}

} // namespace

int
main (int argc, char** argv)
{
  const int shapes = argc > 1 ? std::atoi (argv[1]) : 200;
  const unsigned seed = argc > 2 ? static_cast<unsigned> (std::atoi (argv[2])) : 2014u;
  if (shapes < 3) {
    std::fprintf (stderr, "usage: wavelet_evidence [shapes >= 3] [seed]\n");
    return 2;
  }
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  const Domain domain = domainOf (*hierarchy);
  std::printf ("wavelet evidence: default grid %d x %d (%d vertices), %d shapes per set, seed %u\n",
               hierarchy->gridLayout ().finestRows (), hierarchy->gridLayout ().finestCols (), hierarchy->numFinestVertices (),
               shapes, seed);
  report (hierarchy, randomSmoothSurfaces (domain, shapes, seed), seed + 1);
  report (hierarchy, faceLikeSurfaces (domain, shapes, seed + 7), seed + 2);
  if (std::filesystem::exists (std::string (MLW_ICT_DIR) + "/FaceXModel/generic_neutral_mesh.obj.gz"))
    report (hierarchy, ictFaces (*hierarchy, shapes, seed), seed + 3);
  else
    std::printf ("\n(ICT-FaceKit not found at %s: the real-face set is skipped)\n", MLW_ICT_DIR);
  reportStability ();
  return 0;
}
