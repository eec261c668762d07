#pragma once
// `ceilsim serve --ui sim` (the default): the simulator's own window, app/gui's UiApp, behind
// the page. The API acts through the same UiApp actions as the buttons do, so a script and a
// user's click change the simulation and the picture alike.
#include <memory>
#include <string>

#include "ceilsim/sim/scenario.h"
#include "gui/file_access.h"
#include "web/web_session.h"

namespace ceilsim::web {

// Builds the session on the render thread (the UI creates GL objects). Throws InputError when
// the scenario's world cannot be loaded. `files`: what a browser may name (names only).
std::unique_ptr<WebSession> MakeSimSession(const Scenario& scenario, const gui::FileAccess& files);

}  // namespace ceilsim::web
