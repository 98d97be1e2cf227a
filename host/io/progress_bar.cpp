#include "io/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>

namespace ratslam {

ProgressBar::ProgressBar(long long total, std::FILE* stream)
    : total_(total),
      stream_(stream),
      enabled_(isatty(fileno(stream)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

double ProgressBar::rate(long long done) const {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
}

void ProgressBar::update(long long done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done);
}

void ProgressBar::finish(long long done) {
  if (!enabled_) return;
  draw(done);
  std::fputc('\n', stream_);
}

void ProgressBar::draw(long long done) {
  constexpr int kWidth = 30;
  if (total_ > 0) {
    const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stream_, "\r[%.*s%*s] %lld/%lld frames, %.1f fps", filled,
                 "##############################", kWidth - filled, "", done, total_, rate(done));
  } else {
    std::fprintf(stream_, "\r%lld frames, %.1f fps", done, rate(done));
  }
  std::fflush(stream_);
}

}  // namespace ratslam
