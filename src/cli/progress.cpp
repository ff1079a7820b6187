#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace uavsim {

namespace {

/// "0:07", "12:34", "1:02:03".
std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  }
  return buffer;
}

/// "950", "12.3k", "1.2M" per second.
std::string rate_text(double per_s) {
  char buffer[32];
  if (per_s >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.1fM", per_s / 1e6);
  } else if (per_s >= 1e4) {
    std::snprintf(buffer, sizeof buffer, "%.1fk", per_s / 1e3);
  } else if (per_s >= 10) {
    std::snprintf(buffer, sizeof buffer, "%.0f", per_s);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.2f", per_s);
  }
  return buffer;
}

}  // namespace

bool progress_wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

double ProgressBar::steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ProgressBar::ProgressBar(std::ostream& out, std::string label, long total, Style style, Clock clock)
    : out_(out), label_(std::move(label)), total_(std::max(0L, total)), style_(std::move(style)),
      clock_(std::move(clock)), start_s_(clock_()), next_draw_s_(start_s_ + style_.show_after_s) {}

void ProgressBar::update(long done) {
  done_ = done;
  const double now_s = clock_();
  if (now_s < next_draw_s_ || finished_) return;
  draw(done, now_s);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!shown_) return;
  out_ << '\r' << line(done_, clock_() - start_s_) << "\033[K\n" << std::flush;
}

void ProgressBar::draw(long done, double now_s) {
  out_ << '\r' << line(done, now_s - start_s_) << "\033[K" << std::flush;
  shown_ = true;
  next_draw_s_ = now_s + style_.redraw_interval_s;
}

std::string ProgressBar::line(long done, double elapsed_s) const {
  done = std::clamp(done, 0L, total_);
  const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(fraction * style_.width);
  std::string text = label_ + "  [" + std::string(filled, '#') + std::string(style_.width - filled, '.') + "]  " +
                     std::to_string(done) + "/" + std::to_string(total_) + "  " +
                     std::to_string(static_cast<int>(fraction * 100.0)) + "%";
  if (elapsed_s > 0.0 && done > 0) {
    const double rate = static_cast<double>(done) / elapsed_s;
    text += "  " + rate_text(rate) + " " + style_.unit + "/s";
    text += done < total_ ? "  ETA " + clock_text(static_cast<double>(total_ - done) / rate)
                          : "  in " + clock_text(elapsed_s);
  }
  return text;
}

void TrainingProgress::on_episode(const std::string& policy, int done, int total) {
  if (!bar_ || policy != policy_) {
    bar_.reset();
    policy_ = policy;
    ProgressBar::Style style;
    style.unit = unit_;
    style.show_after_s = 1.0;
    bar_.emplace(out_, policy, total, style, clock_);
  }
  bar_->update(done);
  if (done >= total) bar_.reset();
}

}  // namespace uavsim
