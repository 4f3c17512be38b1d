#include "robopack/core/status.hpp"

#include "robopack/core/error.hpp"

#include <string>

namespace robopack {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::partial: return "partial";
    case Status::failed: return "failed";
  }
  return "failed";
}

Status parse_status(std::string_view text) {
  for (const Status s : {Status::ok, Status::partial, Status::failed})
    if (to_string(s) == text) return s;
  throw Error("unknown status '" + std::string(text) + "' (expected ok, partial or failed)");
}

Status worst(Status a, Status b) { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }

Status status_of_count(long done, long total) {
  if (total <= 0 || done <= 0) return Status::failed;
  return done >= total ? Status::ok : Status::partial;
}

int exit_code(Status s) {
  switch (s) {
    case Status::ok: return kExitOk;
    case Status::partial: return kExitPartial;
    case Status::failed: return kExitFailed;
  }
  return kExitFailed;
}

}  // namespace robopack
