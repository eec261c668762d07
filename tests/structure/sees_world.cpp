// Compiled against one module's include paths and libraries. For the robot, mapping,
// localization and landmarks modules this must FAIL to compile: they cannot reach the world
// or the true pose. For the simulation (the control case) it must compile and link.
#include "ceilsim/world/world.h"

int main() {
  ceilsim::World w;
  return w.Occupied(Eigen::Vector3d::Zero()) ? 0 : 1;
}
