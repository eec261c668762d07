#include "ceilsim/sweep/atomic_file.h"

#include <fstream>
#include <sstream>

namespace ceilsim::sweep {

bool ReadWholeFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

}  // namespace ceilsim::sweep
