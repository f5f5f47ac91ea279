#include <pcl/mlwave/common/progress_bar.h>

#include <memory>

#include <unistd.h>

namespace pcl {
namespace mlwave {

ProgressBar::ProgressBar (std::string label, std::size_t total, std::string unit, bool enabled)
: label_ (std::move (label))
, unit_ (std::move (unit))
, total_ (total)
, enabled_ (enabled)
, interactive_ (::isatty (STDERR_FILENO) != 0)
, start_ (std::chrono::steady_clock::now ())
, last_draw_ (start_)
{}

ProgressBar::~ProgressBar ()
{
  finish ();
}

double
ProgressBar::rate () const
{
  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start_).count ();
  return seconds > 0.0 ? static_cast<double> (done_.load ()) / seconds : 0.0;
}

void
ProgressBar::advance (std::size_t count)
{
  done_ += count;
  if (!enabled_)
    return;
  const auto now = std::chrono::steady_clock::now ();
  std::unique_lock<std::mutex> lock (mutex_, std::try_to_lock);
  if (!lock.owns_lock ())
    return;  // another thread is drawing; the next advance redraws
  if (interactive_) {
    if (now - last_draw_ < std::chrono::milliseconds (100))
      return;
    last_draw_ = now;
    draw (false);
  }
  else {
    const int decile = total_ > 0 ? static_cast<int> (10 * done_.load () / total_) : 0;
    if (decile != last_decile_ && decile < 10) {
      last_decile_ = decile;
      draw (false);
    }
  }
}

void
ProgressBar::finish ()
{
  std::lock_guard<std::mutex> lock (mutex_);
  if (finished_ || !enabled_)
    return;
  finished_ = true;
  draw (true);
}

void
ProgressBar::draw (bool final)
{
  const std::size_t done = std::min (done_.load (), total_);
  const double fraction = total_ > 0 ? static_cast<double> (done) / static_cast<double> (total_) : 1.0;
  const double per_second = rate ();
  const double left = per_second > 0.0 ? static_cast<double> (total_ - done) / per_second : 0.0;
  constexpr int width = 30;
  const int filled = static_cast<int> (fraction * width);
  std::string bar (static_cast<std::size_t> (filled), '#');
  bar.resize (width, '.');
  std::fprintf (stderr, "%s%s [%s] %zu/%zu %s, %.1f %s/s, %s %.0f s%s", interactive_ ? "\r" : "", label_.c_str (),
                bar.c_str (), done, total_, unit_.c_str (), per_second, unit_.c_str (), final ? "took" : "left",
                final ? std::chrono::duration<double> (std::chrono::steady_clock::now () - start_).count () : left,
                interactive_ && !final ? "   " : "\n");
  std::fflush (stderr);
}

ProgressCallback
progressBars ()
{
  struct State
  {
    std::unique_ptr<ProgressBar> bar;
    std::string label;
  };
  auto state = std::make_shared<State> ();
  return [state] (const ProgressEvent& event) {
    if (!state->bar || state->label != event.label || event.done < state->bar->done ()) {
      state->bar = std::make_unique<ProgressBar> (event.label, event.total, event.unit, true);
      state->label = event.label;
    }
    if (event.done > state->bar->done ())
      state->bar->advance (event.done - state->bar->done ());
    if (event.done >= event.total)
      state->bar.reset ();  // finishes it
  };
}

} // namespace mlwave
} // namespace pcl
