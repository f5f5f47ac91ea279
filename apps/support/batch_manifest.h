#pragma once
// mlw_batch's work list: one item per scan (static fits) or per sequence (tracking: the frames of a sequence depend
// on each other and stay together), found in a data set's native layout or read from a user's manifest, and how the
// items are dealt to the shards of a job array.

#include <filesystem>
#include <string>
#include <vector>

namespace mlw_app {

/** What the items of a batch are. */
enum class BatchKind { Fit, Track };

std::string
toString (BatchKind kind);

/** "fit" or "track"; InvalidInputError otherwise. */
BatchKind
parseBatchKind (const std::string& text);

/** One unit of work. Paths are absolute. */
struct BatchItem
{
  /** Unique, names the item's output folder (items/<id>/): "F0001/F0001_HA03WH_F3D", "F001/Happy". */
  std::string id;
  /** The scan (fit) or the folder of frames (track). */
  std::string input;
  /** The landmark file (fit) or a folder of NNN.bnd/.lm3/.txt (track); empty: none (track: beside the frames). */
  std::string landmarks;
  /** The ground-truth mesh (fit) or a folder of NNN.obj (track); empty: none. */
  std::string ground_truth;
  std::string subject;
  std::string expression;
};

/** The native layouts plan () recognises. */
enum class DatasetLayout { Auto, Bu3dfe, Bosphorus, Bu4dfe };

DatasetLayout
parseDatasetLayout (const std::string& text);

std::string
toString (DatasetLayout layout);

/** The items of a data set in its native layout, sorted by id:
  * - BU-3DFE: ROOT/F0001/F0001_HA03WH_F3D.wrl[.gz], landmarks F0001_HA03WH_F3D.bnd beside (else .lm3, .txt);
  * - Bosphorus: ROOT/bs000/bs000_E_HAPPY_0.bnt[.gz], landmarks bs000_E_HAPPY_0.lm3 beside (else .txt);
  * - BU-4DFE: every folder of frames (F001/Happy/000.wrl ...), landmarks in ROOT/landmarks/F001/Happy when it
  *   exists, ground truth in ROOT/ground_truth/F001/Happy when it exists.
  * Static scans take a ground truth SCAN_gt.obj[.gz] beside them (as mlw_synth writes). Auto picks the layout
  * whose files are found (BU-3DFE and Bosphorus before BU-4DFE); \a chosen gets it. Throws InvalidInputError
  * naming ROOT when nothing is found. */
std::vector<BatchItem>
scanDataset (const std::filesystem::path& root, DatasetLayout layout, DatasetLayout& chosen);

/** A user's manifest: CSV with a header naming the columns input (required), item, landmarks, ground_truth,
  * subject, expression (any order; unknown columns are errors); relative paths are taken from the manifest's
  * folder; a missing item id is the input's path relative to that folder without extensions. Throws FileError
  * naming the file and line. */
std::vector<BatchItem>
loadUserManifest (const std::string& path);

/** The manifest mlw_batch writes and reads back (manifest.csv: item,input,landmarks,ground_truth,subject,expression). */
std::string
formatManifest (const std::vector<BatchItem>& items);

std::vector<BatchItem>
loadManifest (const std::string& path);

/** Throws InvalidInputError naming \a source for an empty list, a duplicate id, or an id that is not a clean
  * relative path (absolute, "..", empty components, characters outside [A-Za-z0-9._/-]). */
void
validateItems (const std::vector<BatchItem>& items, const std::string& source);

/** Shard \a index of \a count (0 <= index < count). */
struct Shard
{
  int index = 0;
  int count = 1;
  /** Item k of the manifest belongs to shard k mod count: neighbouring items (one subject) spread over shards. */
  bool owns (std::size_t item) const { return static_cast<int> (item % static_cast<std::size_t> (count)) == index; }
};

/** "I/N"; InvalidInputError otherwise. */
Shard
parseShard (const std::string& text);

/** The shard from the flags and the environment: --shard I/N; else --shards N with SLURM_ARRAY_TASK_ID (minus
  * SLURM_ARRAY_TASK_MIN when that is set and N was not given); else SLURM_ARRAY_TASK_ID and
  * SLURM_ARRAY_TASK_COUNT; else the whole list (0/1). \a source says which. */
Shard
resolveShard (const std::string& shard_flag, int shards_flag, std::string& source);

} // namespace mlw_app
