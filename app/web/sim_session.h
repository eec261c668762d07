#pragma once
// `ceilsim serve --ui sim` (the default): the simulator's own window, app/gui's UiApp, behind
// the page. The API acts through the same UiApp actions as the buttons do, so a script and a
// user's click change the simulation and the picture alike.
#include <memory>
#include <string>

#include "ceilsim/sim/scenario.h"
#include "web/web_session.h"

namespace ceilsim::web {

// Builds the session on the render thread (the UI creates GL objects). Throws InputError when
// the scenario's world cannot be loaded.
std::unique_ptr<WebSession> MakeSimSession(const Scenario& scenario);

}  // namespace ceilsim::web
