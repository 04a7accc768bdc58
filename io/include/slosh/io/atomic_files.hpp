#pragma once
// Files that a reader never sees half-written. Each file is written to a temporary name beside
// its final one (<path>.tmp.<pid>.<n>) and synced; a group of files that belong together (a
// run's results, a record's text and summary) is renamed into place only once every one of them
// is complete, and on failure nothing of the group is left behind.

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace slosh::io {

/// A file that could not be written or put in place. what() names the path, the step and the
/// system's reason, for logs; reason() and brief() hold no directory, for the texts clients see.
class WriteError : public std::runtime_error {
 public:
  /// path: the file's final name; step: what failed ("cannot write the temporary file");
  /// error: the errno of the failing call.
  WriteError(const std::string& path, const std::string& step, int error);

  /// The errno of the failing call (ENOSPC for a full disk, EDQUOT, EROFS, EIO, ...).
  int error() const { return error_; }

  /// The final name of the file that could not be written.
  const std::string& path() const { return path_; }

  /// The system's reason in lower case, e.g. "no space left on device".
  std::string reason() const;

  /// The file's base name and the reason, e.g. "result.h5: no space left on device".
  std::string brief() const;

 private:
  std::string path_;
  int error_;
};

/// Writes all of bytes to the open file descriptor fd, or throws WriteError for path (the final
/// name of the file being written) with the errno of the failing call.
using WriteBytes = std::function<void(int fd, std::string_view bytes, const std::string& path)>;

/// The WriteBytes of every writer by default: write(2) until every byte is written (EINTR is
/// retried, a short write continues).
void write_all(int fd, std::string_view bytes, const std::string& path);

/// A group of files written all or nothing. add() writes and syncs each file under a temporary
/// name at once; commit() renames them all over their final names and syncs their directories.
/// Until commit() has returned, no final name has changed; a group destroyed before that, or a
/// commit() that fails, removes every file of the group it wrote (temporaries and those already
/// renamed), so that a failure leaves nothing of the group behind. Not for use from several
/// threads at once.
class FileGroup {
 public:
  /// write: how bytes reach a file descriptor (tests substitute one that fails).
  explicit FileGroup(WriteBytes write = write_all);
  ~FileGroup();
  FileGroup(const FileGroup&) = delete;
  FileGroup& operator=(const FileGroup&) = delete;

  /// Writes bytes to a new temporary file beside path and syncs it. Throws WriteError naming
  /// path; the temporary is then removed (and the rest of the group with the destructor).
  void add(const std::string& path, std::string_view bytes);

  /// Names a file that commit() removes once the others are in place (a stale companion that
  /// the new group no longer has); it need not exist.
  void remove_on_commit(const std::string& path);

  /// Renames every added file over its final name, removes the files of remove_on_commit and
  /// syncs the directories (best effort). Throws WriteError when a rename or a removal fails,
  /// after removing every file of the group.
  void commit();

 private:
  struct Staged {
    std::string path;  // final name
    std::string tmp;   // temporary name, empty once renamed
  };
  void discard() noexcept;

  WriteBytes write_;
  std::vector<Staged> staged_;
  std::vector<std::string> removals_;
  bool committed_ = false;
};

/// Writes text to path atomically: a FileGroup of one file. Throws WriteError naming the path;
/// no temporary file is left behind.
void write_file_atomic(const std::string& path, std::string_view text,
                       const WriteBytes& write = write_all);

/// A name for a temporary file in the directory of path, unique among the writers of all
/// processes on the host: path + ".tmp.<pid>.<counter>".
std::string temporary_path_for(const std::string& path);

}  // namespace slosh::io
