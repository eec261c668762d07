#pragma once
// The page's input batches: a JSON array of events, in the order they happened, turned into the
// platform's InputEvents (gui/platform.h). Coordinates are framebuffer pixels (CSS pixels times
// the page's device pixel ratio). The whole batch is checked before anything is applied: one bad
// event rejects the batch (InputError -> HTTP 400) and nothing reaches the UI.
//
//   {"t":"move","x":120.5,"y":40}              mouse position
//   {"t":"button","button":0,"down":true,"mods":0}   0 left, 1 right, 2 middle
//   {"t":"wheel","dx":0,"dy":-1}               ImGui units (one notch = 1)
//   {"t":"key","code":"KeyW","down":true,"mods":1}   KeyboardEvent.code; mods bits 1 shift,
//                                              2 control, 4 alt, 8 super (gui::mod)
//   {"t":"text","text":"3.5"}                  typed characters
//   {"t":"resize","width":1280,"height":800}   new framebuffer size
#include <string_view>
#include <vector>

#include "gui/platform.h"

namespace ceilsim::web {

struct InputLimits {
  size_t max_bytes = 64 * 1024;
  size_t max_events = 2048;
  size_t max_text = 256;         // code points in one text event
  int min_size = 16, max_size = 4096;  // resize bounds, pixels
};

struct InputBatch {
  std::vector<gui::InputEvent> events;
  int unknown_keys = 0;  // key events with a code the UI has no key for (dropped, not an error)
};

InputBatch ParseInputBatch(std::string_view body, const InputLimits& limits = {});

// KeyboardEvent.code ("KeyW", "ArrowLeft", "ShiftLeft", "Digit3", "Enter", ...) to a gui::key
// code; -1 when the UI has no such key.
int KeyFromBrowserCode(std::string_view code);

}  // namespace ceilsim::web
