#pragma once
/** \file
  * A motion sequence on disk, as mlw_track reads and writes it and mlw_view plays it: one mesh per frame named by
  * its frame number (000.wrl, 001.wrl, ... or 12.obj.gz) and, for a tracked sequence, frames.csv with one row of
  * results per frame:
  *
  *     frame,file,status,rms_mm,median_mm,below_1mm,landmarks,seconds,converged,coverage,tracking
  *     0,000.wrl,ok,0.61,0.48,0.83,12,4.2,true,0.97,first
  *     1,001.wrl,skipped: the scan has no points,nan,nan,nan,0,0.01,false,nan,
  *
  * tracking says how the frame was tracked (SequenceTracker's FrameTracking: first, tracked, landmarks,
  * reinitialised, degraded); files written before the column existed read as "" there.
  */

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The frame number of a file name: 1 to 9 digits, then a mesh extension loadMesh reads, optionally
  * followed by ".gz" ("000.wrl" is 0, "12.OBJ.gz" is 12); -1 for any other name. \a stem, when given, receives the
  * digits ("000"), which name the frame's outputs. */
int
frameNumber (const std::string& file_name, std::string* stem = nullptr);

/** \brief One row of frames.csv. */
struct TrackedFrame
{
  int frame = 0;
  std::string file;              ///< the input frame's file name
  std::string status = "ok";     ///< "ok", or why the frame was skipped ("skipped: ..."); "ok" when the file has no status column
  double rms_mm = std::numeric_limits<double>::quiet_NaN ();     ///< RMS distance to the nearest scan points
  double median_mm = std::numeric_limits<double>::quiet_NaN ();
  double below_1mm = std::numeric_limits<double>::quiet_NaN ();  ///< fraction of vertices, [0, 1]
  int landmarks = 0;             ///< landmarks used
  double seconds = std::numeric_limits<double>::quiet_NaN ();    ///< the fit's own time
  bool converged = false;
  double coverage = std::numeric_limits<double>::quiet_NaN ();  ///< fraction of fitted vertices with a scan correspondence
  std::string tracking;          ///< how the frame was tracked ("tracked", "reinitialised", ...; "" when unknown)

  bool ok () const { return status == "ok"; }
};

/** \brief frames.csv as read: the header's columns (lower case) and the rows in file order. */
struct FramesCsv
{
  std::vector<std::string> columns;
  std::vector<TrackedFrame> frames;
};

/** \brief The columns formatFramesCsv writes, in order (the header above). */
const std::vector<std::string>&
framesCsvColumns ();

/** \brief Parses frames.csv: a header naming the columns (case-insensitive; `frame` required, the others of
  * framesCsvColumns read when present, unknown ones ignored), then one row per frame; blank lines are skipped and
  * fields trimmed. Numbers may be empty or "nan" (NaN); the distances of a frame that is not ok are not read (a
  * skipped frame has no fit to measure; they are NaN, and written as nan). Throws FileError with the line for NUL bytes, an empty
  * file, a header without `frame` or with a column twice, a row with another number of fields than the header, a
  * frame that is not 0 .. 999999999 or appears twice, a negative or non-finite distance, a below_1mm outside
  * [0, 1], a landmark count that is not a whole number >= 0, negative seconds, and a converged that is not true or
  * false. */
FramesCsv
parseFramesCsv (std::string_view text, const std::string& source);

/** \brief Reads a frames.csv file (or a gzip-compressed one). */
FramesCsv
loadFramesCsv (const std::string& path);

/** \brief \a frames as frames.csv with every column (distances to 6 significant digits, seconds to 4, NaN as
  * "nan"); throws InvalidInputError for what parseFramesCsv refuses. Its output parses back to the same text. */
std::string
formatFramesCsv (const std::vector<TrackedFrame>& frames);

/** \brief Writes formatFramesCsv (frames) atomically to \a path. */
void
saveFramesCsv (const std::string& path, const std::vector<TrackedFrame>& frames);

} // namespace mlwave
} // namespace pcl
