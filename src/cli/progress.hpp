#pragma once
// Progress of long work on stderr: a bar with the count, the rate and the time left, redrawn in place
// at most ~10 times a second, and only when stderr is a terminal (a log file or a pipe gets nothing).
//
//   double-q  [############..................]  43272/100000  43%  43.3k episodes/s  ETA 0:01   (README: the command)

#include <chrono>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "uavsim/run/training.hpp"

namespace uavsim {

/// True if a progress display belongs on stderr: not --quiet, and stderr is a terminal.
bool progress_wanted(bool quiet);

class ProgressBar {
 public:
  /// Seconds on a monotonic clock; tests pass their own.
  using Clock = std::function<double()>;
  static double steady_seconds();

  struct Style {
    std::string unit = "runs";      ///< "episodes/s", "runs/s"
    double show_after_s = 0.0;      ///< draw nothing until this much time has passed (short work stays silent)
    double redraw_interval_s = 0.1; ///< at most one redraw per interval
    int width = 30;                 ///< characters of the bar itself
  };

  ProgressBar(std::ostream& out, std::string label, long total, Style style, Clock clock = &steady_seconds);
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// `done` of `total` units are done. Cheap: reads the clock and returns unless a redraw is due.
  void update(long done);
  /// Draws the final state (if anything was drawn) and ends the line. Idempotent.
  void finish();

  /// The text of the bar for `done` units after `elapsed_s` (no carriage return).
  std::string line(long done, double elapsed_s) const;

 private:
  void draw(long done, double now_s);

  std::ostream& out_;
  std::string label_;
  long total_;
  Style style_;
  Clock clock_;
  double start_s_;
  double next_draw_s_;
  long done_ = 0;
  bool shown_ = false;
  bool finished_ = false;
};

/// Training progress as a TrainingMonitor: one bar per learning policy, shown once training has gone on
/// for a second.
class TrainingProgress final : public TrainingMonitor {
 public:
  explicit TrainingProgress(std::ostream& out, ProgressBar::Clock clock = &ProgressBar::steady_seconds,
                            std::string unit = "episodes")
      : out_(out), clock_(std::move(clock)), unit_(std::move(unit)) {}
  void on_episode(const std::string& policy, int done, int total) override;

 private:
  std::ostream& out_;
  ProgressBar::Clock clock_;
  std::string unit_;  // what the count counts: "episodes", "steps"
  std::string policy_;
  std::optional<ProgressBar> bar_;
};

}  // namespace uavsim
