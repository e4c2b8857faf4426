#include "drivers/files/staged_directory.h"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

namespace galio {
namespace fs = std::filesystem;

StagedDirectory::StagedDirectory(const std::string& target, bool overwrite) : target_(target) {
  if (target.empty()) throw std::runtime_error("no output directory given");
  std::error_code ec;
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec)) {
      throw std::runtime_error("output '" + target + "' exists and is not a directory");
    }
    if (!overwrite && !fs::is_empty(target, ec)) {
      throw std::runtime_error("output directory '" + target +
                               "' is not empty (pass --overwrite to replace it)");
    }
  }
  const fs::path absolute = fs::absolute(target).lexically_normal();
  fs::create_directories(absolute.parent_path(), ec);
  staging_ = (absolute.parent_path() / (absolute.filename().string() + ".partial-" +
                                        std::to_string(static_cast<long>(::getpid()))))
                 .string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec) {
    throw std::runtime_error("cannot create output directory '" + target +
                             "': " + (ec ? ec.message() : std::string("permission denied")));
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

std::string StagedDirectory::Path(const std::string& relative) const {
  return (fs::path(staging_) / relative).string();
}

void StagedDirectory::CreateSubdirectory(const std::string& relative) const {
  std::error_code ec;
  fs::create_directories(Path(relative), ec);
  if (ec) throw std::runtime_error("cannot create '" + Path(relative) + "': " + ec.message());
}

void StagedDirectory::Commit() {
  std::error_code ec;
  const std::string old_dir = staging_ + ".old";
  if (fs::exists(target_, ec)) {
    // Only an empty folder or an explicit overwrite gets here (checked at construction).
    fs::rename(target_, old_dir, ec);
    if (ec) throw std::runtime_error("cannot replace '" + target_ + "': " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) throw std::runtime_error("cannot move output to '" + target_ + "': " + ec.message());
  committed_ = true;
  fs::remove_all(old_dir, ec);
}

}  // namespace galio
