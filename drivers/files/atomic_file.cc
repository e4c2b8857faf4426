#include "drivers/files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace galio {
namespace {

// Removes the temporary file unless released (the rename took it).
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  ~TempFile() {
    if (!path_.empty()) std::remove(path_.c_str());
  }
  const std::string& path() const { return path_; }
  void Release() { path_.clear(); }

 private:
  std::string path_;
};

}  // namespace

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  // Same folder, so the rename stays on one file system and is atomic.
  TempFile temp(path + ".tmp-" + std::to_string(static_cast<long>(::getpid())));
  {
    std::ofstream out(temp.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + path + "': cannot create a file there");
    write(out);
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + path + "': write failed (disk full?)");
  }
  // The data must be on disk before the name points at it.
  const int fd = ::open(temp.path().c_str(), O_RDONLY);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) throw std::runtime_error("cannot write '" + path + "': fsync failed");
  if (std::rename(temp.path().c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot write '" + path + "': rename failed");
  }
  temp.Release();
}

}  // namespace galio
