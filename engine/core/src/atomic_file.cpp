#include "ceilsim/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "ceilsim/core/error.h"

namespace ceilsim {

namespace {
std::atomic<unsigned> counter{0};
}

AtomicFile::AtomicFile(std::string path, bool binary)
    : path_(std::move(path)),
      temp_(path_ + ".part-" + std::to_string(getpid()) + "-" + std::to_string(counter++)) {
  out_.open(temp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw InputError(path_ + ": cannot open for writing (" + std::strerror(errno) + ")");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::remove(temp_.c_str());
}

void AtomicFile::Commit() {
  out_.flush();
  const bool ok = bool(out_);
  out_.close();
  std::string why;
  if (!ok || out_.fail()) {
    why = "the stream failed";
  } else {
    // The bytes reach the disk before the name does (a crash must not leave an empty PATH).
    const int fd = open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || fsync(fd) != 0) why = std::strerror(errno);
    if (fd >= 0) close(fd);
    if (why.empty() && std::rename(temp_.c_str(), path_.c_str()) != 0) why = std::strerror(errno);
  }
  if (!why.empty()) {
    std::remove(temp_.c_str());
    committed_ = true;  // nothing left to remove
    throw InputError(path_ + ": write failed (" + why + ")");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  AtomicFile f(path);
  f.stream().write(bytes.data(), std::streamsize(bytes.size()));
  f.Commit();
}

}  // namespace ceilsim
