#pragma once
/// @file
/// @brief Terminal reporting of the `sph` command: a progress bar redrawn in place on a terminal, plain lines off one.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace sph::app {

/// @brief "0.12 s", "3 s", "2m05s", "1h02m".
std::string formatDuration(double seconds);
/// @brief A rate in compact scientific form: "1.2e6".
std::string formatRate(double perSecond);

/// @brief Where run reports go and how: a bar redrawn at most ~10x/s (terminal), one line per event (not a
/// terminal), or nothing (--quiet).
class Progress {
public:
    enum class Mode { Bar, Lines, Quiet };

    explicit Progress(Mode mode, std::FILE* out = stderr);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    Mode mode() const { return mode_; }

    /// @brief Redraws the bar (Bar mode, at most every 0.1 s unless force): fraction done, step, time, last dt,
    /// ETA from the elapsed time, and throughput.
    void update(double fraction, std::int64_t step, double time, double dt, double particleStepsPerSecond,
                bool force = false);
    /// @brief A line per event (a snapshot written): Lines mode only (the bar shows progress on a terminal).
    void line(const std::string& text);
    /// @brief A line printed in every mode but Quiet, even in Bar mode (the summary).
    void summary(const std::string& text);
    /// @brief Removes the bar from the screen.
    void clear();

private:
    Mode mode_;
    std::FILE* out_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_, lastDraw_;
};

/// @brief The phases of a run's construction (parse, particles, relaxation, first evaluation), each reported with its
/// time: off a terminal one line per phase as it ends ("sph: particles 1.2 s"); on a terminal one line redrawn in
/// place, the phase under way last with its share done when it reports one ("sph: parse 0.01 s, particles 1.2 s,
/// relaxation 40 % ..."), ended when done() is called.
class Phases {
public:
    explicit Phases(Progress::Mode mode, std::FILE* out = stderr) : mode_(mode), out_(out) {}
    ~Phases() { done(); }
    Phases(const Phases&) = delete;
    Phases& operator=(const Phases&) = delete;

    /// @brief A phase that already took `seconds` (the scene's parsing, before this reporter existed).
    void finished(const std::string& name, double seconds);
    /// @brief Ends the phase under way (if any) and starts `name`.
    void begin(const std::string& name);
    /// @brief The share of the phase under way that is done (0..1): on a terminal, shown after its name (redrawn at
    /// most ~10x/s); off one, nothing (the phase's line with its time comes at its end).
    void progress(double fraction);
    /// @brief Ends the phase under way and the line.
    void done();

private:
    void end();
    Progress::Mode mode_;
    std::FILE* out_;
    std::string current_, line_;
    std::chrono::steady_clock::time_point start_, lastDraw_;
};

} // namespace sph::app
