// Files written to temporary names, synced and renamed into place, alone or as a group.

#include "slosh/io/atomic_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <system_error>

namespace slosh::io {

namespace {

std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash + 1);
}

// best effort: the files are in place either way, so a failing directory sync is not reported
void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

WriteError::WriteError(const std::string& path, const std::string& step, int error)
    : std::runtime_error(path + ": " + step + ": " + std::generic_category().message(error)),
      path_(path),
      error_(error) {}

std::string WriteError::reason() const {
  std::string text = std::generic_category().message(error_);
  if (!text.empty()) text[0] = char(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

std::string WriteError::brief() const { return base_name(path_) + ": " + reason(); }

void write_all(int fd, std::string_view bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw WriteError(path, "cannot write the temporary file", errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
         std::to_string(counter.fetch_add(1));
}

FileGroup::FileGroup(WriteBytes write) : write_(write ? std::move(write) : WriteBytes(write_all)) {}

FileGroup::~FileGroup() {
  if (!committed_) discard();
}

void FileGroup::discard() noexcept {
  for (const Staged& s : staged_) ::unlink(s.tmp.empty() ? s.path.c_str() : s.tmp.c_str());
  staged_.clear();
}

void FileGroup::add(const std::string& path, std::string_view bytes) {
  const std::string tmp = temporary_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, "cannot create a temporary file", errno);
  staged_.push_back({path, tmp});
  // a full disk shows at write(), or only at fsync() or close() on file systems that allocate late
  try {
    write_(fd, bytes, path);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    staged_.pop_back();
    throw;
  }
  const auto fail = [&](const char* step, int err, bool open) {
    if (open) ::close(fd);
    ::unlink(tmp.c_str());
    staged_.pop_back();
    return WriteError(path, step, err);
  };
  if (::fsync(fd) != 0) throw fail("cannot sync the temporary file", errno, true);
  if (::close(fd) != 0) throw fail("cannot close the temporary file", errno, false);
}

void FileGroup::remove_on_commit(const std::string& path) { removals_.push_back(path); }

void FileGroup::commit() {
  for (Staged& s : staged_) {
    if (std::rename(s.tmp.c_str(), s.path.c_str()) != 0) {
      const int err = errno;
      const std::string path = s.path;  // discard() clears staged_
      discard();
      throw WriteError(path, "cannot rename the temporary file", err);
    }
    s.tmp.clear();
  }
  for (const std::string& path : removals_) {
    if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
      const int err = errno;
      discard();
      throw WriteError(path, "cannot remove the stale file", err);
    }
  }
  committed_ = true;
  std::vector<std::string> dirs;
  for (const Staged& s : staged_) dirs.push_back(directory_of(s.path));
  for (const std::string& path : removals_) dirs.push_back(directory_of(path));
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    bool seen = false;
    for (std::size_t j = 0; j < i; ++j) seen = seen || dirs[j] == dirs[i];
    if (!seen) sync_directory(dirs[i]);
  }
}

void write_file_atomic(const std::string& path, std::string_view text, const WriteBytes& write) {
  FileGroup group(write);
  group.add(path, text);
  group.commit();
}

}  // namespace slosh::io
