#include "uavsim/common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace fs = std::filesystem;

std::string non_regular_file_kind(const fs::path& path) {
  struct stat status;
  if (::stat(path.c_str(), &status) != 0) return "";  // missing (or unreadable: the write will say)
  switch (status.st_mode & S_IFMT) {
    case S_IFREG: return "";
    case S_IFDIR: return "a directory";
    case S_IFCHR: return "a character device";
    case S_IFBLK: return "a block device";
    case S_IFIFO: return "a FIFO";
    case S_IFSOCK: return "a socket";
    default: return "not a regular file";
  }
}

void check_replaceable_file(const fs::path& path, const std::string& what) {
  const std::string kind = non_regular_file_kind(path);
  if (kind.empty()) return;
  const std::string named = what == path.string() ? what : what + ": " + path.string();
  throw InputError(named + " exists and is " + kind + ", not a regular file; it is left untouched");
}

namespace {

/// A file written under its temporary name, not yet renamed: the temporary is removed unless committed.
class PendingFile {
 public:
  PendingFile(const fs::path& path, std::string_view content)
      : path_(path), temporary_(path.string() + ".tmp-" + std::to_string(::getpid())) {
    check_replaceable_file(path_, path_.string());
    const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail_without_temporary();
    written_ = true;
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int saved = errno;
        ::close(fd);
        errno = saved;
        fail("write");
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
      const int saved = errno;
      ::close(fd);
      errno = saved;
      fail("fsync");
    }
    if (::close(fd) != 0) fail("close");
  }
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  PendingFile(PendingFile&& other) noexcept
      : path_(std::move(other.path_)), temporary_(std::move(other.temporary_)), written_(other.written_) {
    other.written_ = false;
  }
  ~PendingFile() {
    if (written_) ::unlink(temporary_.c_str());
  }

  void commit() {
    if (::rename(temporary_.c_str(), path_.c_str()) != 0) fail("rename");
    written_ = false;
  }

 private:
  [[noreturn]] void fail_without_temporary() {
    throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
  }
  [[noreturn]] void fail(const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary_.c_str());
    written_ = false;
    throw std::runtime_error("cannot write " + path_.string() + ": " + what + ": " + reason);
  }

  fs::path path_;
  std::string temporary_;
  bool written_ = false;
};

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) { PendingFile(path, content).commit(); }

void write_files_atomically(const std::vector<OutputFile>& files) {
  // The directories this call creates, outermost first, so that a failure can take them away again.
  std::vector<fs::path> created;
  try {
    for (const OutputFile& file : files) {
      std::vector<fs::path> missing;
      for (fs::path dir = fs::absolute(file.path).parent_path(); !fs::exists(dir); dir = dir.parent_path()) {
        missing.push_back(dir);
      }
      for (auto dir = missing.rbegin(); dir != missing.rend(); ++dir) {
        std::error_code ec;
        if (!fs::create_directory(*dir, ec) && ec) {
          throw std::runtime_error("cannot create the directory " + dir->string() + ": " + ec.message());
        }
        created.push_back(*dir);
      }
    }
    std::vector<PendingFile> pending;
    pending.reserve(files.size());
    for (const OutputFile& file : files) pending.emplace_back(file.path, file.content);
    for (PendingFile& file : pending) file.commit();
  } catch (...) {
    // Innermost first; a directory that is not empty (a file committed before a rename failed) stays.
    for (auto dir = created.rbegin(); dir != created.rend(); ++dir) ::rmdir(dir->c_str());
    throw;
  }
}

namespace {

/// Whether an entry can be created in the existing directory `dir`: one is made and removed at once (access()
/// would let root through on /proc, where nothing can be created); its error otherwise.
std::string creation_error(const std::filesystem::path& dir) {
  std::string probe = (dir / ".uavsim-probe-XXXXXX").string();
  if (::mkdtemp(probe.data()) == nullptr) return std::strerror(errno);
  ::rmdir(probe.c_str());
  return "";
}

}  // namespace

void check_output_dir(const std::filesystem::path& dir, const std::string& option,
                      const std::vector<std::string>& files) {
  std::filesystem::path existing = std::filesystem::absolute(dir).lexically_normal();
  std::error_code ec;
  while (!std::filesystem::exists(existing, ec) && existing.has_relative_path()) existing = existing.parent_path();
  if (!std::filesystem::is_directory(existing, ec)) {
    throw InputError(option + ": " + existing.string() + " is not a writable directory");  // as python/uavsim says
  }
  if (const std::string error = creation_error(existing); !error.empty()) {
    throw InputError(option + ": " + existing.string() + " is not a writable directory (" + error + ")");
  }
  for (const std::string& file : files) check_replaceable_file(dir / file, option);
}

void check_output_file(const std::filesystem::path& path, const std::string& option) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) throw InputError(option + ": the directory " + dir.string() + " does not exist");
  check_output_dir(dir, option, {path.filename().string()});
}

}  // namespace uavsim
