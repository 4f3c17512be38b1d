#pragma once
// Internal to src/pack: a stage's progress events.
#include "robopack/pack/run.hpp"

#include <string>

namespace robopack::pack::detail {

/// Send `text` to callbacks.progress as an event of `stage` (its start when `started`).
inline void emit(const Setup& s, const Callbacks& cb, Stage stage, bool started, const std::string& text) {
  if (!cb.progress) return;
  Event e;
  e.stage = stage;
  e.stage_number = s.number(stage);
  e.stages = s.stages();
  e.stage_started = started;
  e.text = text;
  cb.progress(e);
}

}  // namespace robopack::pack::detail
