#include "core/io/file_io.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/io/error.h"

namespace reinit {

namespace {

std::string errno_text() { return std::strerror(errno); }

const char* kind_name(mode_t m) {
  if (S_ISDIR(m)) return "directory";
  if (S_ISCHR(m)) return "character device";
  if (S_ISBLK(m)) return "block device";
  if (S_ISFIFO(m)) return "FIFO";
  if (S_ISSOCK(m)) return "socket";
  return "special file";
}

// all of fd, refusing more than max bytes
std::string read_limited(int fd, const std::string& name, std::size_t max) {
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(name, "read failed: " + errno_text());
    }
    if (n == 0) return text;
    if (text.size() + static_cast<std::size_t>(n) > max)
      throw ConfigError(name, "more than " + std::to_string(max) + " bytes: not a config reinit reads");
    text.append(buf, static_cast<std::size_t>(n));
  }
}

struct FileKey {
  bool ok = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string name;  // a path that does not exist yet: its name in the folder (dev, ino)
  bool operator==(const FileKey& o) const { return ok && o.ok && dev == o.dev && ino == o.ino && name == o.name; }
};

FileKey key_of(const std::string& path) {
  FileKey k;
  if (path.empty() || path == "-") return k;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    k.ok = true, k.dev = st.st_dev, k.ino = st.st_ino;
    return k;
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  if (::stat(dir.c_str(), &st) != 0) return k;
  k.ok = true, k.dev = st.st_dev, k.ino = st.st_ino;
  k.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
  return k;
}

// a character device or FIFO: written where it is, never replaced
void write_in_place(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw IoError(path, "cannot write: " + errno_text());
  try {
    write_all(fd, text, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw IoError(path, "write failed: " + errno_text());
}

void fsync_folder(const std::string& file) {
  const std::size_t slash = file.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : file.substr(0, slash);
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);  // the rename reaches the disk; some file systems refuse, which costs nothing
    ::close(fd);
  }
}

}  // namespace

Json read_json_file(const std::string& path, std::size_t max_bytes) {
  if (path == "-") return parse_json_strict(read_limited(STDIN_FILENO, "stdin", max_bytes), "stdin");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path, "cannot open file: " + errno_text());
  if (S_ISDIR(st.st_mode)) throw ConfigError(path, "is a directory, not a JSON file");
  if (!S_ISREG(st.st_mode))
    throw ConfigError(path, std::string("is a ") + kind_name(st.st_mode) +
                                ", not a regular file: give a JSON file, or '-' to read standard input");
  if (static_cast<std::size_t>(st.st_size) > max_bytes)
    throw ConfigError(path, std::to_string(st.st_size) + " bytes, more than the limit of " +
                                std::to_string(max_bytes) + ": not a config reinit reads");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw ConfigError(path, "cannot open file: " + errno_text());
  std::string text;
  try {
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) throw ConfigError(path, "changed while opened: not a regular file");
    text = read_limited(fd, path, max_bytes);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return parse_json_strict(text, path);
}

OutputKind output_kind(const std::string& path, const std::string& option) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return OutputKind::absent;
  if (S_ISREG(st.st_mode)) return OutputKind::regular;
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return OutputKind::stream;
  if (S_ISDIR(st.st_mode)) throw ConfigError(option, "'" + path + "' is a directory; give a file path");
  throw ConfigError(option, "'" + path + "' is a " + kind_name(st.st_mode) +
                                ": reinit writes regular files, character devices and FIFOs only");
}

bool same_file(const std::string& a, const std::string& b) { return key_of(a) == key_of(b); }

bool stdin_is(const std::string& path) {
  struct stat in {}, st {};
  if (::fstat(STDIN_FILENO, &in) != 0 || !S_ISREG(in.st_mode)) return false;
  return ::stat(path.c_str(), &st) == 0 && st.st_dev == in.st_dev && st.st_ino == in.st_ino;
}

namespace {
bool is_char_device(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

[[noreturn]] void refuse_same(const NamedPath& out, const NamedPath& other) {
  throw ConfigError(out.role, "'" + out.path + "' is the same file as " + other.role + " '" + other.path +
                                  "': give another path (reinit never writes over a file it reads, nor one file twice)");
}
}  // namespace

void check_distinct(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& o = outputs[i];
    if (o.path == "-")
      for (size_t k = 0; k < i; ++k)
        if (outputs[k].path == "-")
          throw ConfigError(o.role, "'-' (standard output) is also " + outputs[k].role +
                                        "'s: only one output can go to standard output; give a file for one of them");
    if (o.path.empty() || o.path == "-") continue;
    for (const NamedPath& in : inputs)
      if (in.path == "-" ? stdin_is(o.path) : same_file(o.path, in.path)) refuse_same(o, in);
    for (size_t k = 0; k < i; ++k)
      if (same_file(o.path, outputs[k].path) && !is_char_device(o.path)) refuse_same(o, outputs[k]);
  }
}

void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, "write failed: " + errno_text());
    }
    off += static_cast<std::size_t>(n);
  }
}

namespace {

// where a replacing write goes (through a link: the file it points to), and the mode it keeps
struct Target {
  std::string path;
  mode_t mode = 0666;  // a new file: as the umask allows
  bool existed = false;
};

Target target_of(const std::string& path) {
  Target t{path};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    t.existed = true;
    t.mode = st.st_mode & 07777;  // a replaced file keeps its permissions
    // through a symbolic link: replace the file it points to and keep the link
    if (char* real = ::realpath(path.c_str(), nullptr)) {
      t.path = real;
      std::free(real);
    }
  }
  return t;
}

std::string temp_beside(const std::string& target) {
  static std::atomic<unsigned> serial{0};
  return target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(serial++);
}

// the temp file fsynced (its mode set when it replaces a file), renamed over the target
void commit_temp(int fd, const std::string& tmp, const Target& t, const std::string& path) {
  try {
    if (t.existed && ::fchmod(fd, t.mode) != 0) throw IoError(path, "cannot set permissions: " + errno_text());
    if (::fsync(fd) != 0) throw IoError(path, "write failed: " + errno_text());
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0 || std::rename(tmp.c_str(), t.path.c_str()) != 0) {
    const std::string e = errno_text();
    ::unlink(tmp.c_str());
    throw IoError(path, "write failed: " + e);
  }
  fsync_folder(t.path);
}

std::string read_whole(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError(path, "cannot read back: " + errno_text());
  std::string out;
  char buf[1 << 16];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
  std::fclose(f);
  return out;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  if (output_kind(path, "") == OutputKind::stream) return write_in_place(path, text);
  const Target t = target_of(path);
  const std::string tmp = temp_beside(t.path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, t.mode);
  if (fd < 0) throw IoError(path, "cannot write: " + errno_text());
  try {
    write_all(fd, text, path);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  commit_temp(fd, tmp, t, path);
}

void write_file_atomic_by(const std::string& path, const std::function<void(const std::string&)>& make) {
  if (output_kind(path, "") == OutputKind::stream) {  // made in a private temp folder, then copied in place
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/reinit-out.XXXXXX";
    if (!::mkdtemp(pattern.data())) throw IoError(path, "cannot make a temp folder: " + errno_text());
    const std::string folder = pattern;
    const std::string tmp = folder + "/out";
    try {
      make(tmp);
      write_in_place(path, read_whole(tmp));
    } catch (...) {
      ::unlink(tmp.c_str());
      ::rmdir(folder.c_str());
      throw;
    }
    ::unlink(tmp.c_str());
    ::rmdir(folder.c_str());
    return;
  }
  const Target t = target_of(path);
  const std::string tmp = temp_beside(t.path);
  try {
    make(tmp);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const std::string e = errno_text();
    ::unlink(tmp.c_str());
    throw IoError(path, "cannot write: " + e);
  }
  commit_temp(fd, tmp, t, path);
}

std::string utf8_or_escaped(const std::string& s) {
  std::string out;
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = p[i];
    // length of a well-formed sequence starting here (0: not one), RFC 3629
    std::size_t len = c < 0x80 ? 1 : (c >= 0xc2 && c <= 0xdf) ? 2 : (c >= 0xe0 && c <= 0xef) ? 3 : (c >= 0xf0 && c <= 0xf4) ? 4 : 0;
    if (len > 1) {
      if (i + len > n) len = 0;
      for (std::size_t k = 1; len && k < len; ++k)
        if ((p[i + k] & 0xc0) != 0x80) len = 0;
      if (len == 3 && ((c == 0xe0 && p[i + 1] < 0xa0) || (c == 0xed && p[i + 1] > 0x9f))) len = 0;  // overlong, surrogate
      if (len == 4 && ((c == 0xf0 && p[i + 1] < 0x90) || (c == 0xf4 && p[i + 1] > 0x8f))) len = 0;  // overlong, > U+10FFFF
    }
    if (len == 0) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", c);
      out += b;
      ++i;
    } else {
      out.append(s, i, len);
      i += len;
    }
  }
  return out;
}

}  // namespace reinit
