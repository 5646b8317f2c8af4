#include "core/progress.h"

namespace citymorph {

std::string stage_summary(const StageRecord& r) {
  char line[256];
  if (r.name.rfind("write ", 0) == 0 || r.name.rfind("check ", 0) == 0)
    std::snprintf(line, sizeof line, "%s: %.2f s", r.name.c_str(), r.seconds);
  else
    std::snprintf(line, sizeof line, "%s: %zu buildings, %zu edges, %.2f s", r.name.c_str(), r.after.buildings,
                  r.after.edges, r.seconds);
  return line;
}

void StreamProgress::stage_started(const std::string& stage) {
  std::lock_guard lock(mutex_);
  stage_ = stage;
  started_ = Clock::now();
  drawn_once_ = false;
  if (live_) {
    std::fprintf(out_, "\r\033[K%s ...", stage.c_str());
    std::fflush(out_);
  }
}

void StreamProgress::advance(std::size_t done, std::size_t total, const std::string& unit) {
  if (!live_) return;
  std::lock_guard lock(mutex_);
  const Clock::time_point now = Clock::now();
  if (drawn_once_ && now - drawn_ < std::chrono::milliseconds(100) && done != total) return;
  drawn_ = now;
  drawn_once_ = true;
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  if (total)
    std::fprintf(out_, "\r\033[K%s: %zu of %zu %s, %.0f%%, %.1f s", stage_.c_str(), done, total, unit.c_str(),
                 100.0 * static_cast<double>(done) / static_cast<double>(total), elapsed);
  else
    std::fprintf(out_, "\r\033[K%s: %zu %s, %.1f s", stage_.c_str(), done, unit.c_str(), elapsed);
  std::fflush(out_);
}

void StreamProgress::stage_finished(const StageRecord& record, const CityModel&) {
  std::lock_guard lock(mutex_);
  std::fprintf(out_, "%s%s\n", live_ ? "\r\033[K" : "", stage_summary(record).c_str());
  std::fflush(out_);
}

}  // namespace citymorph
