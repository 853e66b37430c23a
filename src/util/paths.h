// paths.h: where rayfilm reads and writes files (images, checkpoints): checked before any work
// is done, so that no output lands where it cannot be written or on a file the command reads.
#pragma once
#include <string>
#include <vector>

namespace rf {

// The directory part of a path ("." for a bare name, "/" for a file in the root).
std::string directory_of(const std::string& path);

// Throws std::invalid_argument starting "FLAG PATH: " when no file could be written at `path`:
// its directory missing or not a directory, the name a directory or another non-regular file,
// longer than the file system allows, or `probe` (the temporary file the writer will use, in
// the same directory) not creatable (a read-only file system, /proc, no write permission).
void check_destination(const std::string& path, const std::string& flag, const std::string& probe);

// Throws std::invalid_argument "WHAT PATH: does not exist | is a directory | is not a regular
// file (a FIFO, socket or device)" unless `path` names a regular file (after links): what
// every reader checks before it opens a file, since opening a FIFO waits for a writer forever.
void require_regular_file(const std::string& path, const std::string& what);

// The file a writer writes before it renames it onto `target`: beside it (so that the rename is
// atomic), named for what it is, this host and this process (DIR/.rayfilm-KIND-HOST-PID.EXT),
// short enough to fit beside a name near the file system's limit.
std::string temporary_for(const std::string& target, const std::string& kind, const std::string& ext);

// Removes, in `dir`, the temporary files of `kind` (temporary_for's) that processes of this
// host left when they were killed (SIGKILL, a crash, a power cut): those whose process no
// longer runs. Another host's files are left alone (a shared file system); so are names from
// rayfilm before the host was in them (.rayfilm-partial-PID.EXT) unless an hour old and their
// process gone.
void remove_stale_temporaries(const std::string& dir, const std::string& kind);

// The files one command reads and writes. Every writer replaces its target by a rename, so
// an output that names an input (the scene file, a texture it reads, an image to compare)
// would replace that input: such an output is refused before any work, as is an output that
// names another output. Two names are the same file when they resolve to the same file (links
// and hard links followed, `.` and `..` resolved), or, for files not yet there, to the same
// absolute path.
class FileRoles {
 public:
  // `what` says who reads it, for the message: "the scene file", "scene.xml:12 (a texture)".
  void input(const std::string& path, const std::string& what);
  // Throws std::invalid_argument "FLAG PATH: ..." naming the input or the earlier output it
  // would replace; else records it as an output.
  void output(const std::string& path, const std::string& flag);
  // Whether `path` is the same file as one of the inputs.
  bool is_input(const std::string& path) const;

 private:
  struct Key {
    bool exists = false;
    unsigned long long dev = 0, ino = 0;
    std::string absolute;  // lexically normal, links in its directories resolved
    bool same(const Key& o) const;
  };
  static Key key_of(const std::string& path);
  struct Entry {
    Key key;
    std::string label;  // the input's `what`, or the output's flag
    bool input;
  };
  std::vector<Entry> m_entries;
};

}  // namespace rf
