// Files in and out: configs read as bounded, strictly parsed JSON; outputs written so that a
// killed run leaves the old file or the new one, never a device node or a FIFO replaced.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace reinit {

using Json = nlohmann::ordered_json;

constexpr std::size_t kMaxConfigBytes = std::size_t{64} << 20;  // a config file [bytes]
constexpr std::size_t kMaxMapBytes = std::size_t{8} << 30;      // a shard map read by merge [bytes]
constexpr int kMaxJsonDepth = 64;  // nesting of arrays and objects (a config needs 6)

// JSON text parsed strictly: nesting deeper than kMaxJsonDepth and a key given twice in one
// object are errors (ConfigError naming `name` and the key's path), as is malformed JSON
Json parse_json_strict(const std::string& text, const std::string& name);

// a regular file of at most max_bytes ("-": standard input, read up to max_bytes), parsed
// strictly; ConfigError for anything else (a device, a FIFO, a directory, a missing file)
Json read_json_file(const std::string& path, std::size_t max_bytes = kMaxConfigBytes);

// what an output path names now. stream: a character device or FIFO (written in place);
// absent and regular: written atomically. ConfigError for a directory, socket or block device.
enum class OutputKind { absent, regular, stream };
OutputKind output_kind(const std::string& path, const std::string& option);

// the same file, by device and inode after resolving links (a path that does not exist yet:
// the same name in the same folder); "-" and "" name no file
bool same_file(const std::string& a, const std::string& b);
// the standard input is this file (e.g. `reinit simulate - -o c.json < c.json`)
bool stdin_is(const std::string& path);

// a file a command reads or writes, and what names it in a message ("--output", "the config")
struct NamedPath {
  std::string role;
  std::string path;
};
// before anything runs: ConfigError (exit 2, naming both) when an output is the same file as an
// input (an input "-" is the standard input) or as another output, by same_file. An output
// that does not exist yet equals no input; two outputs that are one character device
// (/dev/null) may be. Two outputs "-" (both the standard output) are refused.
void check_distinct(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

// write all of text to fd (retrying short writes and EINTR); IoError naming path on failure
void write_all(int fd, const std::string& text, const std::string& path);

// write text to path. A regular file or a new one: a temp file in the same folder, fsync,
// rename over it (through a symbolic link: over the file it points to). A character device
// or FIFO (/dev/null, a pipe): opened and written in place. IoError when the write fails.
void write_file_atomic(const std::string& path, const std::string& text);

// the same for a file another library makes: make(tmp) creates the file at tmp (a new path in
// the target's folder), which is then fsynced and renamed over path; to a character device or
// FIFO, make writes in a private temp folder and the bytes are copied in place. A make that
// throws leaves path as it was.
void write_file_atomic_by(const std::string& path, const std::function<void(const std::string& tmp)>& make);

// text for a JSON string: itself if valid UTF-8, else with each invalid byte as \xHH
// (a file name from the command line need not be UTF-8; JSON strings must be)
std::string utf8_or_escaped(const std::string& s);

}  // namespace reinit
