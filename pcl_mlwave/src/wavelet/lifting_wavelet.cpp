#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/lifting_wavelet.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

using Sources = std::vector<std::pair<int, double>>;

/** Face child = mean of the parent face's corners (both bases). */
LiftingStep
facePredictStep (const SubdivisionLevel& coarse)
{
  LiftingStep step ("face predict");
  Sources sources;
  for (int f = 0; f < coarse.numFaces (); ++f) {
    const IndexSpan corners = coarse.faceVertices (f);
    sources.clear ();
    for (int v : corners)
      sources.emplace_back (v, 1.0 / static_cast<double> (corners.size ()));
    step.addTarget (coarse.faceChild (f), 1.0, sources);
  }
  return step;
}

/** Edge child = midpoint (Linear, and every boundary edge), or Catmull-Clark's
  * (v1 + v2 + F1 + F2) / 4 with the new face points beside the edge (Cubic, interior edges). */
LiftingStep
edgePredictStep (const SubdivisionLevel& coarse, WaveletBasis basis)
{
  LiftingStep step (basis == WaveletBasis::Linear ? "edge predict (midpoint)" : "edge predict (Catmull-Clark)");
  Sources sources;
  for (int e = 0; e < coarse.numEdges (); ++e) {
    const std::array<int, 2> ends = coarse.edgeVertices (e);
    sources.clear ();
    if (basis == WaveletBasis::Linear || coarse.isBoundaryEdge (e)) {
      sources.emplace_back (ends[0], 0.5);
      sources.emplace_back (ends[1], 0.5);
    }
    else {
      sources.emplace_back (ends[0], 0.25);
      sources.emplace_back (ends[1], 0.25);
      for (int f : coarse.edgeFaces (e))
        sources.emplace_back (coarse.faceChild (f), 0.25);
    }
    step.addTarget (coarse.edgeChild (e), 1.0, sources);
  }
  return step;
}

/** Catmull-Clark's vertex rule as lifting steps from the new face and edge points.
  *
  * Regular form (every vertex but interior valence 3): v' = a v + b sum E + c sum F with
  * a = (n-3)/n, b = 4/n^2, c = -1/n^2 (interior), v' = v/2 + (E_prev + E_next)/4 (boundary),
  * v' = v (corner, no step). It follows from v' = (n-2)/n v + 1/n^2 sum v_j + 1/n^2 sum F by
  * writing each neighbour as v_j = 4 E_j - v - F_a - F_b.
  *
  * Interior valence 3 (a = 0, not invertible): these vertices run first, one small step each
  * (batched when not adjacent), with v' = v/3 + (1/9) sum v_j + (1/9) sum F where neighbours
  * not yet updated contribute their old value and neighbours already updated (earlier in the
  * order) are written through their edge point as above, each lowering the own weight by 1/9.
  * The order is built by peeling: repeatedly take a remaining vertex with at most two remaining
  * valence-3 neighbours and put it last, so its own weight stays >= 1/9. Only a component in
  * which every vertex is interior valence 3 (topologically a cube) gets stuck; there the vertex
  * taken uses its neighbours' new values (own weight 1/3), the one departure from Catmull-Clark,
  * which no invertible scheme can avoid because Catmull-Clark maps the cube's alternating
  * vector to zero. */
void
appendCubicVertexSteps (const SubdivisionLevel& coarse, std::vector<LiftingStep>& steps,
                        std::vector<VertexRuleDeviation>& deviations)
{
  const int n = coarse.numVertices ();
  const auto at = [] (int i) { return static_cast<std::size_t> (i); };
  std::vector<char> valence3 (at (n), 0);
  std::vector<int> valence3_list;
  for (int v = 0; v < n; ++v)
    if (!coarse.isBoundaryVertex (v) && coarse.valence (v) == 3) {
      valence3[at (v)] = 1;
      valence3_list.push_back (v);
    }

  std::vector<int> degree (at (n), 0);
  for (int v : valence3_list)
    for (int j : coarse.neighbours (v))
      degree[at (v)] += valence3[at (j)];
  std::vector<char> remaining (valence3);
  std::vector<int> candidates;
  for (int v : valence3_list)
    if (degree[at (v)] <= 2)
      candidates.push_back (v);
  std::vector<int> order (valence3_list.size ());
  std::vector<double> scales (at (n), 0.0);
  std::vector<Sources> rules (at (n));
  std::size_t fallback = 0;
  for (std::size_t placed = 0; placed < valence3_list.size (); ++placed) {
    int v = -1;
    while (!candidates.empty () && v < 0) {
      const int c = candidates.back ();
      candidates.pop_back ();
      if (remaining[at (c)] && degree[at (c)] <= 2)
        v = c;
    }
    const bool stuck = v < 0;
    if (stuck) {
      while (!remaining[at (valence3_list[fallback])])
        ++fallback;
      v = valence3_list[fallback];
      deviations.push_back ({coarse.getLevel () + 1, v});
    }
    order[valence3_list.size () - 1 - placed] = v;
    remaining[at (v)] = 0;

    // Still-remaining valence-3 neighbours come earlier in synthesis: already updated.
    double scale = 1.0 / 3.0;
    Sources& rule = rules[at (v)];
    const IndexSpan edges = coarse.vertexEdges (v);
    const IndexSpan ring = coarse.neighbours (v);
    for (std::size_t k = 0; k < edges.size (); ++k) {
      const int j = ring[k];
      const bool updated_before = remaining[at (j)] != 0;
      if (updated_before && !stuck) {
        scale -= 1.0 / 9.0;
        rule.emplace_back (coarse.edgeChild (edges[k]), 4.0 / 9.0);
        for (int f : coarse.edgeFaces (edges[k]))
          rule.emplace_back (coarse.faceChild (f), -1.0 / 9.0);
      }
      else
        rule.emplace_back (j, 1.0 / 9.0);  // old value, or (stuck) the neighbour's new value
    }
    for (int f : coarse.vertexFaces (v))
      rule.emplace_back (coarse.faceChild (f), 1.0 / 9.0);
    scales[at (v)] = scale;
    for (int j : ring)
      if (remaining[at (j)] && --degree[at (j)] <= 2)
        candidates.push_back (j);
  }

  // Batch consecutive valence-3 vertices that are not adjacent (no step reads its own targets).
  std::vector<char> in_step (at (n), 0);
  LiftingStep batch ("vertex rule (valence 3)");
  std::vector<int> batch_targets;
  for (int v : order) {
    bool conflict = false;
    for (int j : coarse.neighbours (v))
      conflict = conflict || in_step[at (j)] != 0;
    if (conflict) {
      steps.push_back (std::move (batch));
      batch = LiftingStep ("vertex rule (valence 3)");
      for (int t : batch_targets)
        in_step[at (t)] = 0;
      batch_targets.clear ();
    }
    batch.addTarget (v, scales[at (v)], rules[at (v)]);
    in_step[at (v)] = 1;
    batch_targets.push_back (v);
  }
  if (batch.numTargets () > 0)
    steps.push_back (std::move (batch));

  LiftingStep regular ("vertex rule (Catmull-Clark)");
  Sources sources;
  for (int v = 0; v < n; ++v) {
    if (valence3[at (v)] || coarse.isCornerVertex (v))
      continue;
    sources.clear ();
    if (coarse.isBoundaryVertex (v)) {
      for (int e : coarse.vertexEdges (v))
        if (coarse.isBoundaryEdge (e))
          sources.emplace_back (coarse.edgeChild (e), 0.25);
      if (sources.size () != 2)
        throw MlwException ("cubic wavelet: boundary vertex " + std::to_string (v) + " of level " +
                            std::to_string (coarse.getLevel ()) + " has " + std::to_string (sources.size ()) +
                            " boundary edges");
      regular.addTarget (v, 0.5, sources);
      continue;
    }
    const double valence = coarse.valence (v);
    for (int e : coarse.vertexEdges (v))
      sources.emplace_back (coarse.edgeChild (e), 4.0 / (valence * valence));
    for (int f : coarse.vertexFaces (v))
      sources.emplace_back (coarse.faceChild (f), -1.0 / (valence * valence));
    regular.addTarget (v, (valence - 3.0) / valence, sources);
  }
  steps.push_back (std::move (regular));
}

/** Linear update, written in the synthesis direction ("undo"): coarse vertex v gives back
  * U_vj * d_j for every odd child j around it. U_vj = m_j / (|P_j| I_v) spreads the integral
  * m_j of detail j's unlifted wavelet evenly over its |P_j| parents, so every lifted wavelet
  * integrates to zero and the coarse level keeps the mean (a lowpass). */
LiftingStep
meanPreservingUndoUpdateStep (const SubdivisionLevel& coarse, const Eigen::VectorXd& coarse_integrals, const Eigen::VectorXd& moments)
{
  LiftingStep step ("undo update");
  Sources sources;
  for (int v = 0; v < coarse.numVertices (); ++v) {
    sources.clear ();
    const double integral = coarse_integrals[v];
    for (int f : coarse.vertexFaces (v)) {
      const int j = coarse.faceChild (f);
      const double parents = static_cast<double> (coarse.faceVertices (f).size ());
      sources.emplace_back (j, -moments[j] / (parents * integral));
    }
    for (int e : coarse.vertexEdges (v)) {
      const int j = coarse.edgeChild (e);
      sources.emplace_back (j, -moments[j] / (2.0 * integral));
    }
    step.addTarget (v, 1.0, sources);
  }
  return step;
}

/** The predict part of one level (all steps but the update) as a sparse matrix. */
Eigen::SparseMatrix<double>
predictMatrix (const std::vector<LiftingStep>& predict, int size)
{
  Eigen::SparseMatrix<double> product (size, size);
  product.setIdentity ();
  for (const LiftingStep& step : predict)
    product = step.toSparseMatrix (size) * product;
  return product;
}

/** Cubic update, written in the synthesis direction ("undo"). For each detail j the lifted
  * wavelet is psi_j = psi0_j - sum_{v in N_j} s_vj phi_v, where N_j are the coarse vertices
  * within \a rings face rings of j's parents, and s_j minimises the lumped L2 norm
  * ||psi_j||^2 = sum_i I_i psi_j(i)^2 over the fine level subject to a zero integral
  * (sum_v s_vj I_v = m_j). So psi_j is as orthogonal to the nearby coarse scaling functions as
  * its support allows, and the coarse level keeps the mean exactly. Per detail that is one small
  * KKT system [G_NN I_N; I_N^T 0] [s; lambda] = [<psi0_j, phi_N>; m_j], solved with a Cholesky
  * factorisation of the SPD Gram block G_NN. */
LiftingStep
leastSquaresUndoUpdateStep (const SubdivisionLevel& coarse, const std::vector<LiftingStep>& predict,
                            const Eigen::VectorXd& fine_integrals, const Eigen::VectorXd& coarse_integrals,
                            const Eigen::VectorXd& moments, int rings)
{
  using Sparse = Eigen::SparseMatrix<double>;
  const int nf = static_cast<int> (fine_integrals.size ());
  const int nc = coarse.numVertices ();
  const Sparse pred = predictMatrix (predict, nf);
  const Sparse scaling = pred.leftCols (nc);          // phi_v on the fine level
  const Sparse unlifted = pred.rightCols (nf - nc);    // psi0_j on the fine level
  const Sparse weighted = fine_integrals.asDiagonal () * scaling;
  const Sparse gram = Sparse (weighted.transpose ()) * scaling;      // <phi_u, phi_v>
  const Sparse cross = Sparse (weighted.transpose ()) * unlifted;    // <phi_u, psi0_j>

  const auto at = [] (int i) { return static_cast<std::size_t> (i); };
  std::vector<int> slot (at (nc), -1);
  std::vector<int> neighbourhood;
  std::vector<Sources> per_vertex (at (nc));
  Eigen::MatrixXd gram_block, rhs;
  Eigen::LLT<Eigen::MatrixXd> cholesky;
  for (int j = nc; j < nf; ++j) {
    neighbourhood.clear ();
    const int face_count = coarse.numFaces ();
    if (j < nc + face_count)
      for (int v : coarse.faceVertices (j - nc))
        neighbourhood.push_back (v);
    else {
      const std::array<int, 2> ends = coarse.edgeVertices (j - nc - face_count);
      neighbourhood.assign (ends.begin (), ends.end ());
    }
    for (std::size_t k = 0; k < neighbourhood.size (); ++k)
      slot[at (neighbourhood[k])] = static_cast<int> (k);
    std::size_t frontier_begin = 0;
    for (int r = 0; r < rings; ++r) {
      const std::size_t frontier_end = neighbourhood.size ();
      for (std::size_t k = frontier_begin; k < frontier_end; ++k)
        for (int f : coarse.vertexFaces (neighbourhood[k]))
          for (int u : coarse.faceVertices (f))
            if (slot[at (u)] < 0) {
              slot[at (u)] = static_cast<int> (neighbourhood.size ());
              neighbourhood.push_back (u);
            }
      frontier_begin = frontier_end;
    }
    const Eigen::Index size = static_cast<Eigen::Index> (neighbourhood.size ());
    gram_block.setZero (size, size);
    rhs.setZero (size, 2);
    for (Eigen::Index a = 0; a < size; ++a) {
      const int v = neighbourhood[at (static_cast<int> (a))];
      for (Sparse::InnerIterator it (gram, v); it; ++it)
        if (slot[at (static_cast<int> (it.row ()))] >= 0)
          gram_block (slot[at (static_cast<int> (it.row ()))], a) = it.value ();
      rhs (a, 1) = coarse_integrals[v];
    }
    for (Sparse::InnerIterator it (cross, j - nc); it; ++it)
      if (slot[at (static_cast<int> (it.row ()))] >= 0)
        rhs (slot[at (static_cast<int> (it.row ()))], 0) = it.value ();
    // The Gram block is SPD: s = G^-1 (b - lambda I_N), lambda fixed by the zero-mean constraint.
    cholesky.compute (gram_block);
    if (cholesky.info () != Eigen::Success)
      throw MlwException ("cubic wavelet: Gram matrix of the coarse scaling functions near detail " +
                          std::to_string (j) + " is not positive definite");
    const Eigen::MatrixXd z = cholesky.solve (rhs);
    const double lambda = (rhs.col (1).dot (z.col (0)) - moments[j]) / rhs.col (1).dot (z.col (1));
    const Eigen::VectorXd solution = z.col (0) - lambda * z.col (1);
    for (Eigen::Index a = 0; a < size; ++a)
      per_vertex[at (neighbourhood[at (static_cast<int> (a))])].emplace_back (j, -solution[a]);
    for (int v : neighbourhood)
      slot[at (v)] = -1;
  }
  LiftingStep step ("undo update (least squares)");
  for (int v = 0; v < nc; ++v)
    step.addTarget (v, 1.0, per_vertex[at (v)]);
  return step;
}

} // namespace

LiftingWavelet::LiftingWavelet (SubdivisionHierarchy::ConstPtr hierarchy, WaveletBasis basis, int cubic_update_rings)
: hierarchy_ (std::move (hierarchy))
, basis_ (basis)
, cubic_update_rings_ (cubic_update_rings)
{
  if (!hierarchy_)
    throw InvalidInputError ("lifting wavelet: no subdivision hierarchy given");
  if (cubic_update_rings < 0 || cubic_update_rings > kMaxCubicUpdateRings)
    throw InvalidInputError ("lifting wavelet: cubic update rings " + std::to_string (cubic_update_rings) +
                             " outside [0, " + std::to_string (kMaxCubicUpdateRings) + "]");
  const int finest = hierarchy_->finestLevel ();
  steps_.resize (static_cast<std::size_t> (finest));
  for (int l = 0; l < finest; ++l) {
    const SubdivisionLevel& coarse = hierarchy_->level (l);
    std::vector<LiftingStep>& steps = steps_[static_cast<std::size_t> (l)];
    steps.push_back (facePredictStep (coarse));
    steps.push_back (edgePredictStep (coarse, basis_));
    if (basis_ == WaveletBasis::Cubic)
      appendCubicVertexSteps (coarse, steps, deviations_);
  }

  // Integrals of the scaling functions, carried from the finest level (1 per vertex) by the
  // transposed predict steps: I_l = P_l^T I_{l+1}; the odd entries are the unlifted wavelets' integrals.
  integrals_.resize (static_cast<std::size_t> (finest + 1));
  integrals_.back () = Eigen::VectorXd::Ones (hierarchy_->numFinestVertices ());
  for (int l = finest - 1; l >= 0; --l) {
    Eigen::VectorXd carried = integrals_[static_cast<std::size_t> (l + 1)];
    const std::vector<LiftingStep>& steps = steps_[static_cast<std::size_t> (l)];
    for (auto step = steps.rbegin (); step != steps.rend (); ++step)
      step->applyTransposeColumns (carried.data (), carried.size (), 1);
    const int n = hierarchy_->numVertices (l);
    integrals_[static_cast<std::size_t> (l)] = carried.head (n);
    if (!(integrals_[static_cast<std::size_t> (l)].array () > 0.0).all ())
      throw MlwException ("lifting wavelet: a scaling function of level " + std::to_string (l) +
                          " does not have a positive integral");
    std::vector<LiftingStep>& level_steps = steps_[static_cast<std::size_t> (l)];
    if (basis_ == WaveletBasis::Linear)
      level_steps.insert (level_steps.begin (),
                          meanPreservingUndoUpdateStep (hierarchy_->level (l), integrals_[static_cast<std::size_t> (l)], carried));
    else
      level_steps.insert (level_steps.begin (),
                          leastSquaresUndoUpdateStep (hierarchy_->level (l), level_steps, integrals_[static_cast<std::size_t> (l + 1)],
                                                      integrals_[static_cast<std::size_t> (l)], carried, cubic_update_rings_));
  }
}

void
LiftingWavelet::checkRows (Eigen::Index rows, const char* what) const
{
  if (rows != numRows ())
    throw InvalidInputError (std::string ("lifting wavelet ") + what + ": " + std::to_string (rows) +
                             " rows, expected one per finest vertex (" + std::to_string (numRows ()) + ")");
}

namespace {
// Columns are transformed four at a time through all levels, so a block stays in cache.
constexpr Eigen::Index kColumnBlock = 4;
} // namespace

void
LiftingWavelet::analyseInPlace (Eigen::Ref<Eigen::MatrixXd> data) const
{
  checkRows (data.rows (), "analysis");
  for (Eigen::Index c = 0; c < data.cols (); c += kColumnBlock) {
    double* block = data.data () + c * data.outerStride ();
    const Eigen::Index width = std::min (kColumnBlock, data.cols () - c);
    for (auto level = steps_.rbegin (); level != steps_.rend (); ++level)
      for (auto step = level->rbegin (); step != level->rend (); ++step)
        step->applyInverseColumns (block, data.outerStride (), width);
  }
}

void
LiftingWavelet::synthesiseToLevelInPlace (Eigen::Ref<Eigen::MatrixXd> data, int level) const
{
  if (level < 0 || level > hierarchy_->finestLevel ())
    throw InvalidInputError ("lifting wavelet: level " + std::to_string (level) + " out of range");
  if (data.rows () < hierarchy_->numVertices (level))
    throw InvalidInputError ("lifting wavelet synthesis: " + std::to_string (data.rows ()) + " rows, level " +
                             std::to_string (level) + " needs " + std::to_string (hierarchy_->numVertices (level)));
  for (Eigen::Index c = 0; c < data.cols (); c += kColumnBlock) {
    double* block = data.data () + c * data.outerStride ();
    const Eigen::Index width = std::min (kColumnBlock, data.cols () - c);
    for (int l = 0; l < level; ++l)
      for (const LiftingStep& step : steps_[static_cast<std::size_t> (l)])
        step.applyColumns (block, data.outerStride (), width);
  }
}

void
LiftingWavelet::synthesiseInPlace (Eigen::Ref<Eigen::MatrixXd> data) const
{
  checkRows (data.rows (), "synthesis");
  synthesiseToLevelInPlace (data, hierarchy_->finestLevel ());
}

Eigen::MatrixXd
LiftingWavelet::analyse (const Eigen::MatrixXd& vertices) const
{
  Eigen::MatrixXd coefficients = vertices;
  analyseInPlace (coefficients);
  return coefficients;
}

Eigen::MatrixXd
LiftingWavelet::synthesise (const Eigen::MatrixXd& coefficients) const
{
  Eigen::MatrixXd vertices = coefficients;
  synthesiseInPlace (vertices);
  return vertices;
}

const std::vector<LiftingStep>&
LiftingWavelet::steps (int coarse_level) const
{
  if (coarse_level < 0 || coarse_level >= hierarchy_->finestLevel ())
    throw InvalidInputError ("lifting wavelet: no steps from level " + std::to_string (coarse_level));
  return steps_[static_cast<std::size_t> (coarse_level)];
}

const Eigen::VectorXd&
LiftingWavelet::scalingIntegrals (int level) const
{
  if (level < 0 || level > hierarchy_->finestLevel ())
    throw InvalidInputError ("lifting wavelet: level " + std::to_string (level) + " out of range");
  return integrals_[static_cast<std::size_t> (level)];
}

} // namespace mlwave
} // namespace pcl
