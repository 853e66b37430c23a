// checkpoint.h: a render saved to continue later (docs/checkpoints.md). A checkpoint holds the
// film (every pixel's sums and the estimators' path counts), where the render stopped in its
// sample-index range (Markov chains: their steps, their state and the bootstrap's results),
// what the image depends on (the scene's content hash, the integrator and its options, the
// size) and the arguments of the command that made it. A resumed render adds the rest of the
// samples to the saved film; it equals an uninterrupted render of the same samples, bitwise on
// the same device with the same batches (the order of float additions is then the same).
//
// Written atomically (a temporary file beside the target, fsync, rename), so a checkpoint is
// either the last complete one or absent. Read back only after its size, format version and
// checksum (CRC-32 of everything before the trailer) are checked: a truncated, corrupt or
// foreign file is refused with one line (std::invalid_argument) before it is used.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "film/film.h"
#include "render/render.h"

namespace rf {

// The file format's version; a checkpoint of another version is refused.
constexpr uint32_t kCheckpointVersion = 1;

struct Checkpoint {
  // What the image depends on, as (name, value) pairs in a fixed order: a resumed render must
  // have the same (compare_identity).
  std::vector<std::pair<std::string, std::string>> identity;
  // The arguments of the render command that made it (after `render`), to resume from.
  std::vector<std::string> args;
  int width = 0, height = 0;
  uint64_t samples = 0;        // the render's samples (chains: mutations) asked for
  uint64_t paths[2] = {0, 0};  // the film's path counts (Estimator order)
  ResumeState state;
};

// Writes `ck` and the sums of `film` (which must be ck.width x ck.height) to `path` atomically.
// Throws std::runtime_error naming the file when it cannot be written (a full disk).
void write_checkpoint(const std::string& path, const Checkpoint& ck, const Film& film);

// Reads the checkpoint at `path`: without `film`, its header (checked, and the file's size
// against it); with `film` (of the checkpoint's size and empty), also every pixel's sums into
// the film, its path counts and the chains' state, and checks the checksum. A failed check
// throws std::invalid_argument naming the file and what is wrong with it (the film may then
// hold part of the sums and must not be used).
Checkpoint read_checkpoint(const std::string& path, Film* film = nullptr);

// The first difference between a checkpoint's identity and a render's, as "NAME: the checkpoint
// has A, this render B" (or what `first` and `second` name: two films), or "" when they agree.
std::string compare_identity(const std::vector<std::pair<std::string, std::string>>& saved,
                             const std::vector<std::pair<std::string, std::string>>& now,
                             const std::string& first = "the checkpoint", const std::string& second = "this render");

// The content hash of a scene as a device sees it (triangles in input order, materials, lights,
// textures, the camera), 16 hex digits. `cs` compiled without rayfilm's BVH
// (compile_scene(scene, false)), so that it does not depend on the device.
std::string scene_hash(const CompiledScene& cs, const RfCamera& camera);

// Throws std::invalid_argument naming `flag` when no checkpoint could be written at `path`: its
// directory missing or not writable (tried by creating the temporary file), the name a
// directory or another non-regular file. Checked before rendering.
void check_checkpoint_path(const std::string& path, const std::string& flag);

// The checkpoint being written now, or nullptr (async-signal-safe: an abort removes it).
const char* partial_checkpoint_in_progress();

}  // namespace rf
