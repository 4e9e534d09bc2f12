#include "apps/progress.hpp"

#include <algorithm>
#include <cmath>

namespace sph::app {

std::string formatDuration(double s) {
    char buf[64];
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 10) {
        std::snprintf(buf, sizeof buf, "%.2g s", s);
    } else if (s < 60) {
        std::snprintf(buf, sizeof buf, "%.0f s", s);
    } else if (s < 3600) {
        const auto t = static_cast<long>(std::lround(s));
        std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    } else {
        const auto t = static_cast<long>(std::lround(s / 60));
        std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 60, t % 60);
    }
    return buf;
}

std::string formatRate(double r) {
    if (!std::isfinite(r) || r <= 0) return "0";
    char buf[32];
    const int e = static_cast<int>(std::floor(std::log10(r)));
    double m = r / std::pow(10.0, e);
    int ee = e;
    if (std::lround(m * 10) >= 100) m /= 10, ++ee; // 9.96 -> 1.0e(e+1)
    std::snprintf(buf, sizeof buf, "%.1fe%d", m, ee);
    return buf;
}

Progress::Progress(Mode mode, std::FILE* out)
    : mode_(mode), out_(out), start_(std::chrono::steady_clock::now()), lastDraw_() {}

Progress::~Progress() {
    clear();
}

void Progress::update(double fraction, std::int64_t step, double time, double dt, double rate, bool force) {
    if (mode_ != Mode::Bar) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && drawn_ && now - lastDraw_ < std::chrono::milliseconds(100)) return;
    lastDraw_ = now;
    fraction = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    constexpr int width = 24;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    const std::string eta = fraction > 0 ? formatDuration(elapsed * (1 - fraction) / fraction) : "?";
    std::fprintf(out_, "\r[%s] %3d%% step %lld t=%.4g dt=%.1e ETA %s %s particle-steps/s\033[K", bar.c_str(),
                 static_cast<int>(fraction * 100), static_cast<long long>(step), time, dt, eta.c_str(),
                 formatRate(rate).c_str());
    std::fflush(out_);
    drawn_ = true;
}

void Progress::clear() {
    if (!drawn_) return;
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
    drawn_ = false;
}

void Progress::line(const std::string& text) {
    if (mode_ != Mode::Lines) return; // on a terminal the bar shows the progress
    std::fprintf(out_, "%s\n", text.c_str());
    std::fflush(out_);
}

void Progress::summary(const std::string& text) {
    if (mode_ == Mode::Quiet) return;
    clear();
    std::fprintf(out_, "%s\n", text.c_str());
    std::fflush(out_);
}

void Phases::finished(const std::string& name, double seconds) {
    if (mode_ == Progress::Mode::Quiet) return;
    const std::string text = name + " " + formatDuration(seconds);
    if (mode_ == Progress::Mode::Lines) {
        std::fprintf(out_, "sph: %s\n", text.c_str());
    } else {
        line_ += (line_.empty() ? "" : ", ") + text;
        std::fprintf(out_, "\rsph: %s\033[K", line_.c_str());
    }
    std::fflush(out_);
}

void Phases::begin(const std::string& name) {
    end();
    current_ = name;
    start_ = std::chrono::steady_clock::now();
    if (mode_ != Progress::Mode::Bar) return;
    std::fprintf(out_, "\rsph: %s%s%s ...\033[K", line_.c_str(), line_.empty() ? "" : ", ", name.c_str());
    std::fflush(out_);
}

void Phases::progress(double fraction) {
    if (mode_ != Progress::Mode::Bar || current_.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - lastDraw_ < std::chrono::milliseconds(100)) return;
    lastDraw_ = now;
    const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100);
    std::fprintf(out_, "\rsph: %s%s%s %d %% ...\033[K", line_.c_str(), line_.empty() ? "" : ", ", current_.c_str(),
                 percent);
    std::fflush(out_);
}

void Phases::end() {
    if (current_.empty()) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string name = current_;
    current_.clear();
    finished(name, s);
}

void Phases::done() {
    end();
    if (mode_ == Progress::Mode::Bar && !line_.empty()) {
        std::fprintf(out_, "\n");
        std::fflush(out_);
    }
    line_.clear();
}

} // namespace sph::app
