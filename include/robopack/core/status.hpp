#pragma once
/// @file
/// What a result says about itself, and the exit code a command maps it to: one scheme for
/// every command (README, "Exit codes").
///
/// | status    | exit | meaning                                                              |
/// |-----------|------|----------------------------------------------------------------------|
/// | ok        | 0    | the stage ran and its result is complete and valid                   |
/// | (error)   | 1    | bad input, bad options or an internal error; nothing written         |
/// | partial   | 2    | the stage ran and its result falls short: items left unpacked, not   |
/// |           |      | within tolerance, without a motion, not placed; batch lines failed   |
/// | failed    | 3    | the stage ran and nothing usable came out (no item packed, the       |
/// |           |      | simulation failed, every batch line failed)                          |
/// | (stopped) | 130  | interrupted by SIGINT or SIGTERM                                     |

#include <string_view>

namespace robopack {

/// A result's verdict on itself (OMPL's PlannerStatus, ceres' termination type).
enum class Status {
  ok,       ///< Complete and valid.
  partial,  ///< Ran, but falls short (see the file comment).
  failed,   ///< Ran, nothing usable came out.
};

/// "ok", "partial" or "failed" (the `status` field of every result file).
std::string_view to_string(Status s);

/// The status named `text`; throws robopack::Error if it names none.
Status parse_status(std::string_view text);

/// The worse of two: failed over partial over ok.
Status worst(Status a, Status b);

/// The status of a count of `done` of `total` things: ok when all are done, failed when none
/// is (or there are none), partial in between.
Status status_of_count(long done, long total);

/// Exit code of a command whose result has status `s`: 0, 2 or 3.
int exit_code(Status s);

inline constexpr int kExitOk = 0;            ///< Status::ok.
inline constexpr int kExitError = 1;         ///< Bad input, bad options, internal error.
inline constexpr int kExitPartial = 2;       ///< Status::partial.
inline constexpr int kExitFailed = 3;        ///< Status::failed.
inline constexpr int kExitInterrupted = 130; ///< SIGINT or SIGTERM (128 + SIGINT).

}  // namespace robopack
