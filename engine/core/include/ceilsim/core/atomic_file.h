#pragma once
// A file written whole or not at all: the bytes go to a temporary sibling ("PATH.part-PID-N"),
// which Commit() flushes to disk and renames over PATH. A reader (or a run killed at any
// moment) sees the old file or the complete new one, never a part; an uncommitted temporary is
// removed when the AtomicFile goes out of scope (a kill -9 can leave one behind, never PATH).
#include <fstream>
#include <string>

namespace ceilsim {

class AtomicFile {
 public:
  // Throws InputError "PATH: cannot open for writing (why)".
  explicit AtomicFile(std::string path, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Throws InputError "PATH: write failed (why)" and leaves PATH as it was.
  void Commit();
  const std::string& temp_path() const { return temp_; }

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// The whole content at once.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace ceilsim
